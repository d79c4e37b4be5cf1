// Linear viscoelasticity by Green-Kubo at rest (compare/green_kubo.h; compare/report/charts.h):
// the relaxation modulus G(t) of every run that measured it against the exact Hookean
// n kT e^(-t/lambda_H), and the storage and loss moduli against the Maxwell forms, each
// caption ending with the measured eta_p = integral of G and the largest deviations.
#include <algorithm>
#include <cmath>

#include "compare/report/charts.h"
#include "compare/report/format.h"
#include "compare/report/runs.h"

namespace qflow::compare::report {
namespace {

std::vector<const RunRecord*> green_kubo_runs(const Comparison& comparison) {
  std::vector<const RunRecord*> out;
  for (const auto& run : comparison.runs)
    if (finished(run) && run.green_kubo) out.push_back(&run);
  return out;
}

// The largest |measured - exact| / stderr over the points (stderr > 0), and where.
std::pair<double, double> largest_deviation(const std::vector<double>& at, const std::vector<double>& value,
                                            const std::vector<double>& error, const std::vector<double>& exact) {
  std::pair<double, double> worst{0.0, 0.0};
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!(error[i] > 0.0)) continue;
    const double z = std::abs(value[i] - exact[i]) / error[i];
    if (z > worst.first) worst = {z, at[i]};
  }
  return worst;
}

// "ensemble: eta_p = 3.66e-3 ± 3.6e-4 against n kT lambda_H = 4.14e-3 (-1.4 s.e.); G(t) within
// 1.5 s.e. of the exponential at every lag (largest at t = 0.85)".
std::string modulus_sentence(const RunRecord& run) {
  const GreenKuboCurves& g = *run.green_kubo;
  const auto [z, at] = largest_deviation(g.lag, g.modulus, g.modulus_stderr, g.modulus_reference);
  return run.label + ": eta_p = " + number(g.viscosity, 3) + " ± " + number(g.viscosity_stderr, 2) +
         " against n kT lambda_H = " + number(g.viscosity_reference, 4) + " (" +
         signed_standard_errors((g.viscosity - g.viscosity_reference) / g.viscosity_stderr) + " s.e.); G(t) within " +
         number(z, 2) + " s.e. of the exponential at every lag to " + number(g.cutoff, 3) + " (largest at t = " +
         number(at, 3) + ")";
}

std::string moduli_sentence(const RunRecord& run) {
  const GreenKuboCurves& g = *run.green_kubo;
  const double storage = largest_deviation(g.omega, g.storage, g.storage_stderr, g.storage_reference).first;
  const double loss = largest_deviation(g.omega, g.loss, g.loss_stderr, g.loss_reference).first;
  return run.label + ": G' within " + number(storage, 2) + " s.e., G'' within " + number(loss, 2) +
         " s.e. of the Maxwell forms";
}

// Rows "x value stderr exact" of one run's curve.
std::string curve_rows(const std::vector<double>& x, const std::vector<double>& value,
                       const std::vector<double>& error, const std::vector<double>& exact) {
  std::string rows;
  for (std::size_t i = 0; i < x.size(); ++i)
    rows += number(x[i], 10) + " " + number(value[i], 10) + " " + number(error[i], 10) + " " + number(exact[i], 10) + "\n";
  return rows;
}

// G(t) of every run, with the exact exponential of the first (the same n kT and lambda_H).
std::optional<Chart> modulus_chart(const std::vector<const RunRecord*>& runs) {
  if (runs.empty()) return std::nullopt;
  const std::string name = "green_kubo_modulus";
  DataFile data;
  std::vector<std::string> curves;
  std::string sentences;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const GreenKuboCurves& g = *runs[i]->green_kubo;
    const int block = data.add(runs[i]->label + ": lag G stderr exact", curve_rows(g.lag, g.modulus, g.modulus_stderr, g.modulus_reference));
    curves.push_back(source(name, block) + " using 1:2:3 with yerrorbars " + point_style(i) + " title " +
                     gnuplot_string(runs[i]->label));
    if (i == 0) curves.push_back(source(name, block) + " using 1:4 with lines lw 2 lc rgb 'black' title 'exact n kT e^{-t/lambda_H}'");
    sentences += (sentences.empty() ? "" : "; ") + modulus_sentence(*runs[i]);
  }
  return Chart{name,
               "Linear viscoelasticity by Green-Kubo at rest: the relaxation modulus G(t) = (V/kT) <tau_xy(t) "
               "tau_xy(0)> of the polymer stress (rho0 v0^2; standard errors from blocks of the window) against "
               "the exact Hookean n kT e^(-t/lambda_H), and eta_p its integral. " + sentences + ".",
               data.text(),
               "set title 'Green-Kubo: G(t) at rest'\nset xlabel 't (lambda_H)'\nset ylabel 'G(t) (rho0 v0^2)'\n"
               "set key top right\nset grid\nplot " + joined_curves(curves) + "\n"};
}

// G'(omega) and G''(omega) of every run against the Maxwell forms, log axes.
std::optional<Chart> moduli_chart(const std::vector<const RunRecord*>& runs) {
  if (runs.empty()) return std::nullopt;
  const std::string name = "green_kubo_moduli";
  DataFile data;
  std::vector<std::string> curves;
  std::string sentences;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const GreenKuboCurves& g = *runs[i]->green_kubo;
    const int storage = data.add(runs[i]->label + ": omega G' stderr Maxwell", curve_rows(g.omega, g.storage, g.storage_stderr, g.storage_reference));
    const int loss = data.add(runs[i]->label + ": omega G'' stderr Maxwell", curve_rows(g.omega, g.loss, g.loss_stderr, g.loss_reference));
    curves.push_back(source(name, storage) + " using 1:2:3 with yerrorbars " + point_style(2 * i) + " title " +
                     gnuplot_string(runs[i]->label + " storage"));
    curves.push_back(source(name, loss) + " using 1:2:3 with yerrorbars " + point_style(2 * i + 1) + " title " +
                     gnuplot_string(runs[i]->label + " loss"));
    if (i == 0) {
      curves.push_back(source(name, storage) + " using 1:4 with lines lw 2 lc rgb 'black' title 'Maxwell storage'");
      curves.push_back(source(name, loss) + " using 1:4 with lines lw 2 dt 2 lc rgb 'black' title 'Maxwell loss (dashed)'");
    }
    sentences += (sentences.empty() ? "" : "; ") + moduli_sentence(*runs[i]);
  }
  return Chart{name,
               "Storage and loss moduli from G(t), G'(omega) = omega int G sin(omega t) dt and G''(omega) = "
               "omega int G cos(omega t) dt, against the Maxwell forms G0 (omega lambda)^2 / (1 + (omega "
               "lambda)^2) and G0 omega lambda / (1 + (omega lambda)^2), G0 = n kT. " + sentences + ".",
               data.text(),
               "set title 'Green-Kubo: storage and loss moduli'\nset xlabel 'omega (1/lambda_H)'\n"
               "set ylabel 'modulus (rho0 v0^2)'\nset logscale xy\nset key bottom right\nset grid\nplot " +
                   joined_curves(curves) + "\n"};
}

}  // namespace

std::vector<Chart> green_kubo_charts(const Comparison& comparison) {
  const auto runs = green_kubo_runs(comparison);
  return built(modulus_chart(runs), moduli_chart(runs));
}

}  // namespace qflow::compare::report
