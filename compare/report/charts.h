#pragma once
// The report's charts: what a chart is (gnuplot commands and the data they plot), the pieces
// the chart builders share, and the chart families, one file of builders each:
//   charts_steady_shear.cpp  the seed paper's Figs. 2-5 from a steady-shear sweep
//   charts_cost.cpp          speed against accuracy, and noise against the ensemble size
//   charts_couette.cpp       start-up Couette flow of the grid methods
//   charts_startup.cpp       start-up curves of single runs, and the seed paper's Fig. 6
//   charts_scatter.cpp       the Q scatters of SPH particles, the seed paper's Fig. 7
//   charts_stability.cpp     the stability maps
//   charts_green_kubo.cpp    G(t), G' and G'' by Green-Kubo at rest
//   charts_mechanism.cpp     the SPH particles' own motion against the background pressure
// A new family goes in a file of its own defining a FAMILY_charts function declared below,
// called from charts_of (charts.cpp) where its charts belong in the page.
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "compare/run_record.h"

namespace qflow::compare::report {

// A chart as gnuplot draws it: the data file NAME.dat and the commands that plot it once the
// terminal and output are set.
struct Chart {
  std::string name;     // file stem in charts/
  std::string caption;  // plain text, escaped when written into the page
  std::string data;     // content of NAME.dat
  std::string plot;     // gnuplot commands
};

// Every chart the comparison's records allow, in page order.
std::vector<Chart> charts_of(const Comparison& comparison);

// ---- The families, each chart's caption ending with a sentence from the numbers -----------

// The seed paper's Figs. 2-5 (tau_xy, N_1, eta_p and psi_1, <Q^2>/<Q^2>_eq against shear rate).
std::vector<Chart> steady_shear_charts(const Comparison& comparison);
// The relative error of the headline observable against CPU time, and its noise against N.
std::vector<Chart> cost_charts(const Comparison& comparison);
// Start-up Couette flow: u(h/2, t), its noise against N, and the velocity profiles.
std::vector<Chart> couette_charts(const Comparison& comparison);
// Start-up curves of up to four runs, and the seed paper's Fig. 6 (<Q^2>(t) at gdot 0.15625).
std::vector<Chart> startup_charts(const Comparison& comparison);
// The seed paper's Fig. 7: the Q scatters of each run with sph.scatter_times.
std::vector<Chart> scatter_charts(const Comparison& comparison);
// One stability map per method of the comparison's map.
std::vector<Chart> stability_charts(const Comparison& comparison);
// G(t) by Green-Kubo against n kT e^(-t/lambda_H), and G', G'' against the Maxwell forms.
std::vector<Chart> green_kubo_charts(const Comparison& comparison);
// The sph runs' peculiar velocity, Eq. 28 spread and <Q^2> excess against the background
// pressure, one curve per fluid (dimension, particles, Reynolds number, dumbbells, shear rate).
std::vector<Chart> mechanism_charts(const Comparison& comparison);

// The sentence of a method's stability map for the conclusions: "ensemble stability map: 6 of
// 9 points stable; ...".
std::string stability_map_sentence(const Comparison& comparison, const std::string& method);

// ---- Pieces of the builders --------------------------------------------------------------

// The charts among `charts` (each a std::optional<Chart>) that were built, in order: a family's
// charts from the builders that may find nothing to draw.
template <typename... OptionalCharts>
std::vector<Chart> built(OptionalCharts... charts) {
  std::vector<Chart> out;
  (..., (charts ? out.push_back(std::move(*charts)) : void()));
  return out;
}

// Blocks of a gnuplot data file, separated by two blank lines and selected with `index`.
class DataFile {
 public:
  // Appends a block of rows, after a comment naming it, and returns its index.
  int add(const std::string& comment, const std::string& rows);
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  int blocks_ = 0;
};

// A gnuplot single-quoted string literal (quotes doubled, control characters made spaces).
std::string gnuplot_string(std::string_view text);

// The curves of one gnuplot `plot` command, separated as gnuplot continues a line.
std::string joined_curves(const std::vector<std::string>& curves);

// The gnuplot source of one block of a chart's data file.
std::string source(const std::string& chart, int block);

// The style of the i-th measured point set: its own colour and point type.
std::string point_style(std::size_t i);

// The axis label of an observable, in reduced units (MODEL.md section 5).
std::string axis_label(const std::string& observable);

// Whether values are all positive and span more than a decade, so a log axis shows them best.
bool spans_more_than_a_decade(const std::vector<double>& values);

// The N^-1/2 law through the point (n0, y0), dashed in the colour of a point set's style.
std::string inverse_root_law(double n0, double y0, const std::string& style, const std::string& method);

}  // namespace qflow::compare::report
