// Why sheared SPH particles move by themselves (compare/report/charts.h; README.md, "The
// mechanism"): the particles' rms peculiar velocity, the spread of their Eq. 28 shear rate and,
// with dumbbells, the excess of <Q^2> over the exact Hookean value, against the background
// pressure p_b / (C5 rho0) of the solvent (the group background_pressure: 1 for the seed
// paper's ideal gas), one curve per fluid (dimension, particles, Reynolds number, dumbbells)
// among the comparison's sph runs in shear.
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "compare/report/charts.h"
#include "compare/report/format.h"
#include "compare/report/runs.h"

namespace qflow::compare::report {
namespace {

// What makes the runs of one curve one fluid: every group the mechanism study varies but the
// background pressure, and the shear rate.
struct Fluid {
  double shear_rate, dimension, particles, reynolds, dumbbells;
  bool newtonian;
  auto operator<=>(const Fluid&) const = default;

  // "2D, 2500 particles, Re 125, Newtonian" (with the shear rate when the curves' differ).
  std::string legend(bool with_rate) const {
    return number(dimension, 1) + "D, " + number(particles, 6) + " particles, Re " + number(reynolds, 3) + ", " +
           (newtonian ? std::string("Newtonian") : "N_d = " + number(dumbbells, 4)) +
           (with_rate ? ", gdot " + number(shear_rate, 4) : std::string());
  }
};

std::optional<double> group(const RunRecord& run, const std::string& name) {
  const auto found = run.groups.find(name);
  if (found == run.groups.end()) return std::nullopt;
  return found->second;
}

// The fluid of a finished sph run in shear that records the mechanism's groups and
// observables, or nothing.
std::optional<Fluid> fluid_of(const RunRecord& run) {
  if (run.method != "sph" || !finished(run) || !run.observable("peculiar_velocity_rms")) return std::nullopt;
  const auto rate = group(run, "Wi"), pressure = group(run, "background_pressure");
  if (!rate || !pressure || !(*rate > 0.0)) return std::nullopt;
  return Fluid{*rate, *group(run, "dimension"), *group(run, "particles"), *group(run, "Reynolds"),
               *group(run, "dumbbells_per_particle"),
               *group(run, "dumbbells_per_particle") == 0.0 || *group(run, "dumbbell_noise_none") == 1.0};
}

// One point of a curve: the background pressure and the runs' measures, each / gdot (L0 = 1)
// with its standard error; <Q^2>'s excess over its judged exact value in percent.
struct Point {
  double pressure, velocity, velocity_se, spread, spread_se;
  std::optional<double> q2_excess, q2_excess_se;
};

Point point_of(const RunRecord& run, double rate) {
  const ObservableResult& v = *run.observable("peculiar_velocity_rms");
  const ObservableResult* s = run.observable("shear_rate_spread");
  Point p{*group(run, "background_pressure"), v.mean / rate, v.standard_error / rate,
          s ? s->mean / rate : NAN, s ? s->standard_error / rate : NAN, std::nullopt, std::nullopt};
  const ObservableResult* q2 = run.observable("q2_ratio");
  if (q2 && judged_reference(*q2) && *judged_reference(*q2) > 0.0) {
    p.q2_excess = 100.0 * (q2->mean / *judged_reference(*q2) - 1.0);
    p.q2_excess_se = 100.0 * q2->standard_error / *judged_reference(*q2);
  }
  return p;
}

std::optional<Chart> peculiar_velocity_chart(const Comparison& comparison) {
  const std::string name = "peculiar_velocity_background";
  std::map<Fluid, std::map<double, Point>> curves;
  for (const RunRecord& run : comparison.runs)
    if (const auto fluid = fluid_of(run)) {
      const Point p = point_of(run, fluid->shear_rate);
      curves[*fluid].emplace(p.pressure, p);
    }
  std::erase_if(curves, [](const auto& curve) { return curve.second.size() < 2; });
  if (curves.empty()) return std::nullopt;

  std::set<double> rates;
  for (const auto& curve : curves) rates.insert(curve.first.shear_rate);
  const bool with_rate = rates.size() > 1;
  DataFile data;
  std::vector<std::string> velocity, spread, q2;
  std::set<double> pressures;
  std::string sentence;
  for (const auto& [fluid, points] : curves) {
    const std::string legend = fluid.legend(with_rate);
    std::string rows;
    for (const auto& [pressure, p] : points) {
      pressures.insert(pressure);
      rows += number(std::sqrt(pressure), 10) + " " + number(p.velocity, 10) + " " + number(p.velocity_se, 10) + " " +
              number(p.spread, 10) + " " + number(p.spread_se, 10) + " " +
              (p.q2_excess ? number(*p.q2_excess, 10) + " " + number(*p.q2_excess_se, 10) : "NaN NaN") + "\n";
    }
    const int block = data.add(legend + ": sqrt(p_b) v'/gdot se spread/gdot se q2_excess% se", rows);
    // The legend once, in the first panel; the other panels' curves in the same styles.
    const std::string style = point_style(velocity.size()) + " ps 1.1 lw 1.5 ";
    velocity.push_back(source(name, block) + " using 1:2:3 with yerrorlines " + style + "title " + gnuplot_string(legend));
    spread.push_back(source(name, block) + " using 1:4:5 with yerrorlines " + style + "notitle");
    if (!fluid.newtonian)
      q2.push_back(source(name, block) + " using 1:6:7 with yerrorlines " + style + "title " + gnuplot_string(legend));
    const Point& low = points.begin()->second;
    const Point& high = points.rbegin()->second;
    sentence += (sentence.empty() ? "" : "; ") + legend + ": " + number(high.velocity, 3) + " ± " +
                number(high.velocity_se, 2) + " at p_b = " + number(high.pressure, 3) + ", " + number(low.velocity, 3) +
                " ± " + number(low.velocity_se, 2) + " at " + number(low.pressure, 3);
  }
  std::string tics;
  for (double p : pressures) tics += (tics.empty() ? "" : ", ") + gnuplot_string(number(p, 3)) + " " + number(std::sqrt(p), 10);
  const std::string axes = "set xlabel 'p_b / (C5 rho0), square-root axis'\nset xtics (" + tics +
                           ")\nset xrange [-0.05:1.05]\nset grid\nset key top left font ',8' spacing 0.9\n";
  std::string plot = "set multiplot layout 1," + std::to_string(q2.empty() ? 2 : 3) + "\n" + axes +
                     "set logscale y\nset format y '%g'\n"
                     "set title " + gnuplot_string("Peculiar velocity, gdot = " + number(*rates.begin(), 4) + (with_rate ? " ..." : "")) +
                     "\nset ylabel 'v''_rms / (gdot L0)'\nset offsets 0, 0, graph 0.5, 0\nplot " +
                     joined_curves(velocity) + "\nset offsets 0, 0, 0, 0\nset title 'Spread of the Eq. 28 shear rate'\nset ylabel 'spread of (grad v)_yx / gdot'\nplot " +
                     joined_curves(spread) + "\nunset logscale y\n";
  if (!q2.empty())
    plot += "set title '<Q^2> of the dumbbells'\nset ylabel '<Q^2> / exact - 1 (%)'\nset key top left\nplot " + joined_curves(q2) +
            ", 0 with lines lc rgb 'black' dt 2 notitle\n";
  plot += "unset multiplot\n";
  return Chart{name,
               "The mechanism: sheared SPH particles move by themselves because the solvent's background pressure "
               "acts through the zeroth-order error of the SPH pressure gradient on particles the shear keeps "
               "disordering. Against that background (the square-root axis makes v ~ p_b^(1/2) a line): the particles' "
               "rms peculiar velocity, the spread of the Eq. 28 shear rate that advects their dumbbells, and the "
               "dumbbells' <Q^2> over its exact Hookean value, with standard errors (of the replicas' scatter where "
               "there are four or more). v'_rms / (gdot L0): " +
                   sentence + ".",
               data.text(), plot};
}

}  // namespace

std::vector<Chart> mechanism_charts(const Comparison& comparison) { return built(peculiar_velocity_chart(comparison)); }

}  // namespace qflow::compare::report
