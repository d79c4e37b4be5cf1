#include "compare/report/format.h"

#include <cstdio>

namespace qflow::compare::report {

std::string number(double x, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

std::string signed_standard_errors(double z) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%+.1f", z);
  return buffer;
}

std::string standard_errors_text(double z) {
  const std::string size = number(z, 2);
  return size + (size == "1" ? " standard error" : " standard errors");
}

std::string percent(double fraction) { return number(100.0 * fraction, 3) + "%"; }

std::string count_of(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string html_escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string parameter_list(const std::map<std::string, double>& parameters) {
  std::string out;
  for (const auto& [key, value] : parameters)
    out += (out.empty() ? "" : ", ") + key + "=" + number(value, 10);
  return out;
}
std::string parameter_list(const RunRecord& run) { return parameter_list(run.parameters); }

std::string run_place(const RunRecord& run) {
  return run.parameters.empty() ? "in run " + run.label : "at " + parameter_list(run);
}

}  // namespace qflow::compare::report
