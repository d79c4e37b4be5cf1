// The seed paper's Figs. 2-5 (compare/report/charts.h), drawn from a steady-shear sweep: each
// observable's mean ± standard error against shear rate, per method and resolution, with the
// exact value as a line, and a caption saying how they agree.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include "compare/report/accuracy.h"
#include "compare/report/charts.h"
#include "compare/statistics.h"
#include "compare/report/format.h"
#include "compare/report/runs.h"

namespace qflow::compare::report {
namespace {


// A figure of the seed paper drawn from a steady-shear sweep: the chart's file stem, its title,
// the observable of each panel, and a note on what is drawn (its sign convention, say).
struct SteadyShearFigure {
  std::string name;
  std::string title;
  std::vector<std::string> observables;
  std::string note;
};

// The seed paper's Figs. 2-5. Its stresses are pressure-tensor components (compression
// positive, Pi = ... - H n0 <QQ>, MODEL.md section 5); the observables are extra stresses
// with tension positive, tau = n kT (<QQ> H/kT - I).
const std::vector<SteadyShearFigure> kSteadyShearFigures = {
    {"fig2_tau_xy", "Fig. 2 of the seed paper: polymer shear stress against shear rate", {"tau_xy"},
     "Drawn is the extra stress tau_xy with tension positive, n kT Wi for Hookean dumbbells: the "
     "negative of the paper's pressure-tensor tau_xy."},
    {"fig3_normal_stress", "Fig. 3 of the seed paper: normal stress difference against shear rate", {"n1"},
     "Drawn is N_1 = tau_xx - tau_yy of the extra stress with tension positive (2 n kT Wi^2 for "
     "Hookean dumbbells), so tau_yy - tau_xx = -N_1 in that convention; the paper's tau_yy - tau_xx, "
     "in its pressure-tensor sign, is +N_1, the values drawn."},
    {"fig4_eta_p_psi1", "Fig. 4 of the seed paper: polymer viscosity and first normal stress coefficient",
     {"eta_p", "psi1"}, "eta_p = tau_xy / gdot and psi_1 = N_1 / gdot^2."},
    {"fig5_q2", "Fig. 5 of the seed paper: mean square extension against shear rate", {"q2_ratio"},
     "Drawn is <Q^2>/<Q^2>_eq, with <Q^2>_eq = D kT/H (1 + Wi^2 in 2D for Hookean dumbbells)."},
};

// The measured runs of one legend entry: one method, and one resolution (dumbbells,
// particles) when the method ran several.
struct PointSet {
  std::string title;
  std::vector<const RunRecord*> runs;
};

// The finished runs with a shear rate, grouped into point sets by method and, where a method
// ran several, by resolution (every swept parameter but the shear rate).
std::vector<PointSet> point_sets(const Comparison& comparison) {
  std::vector<PointSet> out;
  for (const auto& method : methods(comparison)) {
    std::map<std::map<std::string, double>, std::vector<const RunRecord*>> by_resolution;
    for (const auto* run : runs_of(comparison, method))
      if (finished(*run) && parameter(*run, "shear_rate")) by_resolution[resolution(*run)].push_back(run);
    for (const auto& [parameters, runs] : by_resolution)
      out.push_back({by_resolution.size() == 1 ? method : method + ", " + parameter_list(parameters), runs});
  }
  return out;
}

// The exact values of one point set, by shear rate.
using ExactCurve = std::map<double, double>;

// Whether two exact curves agree wherever both are known, so that one line serves both.
bool consistent(const ExactCurve& a, const ExactCurve& b) {
  for (const auto& [rate, value] : a) {
    const auto other = b.find(rate);
    if (other != b.end() && std::abs(other->second - value) > 1e-12 * std::abs(value)) return false;
  }
  return true;
}

// The x column of the k-th of n point sets, shifted sideways by about 1% of the axis so that
// error bars at the same shear rate do not hide each other.
std::string dodged_x(std::size_t k, std::size_t n, bool logarithmic, double low, double high) {
  const double step = static_cast<double>(k) - 0.5 * static_cast<double>(n - 1);
  if (logarithmic) return "($1*" + number(std::pow(high / low, 0.012 * step), 10) + ")";
  return "($1+" + number(0.012 * step * std::max(high - low, 1e-300), 10) + ")";
}

// One panel of the seed paper's Figs. 2-5: one steady-shear observable, measured mean ±
// standard error against shear rate for each point set, with the exact value joined as a line
// (one line per set of mutually consistent exact values). Adds its blocks to the data of chart
// `chart` and returns its axes and plot command; nothing when no run measured the observable.
std::optional<std::string> steady_shear_panel(const Comparison& comparison, const std::string& observable,
                                              const std::string& chart, DataFile& data) {
  std::vector<std::pair<std::string, std::vector<std::pair<double, const ObservableResult*>>>> sets;
  std::vector<double> rates, values;
  for (const auto& set : point_sets(comparison)) {
    std::vector<std::pair<double, const ObservableResult*>> points;
    for (const auto* run : set.runs)
      if (const auto* o = run->observable(observable); o && std::isfinite(o->mean)) {
        points.emplace_back(*parameter(*run, "shear_rate"), o);
        rates.push_back(points.back().first);
        values.push_back(o->mean);
        if (o->reference) values.push_back(*o->reference);
      }
    std::stable_sort(points.begin(), points.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    if (!points.empty()) sets.emplace_back(set.title, std::move(points));
  }
  if (sets.empty()) return std::nullopt;
  const auto [low, high] = std::minmax_element(rates.begin(), rates.end());
  const bool logarithmic = spans_more_than_a_decade(rates);

  std::vector<std::string> curves;
  std::vector<std::pair<std::string, ExactCurve>> exact;
  for (const auto& [title, points] : sets) {
    std::string rows;
    ExactCurve curve;
    for (const auto& [rate, o] : points) {
      rows += number(rate, 10) + " " + number(o->mean, 10) + " " + number(o->standard_error, 10) + "\n";
      if (o->reference) curve.emplace(rate, *o->reference);
    }
    const int block = data.add(title + ": shear_rate mean stderr of " + observable, rows);
    curves.push_back(source(chart, block) + " using " +
                     dodged_x(curves.size(), sets.size(), logarithmic, *low, *high) +
                     ":2:3 with yerrorbars " + point_style(curves.size()) +
                     " ps 1.3 lw 1.5 title " + gnuplot_string(title));
    if (curve.empty()) continue;
    auto same = std::find_if(exact.begin(), exact.end(),
                             [&](const auto& e) { return consistent(e.second, curve); });
    if (same == exact.end())
      exact.emplace_back(title, curve);
    else
      same->second.insert(curve.begin(), curve.end());
  }
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const std::string title = exact.size() == 1 ? "exact" : "exact, " + exact[i].first;
    std::string rows;
    for (const auto& [rate, value] : exact[i].second)
      rows += number(rate, 10) + " " + number(value, 10) + "\n";
    const int block = data.add(title + ": shear_rate reference of " + observable, rows);
    curves.push_back(source(chart, block) + " using 1:2 with lines lw 2 lc rgb 'black' dt " +
                     std::to_string(i + 1) + " title " + gnuplot_string(title));
  }
  return "unset logscale\nset xlabel 'shear rate (reduced, 1/lambda_H)'\nset ylabel " +
         gnuplot_string(axis_label(observable)) + "\nset grid\n" + (logarithmic ? "set logscale x\n" : "") +
         (spans_more_than_a_decade(values) ? "set logscale y\nset format y '%g'\n" : "set format y '% h'\n") +
         "set autoscale fix\nset offsets graph 0.04, graph 0.04, graph 0.06, graph 0.06\nplot " +
         joined_curves(curves) + "\n";
}

// How one point set of a steady-shear figure agrees with the exact values over its shear rates:
// "sph: within 4 standard errors of the exact value at 5 of 7 shear rates, the largest deviation
// +12 standard errors at shear_rate=10" (or, noise-free, within 0.1% and the largest relative
// error), and how many shear rates were not judged, unconverged (accuracy.h); nothing when no
// run has an exact value of the observable.
std::optional<std::string> set_agreement(const PointSet& set, const std::string& observable) {
  std::size_t judged = 0, agreeing = 0, not_judged = 0;
  bool noisy = false;
  std::optional<std::pair<double, double>> worst;  // (signed size, shear rate)
  for (const auto* run : set.runs) {
    const auto* o = run->observable(observable);
    if (o == nullptr || !o->reference || !std::isfinite(o->mean)) continue;
    if (unconverged(*o)) {
      ++not_judged;
      continue;
    }
    ++judged;
    if (agrees(*o)) ++agreeing;
    const auto z = standard_errors_off(*o);
    const auto relative = relative_error(*o);
    noisy = noisy || z.has_value();
    const std::optional<double> size =
        z ? z : relative ? std::optional<double>((o->mean >= *judged_reference(*o) ? 1.0 : -1.0) * *relative) : std::nullopt;
    if (size && (!worst || std::abs(*size) > std::abs(worst->first)))
      worst = std::make_pair(*size, *parameter(*run, "shear_rate"));
  }
  const std::string unjudged = count_of(not_judged, "shear rate") + " not judged, their windows shorter than " +
                               number(kConvergedCorrelationTimes) + " correlation times (unconverged)";
  if (judged == 0) return not_judged == 0 ? std::nullopt : std::optional<std::string>(set.title + ": " + unjudged);
  std::string sentence = set.title + ": within " +
                         (noisy ? number(kAgreementStandardErrors) + " standard errors" : percent(kNoiseFreeTolerance)) +
                         " of the exact value at " + std::to_string(agreeing) + " of " +
                         count_of(judged, "shear rate");
  if (worst) {
    const std::string size = noisy ? signed_standard_errors(worst->first) + " standard errors"
                                   : std::string(worst->first >= 0.0 ? "+" : "-") + percent(std::abs(worst->first));
    sentence += ", the largest deviation " + size + " at shear_rate=" + number(worst->second, 10);
  }
  return not_judged == 0 ? sentence : sentence + "; " + unjudged;
}

// The sentence of a steady-shear figure: per observable, how each point set agrees with the
// exact values.
std::string steady_shear_sentence(const Comparison& comparison, const SteadyShearFigure& figure) {
  std::string sentence;
  for (const auto& observable : figure.observables) {
    std::string parts;
    for (const auto& set : point_sets(comparison))
      if (auto part = set_agreement(set, observable)) parts += (parts.empty() ? "" : "; ") + *part;
    if (!parts.empty()) sentence += (sentence.empty() ? "" : " ") + observable + ": " + parts + ".";
  }
  return sentence.empty() ? "No run has an exact value to compare with." : sentence;
}

// One of the seed paper's Figs. 2-5 (kSteadyShearFigures): a panel per observable, the caption
// ending with the sentence of the numbers; nothing when no run measured any of them.
std::optional<Chart> steady_shear_chart(const Comparison& comparison, const SteadyShearFigure& figure) {
  DataFile data;
  std::vector<std::pair<std::string, std::string>> panels;  // (observable, commands)
  for (const auto& observable : figure.observables)
    if (auto panel = steady_shear_panel(comparison, observable, figure.name, data))
      panels.emplace_back(observable, *panel);
  if (panels.empty()) return std::nullopt;
  std::string plot;
  if (panels.size() == 1) {
    plot = "set title " + gnuplot_string(figure.title) + "\nset key outside right top box\n" + panels[0].second;
  } else {
    plot = "set multiplot layout 1," + std::to_string(panels.size()) + " title " + gnuplot_string(figure.title) +
           "\nset key top left box\n";
    for (const auto& [observable, commands] : panels)
      plot += "set title " + gnuplot_string(observable) + "\n" + commands;
    plot += "unset multiplot\n";
  }
  return Chart{figure.name,
               figure.title + ": mean ± standard error of each finished run (point sets shifted "
                              "slightly sideways), exact value as a line. " +
                   figure.note + " " + steady_shear_sentence(comparison, figure),
               data.text(), plot + "unset logscale\nset format y '% h'\n"};
}
}  // namespace

std::vector<Chart> steady_shear_charts(const Comparison& comparison) {
  std::vector<Chart> out;
  for (const auto& figure : kSteadyShearFigures)
    if (auto chart = steady_shear_chart(comparison, figure)) out.push_back(std::move(*chart));
  return out;
}

}  // namespace qflow::compare::report
