// Start-up planar Couette flow of the grid methods (compare/report/charts.h): the mid-gap
// velocity u(h/2, t), its noise against the ensemble size, and the velocity profiles, each
// against the exact Oldroyd-B solution.
#include <algorithm>
#include <optional>
#include <utility>

#include "compare/report/charts.h"
#include "compare/report/format.h"
#include "compare/report/runs.h"

namespace qflow::compare::report {
namespace {

// The u(h/2, t) series of a finished run, when it has one with its exact curve.
const Series* mid_gap_series(const RunRecord& run) {
  if (!finished(run)) return nullptr;
  for (const auto& s : run.series)
    if (s.name == "u_mid" && s.reference.size() == s.time.size() && s.value.size() == s.time.size()) return &s;
  return nullptr;
}

// The BCF paper's figure: u(h/2, t) of the last (finest) run of each method, one curve per
// method, against the exact Oldroyd-B start-up.
std::optional<Chart> couette_mid_gap_chart(const Comparison& comparison) {
  const std::string name = "couette_mid_gap";
  DataFile data;
  std::string plot = "set title 'Start-up Couette flow: mid-gap velocity'\nset xlabel 't / lambda'\n"
                     "set ylabel 'u(h/2, t) / U'\nset key below\nset grid\nplot ";
  std::vector<std::string> curves;
  const Series* exact = nullptr;
  for (const auto& method : methods(comparison)) {
    const Series* series = nullptr;
    std::string label;
    for (const auto* run : runs_of(comparison, method))
      if (const Series* s = mid_gap_series(*run)) {
        series = s;
        label = run->label;
      }
    if (series == nullptr) continue;
    exact = series;
    std::string rows;
    for (std::size_t i = 0; i < series->time.size(); ++i)
      rows += number(series->time[i], 10) + " " + number(series->value[i], 10) + "\n";
    const int block = data.add(label + ": time u_mid", rows);
    curves.push_back(source(name, block) + " using 1:2 with lines lw 1.5 " + point_style(curves.size()) +
                     " title " + gnuplot_string(label));
  }
  if (exact == nullptr) return std::nullopt;
  std::string rows;
  for (std::size_t i = 0; i < exact->time.size(); ++i)
    rows += number(exact->time[i], 10) + " " + number(exact->reference[i], 10) + "\n";
  const int block = data.add("exact Oldroyd-B: time u_mid", rows);
  curves.push_back(source(name, block) + " using 1:2 with lines lw 2 dt 2 lc rgb 'black' title 'exact'");
  // The overshoot and its decay happen within a few lambda: draw at most the first 5.
  plot = "set xrange [0:" + number(std::min(5.0, exact->time.back()), 6) + "]\n" + plot;
  plot += joined_curves(curves);
  return Chart{name,
               "Start-up of planar Couette flow: u(h/2, t) of the finest run of each method (the mean "
               "over its realisations) against the exact Oldroyd-B solution (dashed), as in the "
               "BCF paper's test (the first 5 lambda).",
               data.text(), plot + "\nset xrange [*:*]\n"};
}

// The noise of u(h/2) against the ensemble size: the standard deviation over realisations
// through the start-up (u_mid_std_startup) for each stochastic grid method, log-log.
std::optional<Chart> couette_noise_chart(const Comparison& comparison) {
  const std::string name = "couette_noise";
  DataFile data;
  std::vector<std::string> curves;
  for (const auto& method : methods(comparison)) {
    std::string rows;
    std::optional<std::pair<double, double>> smallest;  // (N, std) of the smallest ensemble
    for (const auto* run : runs_of(comparison, method)) {
      const ObservableResult* o = run->observable("u_mid_std_startup");
      const auto n = parameter(*run, "dumbbells");
      if (finished(*run) && o != nullptr && n && o->mean > 0.0) {
        rows += number(*n, 10) + " " + number(o->mean, 10) + " " + number(o->standard_error, 10) + "\n";
        if (!smallest || *n < smallest->first) smallest = {*n, o->mean};
      }
    }
    if (rows.empty()) continue;
    const int block = data.add(method + ": N std(u_mid) stderr", rows);
    const std::string style = point_style(curves.size() / 2);
    curves.push_back(source(name, block) + " using 1:2:3 with yerrorlines " + style +
                     " title " + gnuplot_string(method));
    curves.push_back(inverse_root_law(smallest->first, smallest->second, style, method));
  }
  if (curves.empty()) return std::nullopt;
  std::string plot = "set title 'Start-up Couette flow: noise of u(h/2) against N'\nset logscale xy\nset format xy '%g'\nset offsets graph 0.05, graph 0.05, 0, 0\n"
                     "set xlabel 'N (fields, or dumbbells per cell)'\nset ylabel 'std over realisations of u(h/2) / U'\n"
                     "set key below\nset grid\nplot ";
  plot += joined_curves(curves);
  return Chart{name,
               "Standard deviation of u(h/2) over independent realisations, root mean square over "
               "the start-up (0 < t <= 2 lambda_H), against the number of configuration fields (bcf) "
               "or of dumbbells per cell (connffessit); error bars: the standard error of one sample "
               "deviation; dashed, the N^-1/2 law through each method's smallest ensemble. In the "
               "steady linear profile BCF's noise vanishes: its fields are uniform in y and exert no "
               "net force.",
               data.text(), plot + "\nunset logscale\n"};
}
// Velocity profiles u(y, t) through the start-up: one panel per method, its finest run
// (the mean over realisations, points) against the exact Oldroyd-B profiles (lines).
std::optional<Chart> couette_profiles_chart(const Comparison& comparison) {
  const std::string name = "couette_profiles";
  DataFile data;
  std::string panels;
  int panel_count = 0;
  for (const auto& method : methods(comparison)) {
    const RunRecord* finest = nullptr;
    for (const auto* run : runs_of(comparison, method))
      if (finished(*run) && !run->profiles.empty()) finest = run;
    if (finest == nullptr) continue;
    std::string curves;
    for (std::size_t p = 0; p < finest->profiles.size(); ++p) {
      const Profile& profile = finest->profiles[p];
      const bool exact = profile.reference.size() == profile.position.size();
      std::string rows;
      for (std::size_t i = 0; i < profile.position.size(); ++i)
        rows += number(profile.position[i], 10) + " " + number(profile.value[i], 10) + " " +
                (exact ? number(profile.reference[i], 10) : std::string("NaN")) + "\n";
      const int block = data.add(finest->label + ": y u exact at t = " + number(profile.time, 6), rows);
      const std::string colour = " lc " + std::to_string(p + 1);
      curves += (curves.empty() ? "" : ", \\\n     ") + source(name, block) + " using 2:1 with points pt 7 ps 0.6" +
                colour + " title " + gnuplot_string("t = " + number(profile.time, 3));
      if (exact) curves += ", \\\n     " + source(name, block) + " using 3:1 with lines lw 1.5" + colour + " notitle";
    }
    panels += "set title " + gnuplot_string(finest->label) + "\nplot " + curves + "\n";
    ++panel_count;
  }
  if (panel_count == 0) return std::nullopt;
  const std::string plot = "set multiplot layout 1," + std::to_string(panel_count) +
                           "\nset xlabel 'u / U'\nset ylabel 'y / h'\nset key top left\nset grid\n" + panels +
                           "unset multiplot\n";
  return Chart{name,
               "Velocity profiles of start-up Couette flow at several times: the finest run of each "
               "method (points, the mean over realisations) against the exact Oldroyd-B profiles "
               "(lines of the same colour).",
               data.text(), plot};
}

}  // namespace

std::vector<Chart> couette_charts(const Comparison& comparison) {
  return built(couette_mid_gap_chart(comparison), couette_noise_chart(comparison),
               couette_profiles_chart(comparison));
}

}  // namespace qflow::compare::report
