// The report's entries (compare/report.h): the charts of a comparison built (report/charts_*.cpp)
// and drawn (report/gnuplot.h), and the page rendered from its template (report/page.h) and
// written. The conclusions are in report/conclusions.cpp.
#include "compare/report.h"

#include <optional>
#include <utility>

#include "compare/atomic_file.h"
#include "compare/report/gnuplot.h"
#include "compare/report/page.h"

namespace qflow::compare {

namespace fs = std::filesystem;

void write_suite_report(const std::string& name, const std::string& description,
                        const std::vector<SuiteEntry>& cases, double wall_s,
                        const std::filesystem::path& directory) {
  const auto gnuplot = report::find_on_path("gnuplot");
  std::vector<report::PageComparison> comparisons;
  for (const auto& c : cases) {
    report::PageComparison entry{&c.comparison, {}, c.folder};
    for (auto& chart : report::charts_of(c.comparison)) {
      const bool exists = fs::exists(directory / c.folder / "charts" / (chart.name + ".svg"));
      entry.charts.push_back({std::move(chart), exists ? std::nullopt
                                                       : std::optional<std::string>("not drawn: see the case's own page")});
    }
    comparisons.push_back(std::move(entry));
  }
  write_file_atomically(directory / "report.html",
                        report::suite_page(name, description, comparisons, wall_s, gnuplot.has_value()));
}

void write_report(const Comparison& comparison, const std::filesystem::path& directory) {
  const fs::path charts = directory / "charts";
  fs::create_directories(charts);
  const auto gnuplot = report::find_on_path("gnuplot");
  report::PageComparison entry{&comparison, {}, {}};
  for (auto& chart : report::charts_of(comparison)) {
    auto problem = report::draw(chart, charts, gnuplot);
    entry.charts.push_back({std::move(chart), std::move(problem)});
  }
  write_file_atomically(directory / "report.html", report::comparison_page(entry, gnuplot.has_value()));
}

}  // namespace qflow::compare
