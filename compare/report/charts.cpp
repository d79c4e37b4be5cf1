#include "compare/report/charts.h"

#include <algorithm>
#include <iterator>
#include <map>

#include "compare/report/format.h"

namespace qflow::compare::report {

std::vector<Chart> charts_of(const Comparison& comparison) {
  // The families in page order.
  using Family = std::vector<Chart> (*)(const Comparison&);
  constexpr Family families[] = {steady_shear_charts, mechanism_charts,  cost_charts,     couette_charts,
                                 startup_charts,      scatter_charts,    green_kubo_charts, stability_charts};
  std::vector<Chart> out;
  for (const Family family : families) {
    auto charts = family(comparison);
    std::move(charts.begin(), charts.end(), std::back_inserter(out));
  }
  return out;
}

int DataFile::add(const std::string& comment, const std::string& rows) {
  if (blocks_ > 0) text_ += "\n\n";
  text_ += "# " + comment + "\n" + rows;
  return blocks_++;
}

std::string gnuplot_string(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "''";
    else if (static_cast<unsigned char>(c) < 0x20)
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

std::string joined_curves(const std::vector<std::string>& curves) {
  std::string text;
  for (std::size_t k = 0; k < curves.size(); ++k) text += (k ? ", \\\n     " : "") + curves[k];
  return text;
}

std::string source(const std::string& chart, int block) {
  return gnuplot_string(chart + ".dat") + " index " + std::to_string(block);
}

std::string point_style(std::size_t i) {
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                  "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  static const int point_types[] = {7, 5, 9, 13, 11, 15};
  return std::string("lc rgb '") + colours[i % 8] + "' pt " + std::to_string(point_types[i % 6]);
}

std::string axis_label(const std::string& observable) {
  static const std::map<std::string, std::string> descriptions = {
      {"eta_p", "polymer viscosity eta_p"},      {"psi1", "first normal stress coefficient psi_1"},
      {"tau_xy", "polymer shear stress tau_xy"}, {"n1", "first normal stress difference N_1"},
      {"q2", "mean square extension <Q^2>"},     {"q2_ratio", "extension ratio <Q^2>/<Q^2>_eq"}};
  const auto found = descriptions.find(observable);
  return (found == descriptions.end() ? observable : found->second) + " (reduced)";
}

bool spans_more_than_a_decade(const std::vector<double>& values) {
  if (values.empty()) return false;
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  return *low > 0.0 && *high > 10.0 * *low;
}

std::string inverse_root_law(double n0, double y0, const std::string& style, const std::string& method) {
  return number(y0, 10) + " * sqrt(" + number(n0, 10) + " / x) with lines dt 2 " + style.substr(0, style.find(" pt")) +
         " title " + gnuplot_string(method + ": N^-1/2");
}

}  // namespace qflow::compare::report
