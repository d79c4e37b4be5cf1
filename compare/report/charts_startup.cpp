// Start-up of shear from equilibrium (compare/report/charts.h): the measured series of up to
// four runs against their exact curves, and the seed paper's Fig. 6, <Q^2>(t)/<Q^2>_eq at its
// start-up rate, with a sentence on how each method follows the exact curve.
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "compare/report/charts.h"
#include "compare/report/format.h"
#include "compare/report/runs.h"
#include "compare/statistics.h"

namespace qflow::compare::report {
namespace {

constexpr std::size_t kMaxStartupRuns = 4;    // runs whose start-up curves are drawn
constexpr std::size_t kMaxStartupSeries = 3;  // series per run without tau_xy or q2_ratio
constexpr std::size_t kMaxPlottedSeriesPoints = 200;  // measured start-up points drawn per series

// The shear rate of the seed paper's start-up run (its Fig. 6), 10/64 in 1/lambda_H.
constexpr double kSeedPaperStartupRate = 0.15625;

// The series of a finished run drawn against their exact start-up curves: tau_xy and q2_ratio
// when present, else every series with a reference (at most three).
std::vector<const Series*> startup_series(const RunRecord& run) {
  std::vector<const Series*> with_reference, preferred;
  if (!finished(run)) return with_reference;
  for (const auto& s : run.series) {
    if (s.reference.empty() || s.reference.size() != s.time.size() ||
        s.value.size() != s.time.size())
      continue;
    with_reference.push_back(&s);
    if (s.name == "tau_xy" || s.name == "q2_ratio") preferred.push_back(&s);
  }
  if (!preferred.empty()) return preferred;
  if (with_reference.size() > kMaxStartupSeries) with_reference.resize(kMaxStartupSeries);
  return with_reference;
}

// Up to four runs whose start-up curves are drawn (indices into the comparison), taken in turn
// from each method so that every method with such series shows at least one run.
std::vector<std::size_t> startup_runs(const Comparison& comparison) {
  std::vector<std::vector<std::size_t>> queues;
  for (const auto& method : methods(comparison)) {
    queues.emplace_back();
    for (std::size_t i = 0; i < comparison.runs.size(); ++i)
      if (method_name(comparison.runs[i]) == method && !startup_series(comparison.runs[i]).empty())
        queues.back().push_back(i);
  }
  std::vector<std::size_t> out;
  for (std::size_t turn = 0; out.size() < kMaxStartupRuns; ++turn) {
    bool any = false;
    for (const auto& queue : queues) {
      if (turn >= queue.size() || out.size() == kMaxStartupRuns) continue;
      out.push_back(queue[turn]);
      any = true;
    }
    if (!any) break;
  }
  std::sort(out.begin(), out.end());
  return out;
}

// One panel of a chart of time series: a series of a run against its exact curve.
struct SeriesPanel {
  std::string title;
  const Series* series;
};

// Time series against their exact curves, one panel each: measured points (thinned to about
// 200) and the exact curve as a line. Adds the blocks to the data of chart `chart`.
std::string series_panels_plot(const std::string& chart, const std::string& title,
                               const std::vector<SeriesPanel>& panels, DataFile& data) {
  std::string plot = "set multiplot layout 1," + std::to_string(panels.size()) + " title " +
                     gnuplot_string(title) + "\n" +
                     "set xlabel 'time t (reduced, lambda_H)'\nset key below\nset grid\n";
  for (const auto& [panel_title, s] : panels) {
    std::string rows;
    for (std::size_t i = 0; i < s->time.size(); ++i)
      rows += number(s->time[i], 10) + " " + number(s->value[i], 10) + " " +
              number(s->reference[i], 10) + "\n";
    const int block = data.add(panel_title + ", " + s->name + ": time measured exact", rows);
    const std::size_t stride = std::max<std::size_t>(1, s->time.size() / kMaxPlottedSeriesPoints);
    plot += "set title " + gnuplot_string(panel_title) + "\n" + "set ylabel " +
            gnuplot_string(axis_label(s->name)) + "\n" + "plot " + source(chart, block) +
            " using 1:2 every " + std::to_string(stride) + " with points " + point_style(0) +
            " ps 0.6 title 'measured', \\\n     " + source(chart, block) +
            " using 1:3 with lines lw 2 lc rgb 'black' title 'exact'\n";
  }
  return plot + "unset multiplot\n";
}

// Start-up of shear from equilibrium for one run: each chosen series against time, one panel
// per series.
Chart startup_chart(const RunRecord& run, std::size_t index) {
  const std::string name = "startup_run" + std::to_string(index);
  std::vector<SeriesPanel> panels;
  for (const auto* s : startup_series(run)) panels.push_back({s->name, s});
  DataFile data;
  const std::string plot =
      series_panels_plot(name, "Start-up of shear from equilibrium: " + run.label, panels, data);
  return Chart{
      name,
      "Start-up of shear from equilibrium, run " + run.label +
          ": measured series (points) and exact curve (line).",
      data.text(), plot};
}

// The q2_ratio series of a finished run at the seed paper's start-up rate, with its exact curve.
const Series* seed_paper_startup_series(const RunRecord& run) {
  const auto rate = parameter(run, "shear_rate");
  if (!finished(run) || !rate || std::abs(*rate - kSeedPaperStartupRate) > 1e-12 * kSeedPaperStartupRate)
    return nullptr;
  for (const auto& s : run.series)
    if (s.name == "q2_ratio" && !s.time.empty() && s.reference.size() == s.time.size() &&
        s.value.size() == s.time.size())
      return &s;
  return nullptr;
}

constexpr std::size_t kResidualBlocks = 10;  // blocks of the residual of a start-up curve
constexpr double kStartupWindow = 10.0;       // the start-up Fig. 6 shows and judges [lambda_H]

// Whether a run's numbers carry no statistical error (a deterministic solver: every observable
// with an exact value has standard error 0).
bool noise_free(const RunRecord& run) {
  for (const auto& o : run.observables)
    if (o.reference && o.standard_error > 0.0) return false;
  return true;
}

// The points of a series up to time `end`.
Series series_until(const Series& s, double end) {
  Series out{s.name, {}, {}, {}};
  for (std::size_t i = 0; i < s.time.size() && s.time[i] <= end; ++i) {
    out.time.push_back(s.time[i]);
    out.value.push_back(s.value[i]);
    out.reference.push_back(s.reference[i]);
  }
  return out;
}

// How a start-up curve follows its exact curve: "sph: over 0 <= t <= 10 the measured
// q2_ratio lies on average 0.027 ± 0.004 above the exact curve (+6.8 standard errors, block
// average of measured - exact over 10 blocks; rms deviation 0.03)", or for a noise-free method
// the largest |measured - exact|.
std::string startup_sentence(const std::string& label, const Series& s, bool deterministic) {
  std::vector<double> residuals;
  double squares = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < s.time.size(); ++i) {
    const double r = s.value[i] - s.reference[i];
    if (!std::isfinite(r)) continue;
    residuals.push_back(r);
    squares += r * r;
    largest = std::max(largest, std::abs(r));
  }
  const std::string span = "over " + number(s.time.front(), 3) + " <= t <= " + number(s.time.back(), 3);
  if (residuals.size() < kResidualBlocks) return label + ": too few points " + span + " to judge";
  const BlockEstimate e = block_average(residuals, kResidualBlocks);
  const double rms = std::sqrt(squares / static_cast<double>(residuals.size()));
  if (deterministic || !(e.standard_error > 0.0))
    return label + ": " + span + " the largest |measured - exact| of " + s.name + " is " + number(largest, 3);
  const double z = e.mean / e.standard_error;
  return label + ": " + span + " the measured " + s.name + " lies on average " + number(std::abs(e.mean), 2) +
         " ± " + number(e.standard_error, 2) + (e.mean >= 0.0 ? " above" : " below") + " the exact curve (" +
         signed_standard_errors(z) + " standard errors; block average of measured - exact over " +
         std::to_string(kResidualBlocks) + " blocks), rms deviation " + number(rms, 2);
}

// The seed paper's Fig. 6: <Q^2>(t)/<Q^2>_eq in start-up of shear from equilibrium at
// gdot = 0.15625 over the first 10 lambda_H, one panel per method (its finest run at that
// rate), against the exact curve (MODEL.md section 6); nothing when no run ran at that rate.
std::optional<Chart> seed_paper_startup_chart(const Comparison& comparison) {
  const std::string name = "fig6_startup_q2";
  std::vector<std::pair<const RunRecord*, Series>> shown;
  for (const auto& method : methods(comparison)) {
    const RunRecord* finest = nullptr;
    const Series* series = nullptr;
    for (const auto* run : runs_of(comparison, method))
      if (const Series* s = seed_paper_startup_series(*run)) finest = run, series = s;
    if (series != nullptr) shown.emplace_back(finest, series_until(*series, kStartupWindow));
  }
  if (shown.empty()) return std::nullopt;
  std::vector<SeriesPanel> panels;
  std::string sentences;
  for (const auto& [run, series] : shown) {
    panels.push_back({run->label, &series});
    sentences += (sentences.empty() ? "" : "; ") + startup_sentence(run->label, series, noise_free(*run));
  }
  DataFile data;
  const std::string title = "Fig. 6 of the seed paper: <Q^2>(t)/<Q^2>_eq in start-up of shear at gdot = " +
                            number(kSeedPaperStartupRate, 6);
  const std::string plot = series_panels_plot(name, title, panels, data);
  return Chart{name,
               title + ", from equilibrium at t = 0, the first " + number(kStartupWindow) +
                   " lambda_H: measured (points, the average over the run's dumbbells or particles) and the exact Hookean curve 1 + Wi^2 (1 - (1 + t) e^-t) "
                       "of 2D (line; 1 + 2 Wi^2 (...)/3 in 3D). " + sentences + ".",
               data.text(), plot};
}

}  // namespace

std::vector<Chart> startup_charts(const Comparison& comparison) {
  std::vector<Chart> out;
  for (const std::size_t i : startup_runs(comparison)) out.push_back(startup_chart(comparison.runs[i], i));
  if (auto chart = seed_paper_startup_chart(comparison)) out.push_back(std::move(*chart));
  return out;
}

}  // namespace qflow::compare::report
