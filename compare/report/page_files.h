#pragma once
// The page's template, its partial and its style sheet: compare/report/report.mustache,
// chart_links.mustache and report.css, compiled in by cmake/EmbedText.cmake.
#include <string_view>

namespace qflow::compare::report {

extern const std::string_view kPageTemplate;        // report.mustache
extern const std::string_view kChartLinksTemplate;  // chart_links.mustache
extern const std::string_view kStyleSheet;          // report.css

}  // namespace qflow::compare::report
