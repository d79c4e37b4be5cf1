// The stability maps of compare/stability.h (compare/report/charts.h): per method, where each
// run of the map fell, stable, inaccurate, unstable or refused, at its time step and
// Weissenberg number, and the sentence the conclusions give of it.
#include <algorithm>

#include "compare/report/charts.h"
#include "compare/report/format.h"
#include "compare/report/runs.h"

namespace qflow::compare::report {
namespace {

// The classes of a map point and how the map draws them.
struct StabilityClass {
  const char* name;
  const char* style;
};
constexpr StabilityClass kStabilityClasses[] = {
    {"stable", "pt 7 ps 1.6 lc rgb '#2ca02c'"},
    {"inaccurate", "pt 9 ps 1.8 lc rgb '#ff7f0e'"},
    {"unstable", "pt 2 ps 1.8 lw 2 lc rgb '#d62728'"},
    {"refused", "pt 4 ps 1.6 lw 2 lc rgb '#7f7f7f'"},
};

// One map per method: Wi against dt (log axes where they span a decade), one point style per
// class.
Chart stability_chart(const Comparison& comparison, const std::string& method) {
  const std::string name = "stability_" + method;
  DataFile data;
  std::vector<std::string> curves;
  std::vector<double> dts, wis;
  for (const auto& c : kStabilityClasses) {
    std::string rows;
    for (const auto& p : comparison.stability) {
      if (p.method != method || p.classification != c.name) continue;
      rows += number(p.dt, 10) + " " + number(p.weissenberg, 10) + "\n";
      dts.push_back(p.dt), wis.push_back(p.weissenberg);
    }
    if (rows.empty()) continue;
    const int block = data.add(method + " " + c.name + ": dt Wi", rows);
    curves.push_back(source(name, block) + " using 1:2 with points " + c.style + " title " + gnuplot_string(c.name));
  }
  std::string plot = "set title " + gnuplot_string("Stability map: " + method) + "\n" +
                     "set xlabel 'time step dt / lambda_H'\nset ylabel 'Wi'\nset key outside right top box\nset grid\n" +
                     std::string(spans_more_than_a_decade(dts) ? "set logscale x\n" : "") +
                     std::string(spans_more_than_a_decade(wis) ? "set logscale y\n" : "") +
                     "set format xy '%g'\nset offsets graph 0.08, graph 0.08, graph 0.08, graph 0.08\nplot " +
                     joined_curves(curves) + "\nunset logscale\n";
  return Chart{name,
               "Stability map of " + method + ": every run of the map at its time step and Weissenberg "
               "number, classified stable, inaccurate (an observable off its exact value by more than " +
                   percent(comparison.stability_tolerance) +
                   " beyond 4 standard errors), unstable (stopped by the method's instability check) or "
                   "refused (the method's own stability analysis or input checks refused it before running).",
               data.text(), plot};
}

}  // namespace

std::vector<Chart> stability_charts(const Comparison& comparison) {
  std::vector<Chart> out;
  for (const auto& method : map_methods(comparison)) out.push_back(stability_chart(comparison, method));
  return out;
}

// "ensemble stability map: 6 of 9 points stable; 1 inaccurate (...); 2 unstable (FENE
// extension exceeded ...), the first at dt = 0.1, Wi = 10", from the map's points.
std::string stability_map_sentence(const Comparison& comparison, const std::string& method) {
  std::vector<const StabilityPoint*> points;
  for (const auto& p : comparison.stability)
    if (p.method == method) points.push_back(&p);
  std::string sentence = method + " stability map:";
  bool first_class = true;
  for (const auto& c : kStabilityClasses) {
    std::vector<const StabilityPoint*> in;
    for (const auto* p : points)
      if (p->classification == c.name) in.push_back(p);
    if (in.empty()) continue;
    sentence += std::string(first_class ? " " : "; ") + std::to_string(in.size()) + " of " +
                std::to_string(points.size()) + " points " + c.name;
    first_class = false;
    if (std::string(c.name) == "stable") continue;
    // The point of the class with the smallest dt * Wi: where the trouble starts.
    const auto* onset = *std::min_element(in.begin(), in.end(), [](const auto* a, const auto* b) {
      return a->dt * a->weissenberg < b->dt * b->weissenberg;
    });
    sentence += ", from dt = " + number(onset->dt) + ", Wi = " + number(onset->weissenberg);
    if (onset->reason) sentence += " (" + *onset->reason + ")";
  }
  return sentence;
}

}  // namespace qflow::compare::report
