#include "compare/report/page.h"

#include <kainjow/mustache.hpp>

#include <span>
#include <stdexcept>
#include <utility>

#include "compare/report.h"
#include "compare/report/accuracy.h"
#include "compare/report/format.h"
#include "compare/report/page_files.h"
#include "compare/report/runs.h"

namespace qflow::compare::report {
namespace {

namespace mustache = kainjow::mustache;
using Data = mustache::data;

// Texts as a list that a section of the template iterates, each written as {{.}}.
Data text_list(const std::vector<std::string>& texts) {
  Data list{Data::type::list};
  for (const auto& text : texts) list.push_back(Data{text});
  return list;
}

// One observable of one run in the runs' table: mean ± standard error, the exact value, the
// relative error and the deviation in standard errors, `off` when it disagrees with the exact
// value, `unconverged` (not judged) when its window is too short for its standard error;
// tau_int, and the replicas' count and calibration (replica over within-run standard error)
// where known; `measured` false when the run has no such observable.
Data observable_cell(const ObservableResult* o) {
  Data cell;
  cell.set("measured", o != nullptr);
  cell.set("off", o != nullptr && o->reference && !unconverged(*o) && !agrees(*o));
  if (o == nullptr) return cell;
  cell.set("mean", number(o->mean));
  cell.set("standard_error", number(o->standard_error, 2));
  cell.set("unconverged", unconverged(*o));
  if (o->window) cell.set("tau_int", number(o->window->tau_int, 2));
  if (o->replicas) {
    cell.set("replicas", std::to_string(o->replicas->count));
    cell.set("calibration", number(o->replicas->calibration(), 2));
  }
  const std::optional<double> reference = judged_reference(*o);
  if (!reference) return cell;
  cell.set("exact", number(*reference));
  if (const auto relative = relative_error(*o)) cell.set("error", percent(*relative));
  if (const auto z = standard_errors_off(*o)) cell.set("deviation", signed_standard_errors(*z));
  return cell;
}

// One run's row of its method's table: label, parameters, status (with the failure's time and
// reason), a cell per observable of `names`, and the cost.
Data run_row(const RunRecord& run, const std::vector<std::string>& names) {
  Data row;
  row.set("label", run.label);
  row.set("parameters", parameter_list(run));
  row.set("finished", finished(run));
  row.set("status", run.status);
  if (run.failure_time) row.set("failure_time", number(*run.failure_time));
  if (run.failure_reason) row.set("failure_reason", *run.failure_reason);
  Data cells{Data::type::list};
  for (const auto& name : names) cells.push_back(observable_cell(run.observable(name)));
  row.set("cells", cells);
  row.set("wall_s", number(run.cost.wall_s, 3));
  row.set("cpu_s", number(run.cost.cpu_s, 3));
  row.set("steps", std::to_string(run.cost.steps));
  row.set("threads", std::to_string(run.cost.threads));
  row.set("peak_rss_mb", number(run.cost.peak_rss_mb, 4));
  return row;
}

// The table of one method's runs: its observables' names as columns, a row per run.
Data method_table(const Comparison& comparison, const std::string& method) {
  const auto runs = runs_of(comparison, method);
  const auto names = observable_names(runs);
  Data rows{Data::type::list};
  for (const auto* run : runs) rows.push_back(run_row(*run, names));
  Data table;
  table.set("method", method);
  table.set("observables", text_list(names));
  table.set("runs", rows);
  return table;
}

// The first run's label and dimensionless groups; nothing when the comparison has no runs.
std::optional<Data> first_run(const Comparison& comparison) {
  if (comparison.runs.empty()) return std::nullopt;
  const RunRecord& first = comparison.runs.front();
  Data groups{Data::type::list};
  for (const auto& [name, value] : first.groups) {
    Data group;
    group.set("name", name);
    group.set("value", number(value, 6));
    groups.push_back(group);
  }
  Data run;
  run.set("label", first.label);
  run.set("groups", groups);
  run.set("has_groups", !first.groups.empty());
  return run;
}

// One chart: its name and caption, the stem of its files relative to the page, and whether it
// was drawn (never without gnuplot) or why not.
Data chart_entry(const DrawnChart& drawn, const std::string& charts_folder, bool have_gnuplot) {
  Data chart;
  chart.set("name", drawn.chart.name);
  chart.set("caption", drawn.chart.caption);
  chart.set("base", charts_folder + drawn.chart.name);
  chart.set("drawn", have_gnuplot && !drawn.problem);
  if (drawn.problem) chart.set("problem", *drawn.problem);
  return chart;
}

// One comparison's sections: what was compared, its conclusions, charts, runs and groups; on a
// suite's page (`in_suite`) one heading level down, with its charts in its folder.
Data comparison_entry(const PageComparison& entry, bool have_gnuplot, bool in_suite) {
  const Comparison& comparison = *entry.comparison;
  const auto method_names = methods(comparison);
  std::string method_list;
  for (const auto& method : method_names) method_list += (method_list.empty() ? "" : ", ") + method;
  Data section;
  section.set("folder", entry.folder);
  section.set("scene", comparison.scene_name);
  section.set("description", comparison.description);
  section.set("run_count", count_of(comparison.runs.size(), "run"));
  section.set("method_count", count_of(method_names.size(), "method"));
  section.set("method_list", method_list);
  section.set("wall_s", number(comparison.wall_s, 3));
  section.set("heading", in_suite ? "h3" : "h2");
  section.set("conclusions", text_list(conclusions(comparison)));
  const std::string charts_folder = in_suite ? entry.folder + "/charts/" : "charts/";
  Data charts{Data::type::list};
  for (const auto& drawn : entry.charts) charts.push_back(chart_entry(drawn, charts_folder, have_gnuplot));
  section.set("charts", charts);
  section.set("gnuplot_missing", !have_gnuplot && !entry.charts.empty());
  section.set("agreement_standard_errors", number(kAgreementStandardErrors));
  Data tables{Data::type::list};
  for (const auto& method : method_names) tables.push_back(method_table(comparison, method));
  section.set("methods", tables);
  if (auto run = first_run(comparison)) section.set("first_run", *run);
  return section;
}

// A partial's text without the newline that ends its file, so that it can stand inside a line.
std::string partial_text(std::string_view file) {
  if (!file.empty() && file.back() == '\n') file.remove_suffix(1);
  return std::string(file);
}

// A page (`kind` "comparison" or "suite") holding the sections of `comparisons`, rendered from
// the template with the style sheet; every variable but the style sheet escaped by html_escape.
std::string render_page(const std::string& kind, const std::string& name, const std::string& description,
                        std::span<const PageComparison> comparisons, bool have_gnuplot, Data page) {
  const bool suite = kind == "suite";
  page.set("kind", kind);
  page.set("name", name);
  page.set("description", description);
  page.set("suite", suite);
  Data sections{Data::type::list};
  for (const auto& entry : comparisons) sections.push_back(comparison_entry(entry, have_gnuplot, suite));
  page.set("comparisons", sections);
  page.set("style_sheet", std::string(kStyleSheet));
  page.set("chart_links", partial_text(kChartLinksTemplate));
  mustache::mustache page_template{std::string(kPageTemplate)};
  page_template.set_custom_escape([](const std::string& text) { return html_escape(text); });
  std::string html = page_template.render(page);
  if (!page_template.is_valid())
    throw std::logic_error("qflow report: report.mustache: " + page_template.error_message());
  return html;
}

}  // namespace

std::string comparison_page(const PageComparison& comparison, bool have_gnuplot) {
  return render_page("comparison", comparison.comparison->scene_name, comparison.comparison->description,
                     {&comparison, 1}, have_gnuplot, Data{});
}

std::string suite_page(const std::string& name, const std::string& description,
                       const std::vector<PageComparison>& comparisons, double wall_s, bool have_gnuplot) {
  Data page;
  page.set("comparison_count", count_of(comparisons.size(), "comparison"));
  page.set("suite_wall_s", number(wall_s, 3));
  return render_page("suite", name, description, comparisons, have_gnuplot, std::move(page));
}

}  // namespace qflow::compare::report
