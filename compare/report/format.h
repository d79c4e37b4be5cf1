#pragma once
// How the report writes numbers, counts and runs in its captions, conclusions and tables, and
// how text is made safe inside its HTML.
#include <cstddef>
#include <map>
#include <string>
#include <string_view>

#include "compare/run_record.h"

namespace qflow::compare::report {

// A number with `digits` significant digits.
std::string number(double x, int digits = 4);

// A number of standard errors with its sign and one decimal, e.g. "+2.1".
std::string signed_standard_errors(double z);

// A size in standard errors, e.g. "2.1 standard errors" or "1 standard error".
std::string standard_errors_text(double z);

// A fraction as a percentage with three significant digits, e.g. "0.834%".
std::string percent(double fraction);

// "1 run" or "3 runs".
std::string count_of(std::size_t n, const std::string& noun);

// Text safe inside HTML elements and attribute values.
std::string html_escape(std::string_view text);

// Swept parameters as text, e.g. "shear_rate=1, dumbbells=10000".
std::string parameter_list(const std::map<std::string, double>& parameters);
std::string parameter_list(const RunRecord& run);

// Where a result comes from, for a sentence: "at shear_rate=1, dumbbells=10000", or the
// run's label when it has no parameters.
std::string run_place(const RunRecord& run);

}  // namespace qflow::compare::report
