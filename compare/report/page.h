#pragma once
// The report's page: the data of the template report.mustache built from comparisons (what was
// compared, the conclusions, the charts as drawn, a table of runs per method, the groups) and
// rendered with the style sheet report.css, both compiled in (compare/report/page_files.h).
// A new column of the runs' tables goes in run_row (page.cpp) and in the table of
// report.mustache; a new section of a comparison in comparison_entry and in the template.
#include <optional>
#include <string>
#include <vector>

#include "compare/report/charts.h"
#include "compare/run_record.h"

namespace qflow::compare::report {

// A chart of the page: drawn, or the reason it was not.
struct DrawnChart {
  Chart chart;
  std::optional<std::string> problem;
};

// One comparison on a page: its charts and, on a suite's page, the folder of its own report.
struct PageComparison {
  const Comparison* comparison;
  std::vector<DrawnChart> charts;
  std::string folder;  // under the suite's directory; unused on the comparison's own page
};

// The page of one comparison, its report.html, with the charts in charts/ beside it.
std::string comparison_page(const PageComparison& comparison, bool have_gnuplot);

// The page of a suite: a link to each comparison's section, then the sections one heading level
// down, each with its charts in FOLDER/charts/ and a link to its own page.
std::string suite_page(const std::string& name, const std::string& description,
                       const std::vector<PageComparison>& comparisons, double wall_s, bool have_gnuplot);

}  // namespace qflow::compare::report
