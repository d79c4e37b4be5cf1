// The Q scatter of SPH particles, the seed paper's Fig. 7 (compare/report/charts.h): the
// connector vectors of every particle at each recorded time against the exact Gaussian of
// start-up from equilibrium, with its second moments in the caption.
#include <algorithm>
#include <cmath>

#include "compare/report/charts.h"
#include "compare/report/format.h"
#include "compare/report/runs.h"

namespace qflow::compare::report {
namespace {

// The radius, in standard deviations, of the drawn contour of an exact Gaussian: it holds
// 1 - e^-2 = 86% of a 2D Gaussian's points.
constexpr double kScatterContourRadius = 2.0;

// Rows "x y" of the ellipse (Q - 0)^T C^-1 (Q - 0) = r^2 of the 2 x 2 covariance (xx, xy, yy),
// through its Cholesky factor L (Q = r L (cos s, sin s)).
std::string covariance_ellipse(const std::vector<double>& c, double radius) {
  const double l11 = std::sqrt(c[0]), l21 = c[1] / l11, l22 = std::sqrt(std::max(c[2] - l21 * l21, 0.0));
  std::string rows;
  for (int k = 0; k <= 120; ++k) {
    const double s = 2.0 * M_PI * k / 120.0, u = radius * std::cos(s), v = radius * std::sin(s);
    rows += number(l11 * u, 8) + " " + number(l21 * u + l22 * v, 8) + "\n";
  }
  return rows;
}

// A second moment of a scatter's N points against its exact value: the sample mean of x_a x_b
// (a Gaussian with zero mean), its ratio to the exact value and the deviation in standard
// errors of the Gaussian estimator, Var(x_a x_b) = C_aa C_bb + C_ab^2 over N points (MODEL.md
// section 6), the points taken as independent: "<Q_x^2> 1.02 x exact (+0.8 s.e.)".
std::string moment_against_exact(const std::string& name, const std::vector<double>& a, const std::vector<double>& b,
                                 double c_aa, double c_bb, double c_ab) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  const double n = static_cast<double>(a.size()), mean = sum / n;
  const double standard_error = std::sqrt((c_aa * c_bb + c_ab * c_ab) / n);
  std::string text = name + " " + number(mean, 3);
  if (c_ab != 0.0) text += " = " + number(mean / c_ab, 3) + " x exact";
  return text + " (" + signed_standard_errors((mean - c_ab) / standard_error) + " s.e.)";
}

// The sentence of a scatter chart: at each time, <Q_x^2> and <Q_x Q_y> against the exact
// start-up covariance.
std::string scatter_sentence(const RunRecord& run) {
  std::string sentence;
  for (const auto& s : run.scatters) {
    if (s.reference_covariance.size() != 3 || s.x.empty()) continue;
    const double xx = s.reference_covariance[0], xy = s.reference_covariance[1], yy = s.reference_covariance[2];
    sentence += (sentence.empty() ? "" : "; ") + std::string("t = ") + number(s.time, 3) + ": " +
                moment_against_exact("<Q_x^2>", s.x, s.x, xx, xx, xx) + ", " +
                moment_against_exact("<Q_x Q_y>", s.x, s.y, xx, yy, xy);
  }
  if (sentence.empty()) return "No exact covariance is known for these times.";
  return run.label + ", in kT/H: " + sentence +
         " (standard errors of the Gaussian estimator over the points, taken as independent).";
}

// The seed paper's Fig. 7 for one run: the (Q_x, Q_y) of every particle at each recorded
// time (sph.scatter_times), a panel each, with the exact Gaussian's 2-sigma contour.
Chart scatter_chart(const RunRecord& run, std::size_t index) {
  const std::string name = "fig7_q_scatter_run" + std::to_string(index);
  const std::size_t panels = run.scatters.size(), columns = std::min<std::size_t>(3, panels);
  DataFile data;
  std::string plot = "set multiplot layout " + std::to_string((panels + columns - 1) / columns) + "," +
                     std::to_string(columns) + " title " +
                     gnuplot_string("Fig. 7 of the seed paper: Q_x-Q_y of every particle, " + run.label) +
                     "\nset xlabel 'Q_x (sqrt(kT/H))'\nset ylabel 'Q_y (sqrt(kT/H))'\nset key top left\nset grid\n";
  for (const auto& s : run.scatters) {
    std::string rows;
    for (std::size_t i = 0; i < s.x.size(); ++i) rows += number(s.x[i], 6) + " " + number(s.y[i], 6) + "\n";
    const std::string when = "t = " + number(s.time, 3);
    const int points = data.add(when + ": Q_x Q_y", rows);
    plot += "set title " + gnuplot_string(when) + "\nplot " + source(name, points) + " using 1:2 with points " + point_style(0) +
            " ps 0.3 title 'particles'";
    if (s.reference_covariance.size() == 3) {
      const int contour = data.add(when + ": exact 2-sigma contour", covariance_ellipse(s.reference_covariance,
                                                                                       kScatterContourRadius));
      plot += ", \\\n     " + source(name, contour) + " using 1:2 with lines lw 2 lc rgb 'black' title 'exact, 2 sigma'";
    }
    plot += "\n";
  }
  return Chart{name,
               "Fig. 7 of the seed paper, run " + run.label +
                   ": the connector vector (Q_x, Q_y) of every particle (and dumbbell) at each recorded "
                   "time, in sqrt(kT/H) (multiply by C2 for L0), and the contour at 2 standard deviations of "
                   "the exact Gaussian of Hookean dumbbells started from equilibrium at t = 0 (MODEL.md "
                   "section 6; 86% of its points inside). " + scatter_sentence(run),
               data.text(), plot + "unset multiplot\n"};
}

}  // namespace

std::vector<Chart> scatter_charts(const Comparison& comparison) {
  std::vector<Chart> out;
  for (std::size_t i = 0; i < comparison.runs.size(); ++i)
    if (finished(comparison.runs[i]) && !comparison.runs[i].scatters.empty())
      out.push_back(scatter_chart(comparison.runs[i], i));
  return out;
}

}  // namespace qflow::compare::report
