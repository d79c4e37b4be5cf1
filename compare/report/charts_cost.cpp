// What accuracy costs (compare/report/charts.h): the relative error of the headline observable
// against CPU time, and its noise against the ensemble size, per method.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include "compare/report/accuracy.h"
#include "compare/report/charts.h"
#include "compare/report/format.h"
#include "compare/report/runs.h"

namespace qflow::compare::report {
namespace {

// Speed against accuracy: for each method, the relative error of the headline observable
// against CPU time, log-log, one line through its finished runs sorted by CPU time, with
// error bars stderr/|reference|; nothing when no run can be placed on log axes.
std::optional<Chart> speed_accuracy_chart(const Comparison& comparison) {
  const auto headline = headline_observable(comparison);
  if (!headline) return std::nullopt;
  DataFile data;
  std::vector<std::string> curves;
  for (const auto& method : methods(comparison)) {
    // One point per resolution of the method: the runs that differ only in the swept shear
    // rate are pooled, their CPU time averaged and their relative errors (and standard
    // errors) combined as root mean squares.
    struct Pool {
      double cpu_s = 0.0, squared_error = 0.0, squared_stderr = 0.0;
      int runs = 0;
    };
    std::map<std::string, Pool> pools;
    for (const auto* run : runs_of(comparison, method)) {
      const auto* o = run->observable(*headline);
      if (!finished(*run) || o == nullptr || !(run->cost.cpu_s > 0.0)) continue;
      const auto relative = relative_error(*o);
      if (!relative) continue;
      Pool& pool = pools[parameter_list(resolution(*run))];
      pool.cpu_s += run->cost.cpu_s;
      pool.squared_error += *relative * *relative;
      const double relative_stderr = o->standard_error / std::abs(*o->reference);
      pool.squared_stderr += relative_stderr * relative_stderr;
      ++pool.runs;
    }
    std::vector<std::pair<double, std::string>> points;
    for (const auto& [resolution, pool] : pools) {
      const double cpu = pool.cpu_s / pool.runs;
      const double error = std::sqrt(pool.squared_error / pool.runs);
      if (!(error > 0.0)) continue;
      points.emplace_back(cpu, number(cpu, 10) + " " + number(error, 10) + " " +
                                   number(std::sqrt(pool.squared_stderr / pool.runs), 10) + "  # " +
                                   resolution + " (" + std::to_string(pool.runs) + " runs)\n");
    }
    if (points.empty()) continue;
    std::stable_sort(points.begin(), points.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string rows;
    for (const auto& point : points) rows += point.second;
    const int block = data.add(method + ": cpu_s relative_error relative_stderr", rows);
    curves.push_back(source("speed_accuracy", block) + " using 1:2:3 with yerrorlines " +
                     point_style(curves.size()) + " ps 1.3 lw 1.5 title " + gnuplot_string(method));
  }
  if (curves.empty()) return std::nullopt;
  std::string plot =
      "set title " +
      gnuplot_string("Speed and accuracy: relative error of " + *headline + " against CPU time") +
      "\n" + "set xlabel 'CPU time, cost.cpu_s (s)'\n" + "set ylabel " +
      gnuplot_string("|mean - exact| / |exact| of " + *headline + " (relative)") + "\n" +
      "set key outside right top box\nset grid\nset logscale xy\nset format xy '%g'\n"
      "set offsets graph 0.04, graph 0.04, graph 0.06, graph 0.06\nplot ";
  for (const auto& curve : curves) plot += curve + ", \\\n     ";
  plot += number(kTargetRelativeError) + " with lines dt 2 lw 1.5 lc rgb 'gray40' title " +
          gnuplot_string(percent(kTargetRelativeError) + " error") + "\n";
  return Chart{
      "speed_accuracy",
      "Relative error of " + *headline +
          " against CPU time per run, one line per method through its resolutions; runs that "
          "differ only in shear rate are pooled (root-mean-square error, mean CPU time); error "
          "bars are the root-mean-square standard error relative to the exact value.",
      data.text(), plot};
}

// The noise of the headline observable against the ensemble size: per method with a ladder
// of dumbbells (or particles), the root mean square over the swept shear rates of the relative
// standard error, log-log, with the N^-1/2 law through the smallest ensemble. Drawn when some
// method ran two sizes or more.
std::optional<Chart> noise_chart(const Comparison& comparison) {
  const auto headline = headline_observable(comparison);
  if (!headline) return std::nullopt;
  const std::string name = "noise";
  DataFile data;
  std::vector<std::string> curves;
  bool ladder = false;
  for (const auto& method : methods(comparison)) {
    std::map<double, std::pair<double, int>> pooled;  // N -> (sum of squared relative stderr, runs)
    for (const auto* run : runs_of(comparison, method)) {
      const auto* o = run->observable(*headline);
      auto n = parameter(*run, "dumbbells");
      if (!n) n = parameter(*run, "particles");
      if (!finished(*run) || o == nullptr || !n || !o->reference || *o->reference == 0.0 || !(o->standard_error > 0.0))
        continue;
      auto& [squares, runs] = pooled[*n];
      squares += std::pow(o->standard_error / *o->reference, 2);
      ++runs;
    }
    if (pooled.empty()) continue;
    ladder = ladder || pooled.size() > 1;
    std::string rows;
    for (const auto& [n, pool] : pooled)
      rows += number(n, 10) + " " + number(std::sqrt(pool.first / pool.second), 10) + "\n";
    const int block = data.add(method + ": N rms relative stderr of " + *headline, rows);
    const std::string style = point_style(curves.size() / 2);
    curves.push_back(source(name, block) + " using 1:2 with linespoints " + style + " title " + gnuplot_string(method));
    const auto& [n0, pool0] = *pooled.begin();
    curves.push_back(inverse_root_law(n0, std::sqrt(pool0.first / pool0.second), style, method));
  }
  if (!ladder) return std::nullopt;
  std::string plot = "set title " + gnuplot_string("Noise of " + *headline + " against the ensemble size") +
                     "\nset logscale xy\nset format xy '%g'\nset offsets graph 0.05, graph 0.05, 0, 0\n"
                     "set xlabel 'N (dumbbells, per particle, or particles)'\nset ylabel " +
                     gnuplot_string("relative standard error of " + *headline) + "\nset key below\nset grid\nplot " +
                     joined_curves(curves) + "\nunset logscale\n";
  return Chart{name,
               "Relative standard error of " + *headline + " (block average) against the ensemble size N, "
               "root mean square over the swept shear rates; dashed, the N^-1/2 law through each "
               "method's smallest N.",
               data.text(), plot};
}

}  // namespace

std::vector<Chart> cost_charts(const Comparison& comparison) {
  return built(speed_accuracy_chart(comparison), noise_chart(comparison));
}

}  // namespace qflow::compare::report
