#include "compare/report.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "compare/statistics.h"

namespace qflow::compare {
namespace {

namespace fs = std::filesystem;

constexpr double kAgreementStandardErrors = 4.0;  // "within 4 standard errors of the exact value"
constexpr double kNoiseFreeTolerance = 1e-3;      // relative agreement of results without noise
constexpr double kTargetRelativeError = 0.01;     // the "1% error" of the cost sentences
constexpr std::size_t kMaxStartupRuns = 4;
constexpr std::size_t kMaxStartupSeries = 3;
constexpr std::size_t kMaxPlottedSeriesPoints = 200;  // measured start-up points drawn per series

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

// The shear rate of the seed paper's start-up run (its Fig. 6), 10/64 in 1/lambda_H.
constexpr double kSeedPaperStartupRate = 0.15625;

// ---------------------------------------------------------------------------------------------
// Formatting

// A number with `digits` significant digits.
std::string number(double x, int digits = 4) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

// A number of standard errors with its sign and one decimal, e.g. "+2.1".
std::string signed_standard_errors(double z) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%+.1f", z);
  return buffer;
}

// A size in standard errors, e.g. "2.1 standard errors" or "1 standard error".
std::string standard_errors_text(double z) {
  const std::string size = number(z, 2);
  return size + (size == "1" ? " standard error" : " standard errors");
}

// A fraction as a percentage with three significant digits, e.g. "0.834%".
std::string percent(double fraction) { return number(100.0 * fraction, 3) + "%"; }

// "1 run" or "3 runs".
std::string count_of(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// Text safe inside HTML elements and attribute values.
std::string html_escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A gnuplot single-quoted string literal (quotes doubled, control characters made spaces).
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

// Swept parameters as text, e.g. "shear_rate=1, dumbbells=10000".
std::string parameter_list(const std::map<std::string, double>& parameters) {
  std::string out;
  for (const auto& [key, value] : parameters)
    out += (out.empty() ? "" : ", ") + key + "=" + number(value, 10);
  return out;
}
std::string parameter_list(const RunRecord& run) { return parameter_list(run.parameters); }

// The parameters of a run that set its resolution: all but the swept shear rate.
std::map<std::string, double> resolution(const RunRecord& run) {
  std::map<std::string, double> out = run.parameters;
  out.erase("shear_rate");
  return out;
}

// Where a result comes from, for a sentence: "at shear_rate=1, dumbbells=10000", or the
// run's label when it has no parameters.
std::string run_place(const RunRecord& run) {
  return run.parameters.empty() ? "in run " + run.label : "at " + parameter_list(run);
}

// The axis label of an observable, in reduced units (MODEL.md section 5).
std::string axis_label(const std::string& observable) {
  static const std::map<std::string, std::string> descriptions = {
      {"eta_p", "polymer viscosity eta_p"},      {"psi1", "first normal stress coefficient psi_1"},
      {"tau_xy", "polymer shear stress tau_xy"}, {"n1", "first normal stress difference N_1"},
      {"q2", "mean square extension <Q^2>"},     {"q2_ratio", "extension ratio <Q^2>/<Q^2>_eq"}};
  const auto found = descriptions.find(observable);
  return (found == descriptions.end() ? observable : found->second) + " (reduced)";
}

// ---------------------------------------------------------------------------------------------
// Files

// Writes a whole file under a temporary name and renames it into place.
void write_atomically(const fs::path& path, const std::string& content) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    if (!out) throw std::runtime_error("qflow report: cannot write " + temporary.string());
  }
  fs::rename(temporary, path);
}

// The whole content of a text file ("" when it cannot be read).
std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The first executable called `program` in the directories of PATH.
std::optional<fs::path> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::stringstream directories(path);
  std::string directory;
  while (std::getline(directories, directory, ':')) {
    if (directory.empty()) continue;
    const fs::path candidate = fs::path(directory) / program;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Accuracy of one observable against its exact value

// |mean - reference| / |reference|, where a nonzero reference is known and the value is finite.
std::optional<double> relative_error(const ObservableResult& o) {
  if (!o.reference || *o.reference == 0.0) return std::nullopt;
  const double relative = std::abs(o.mean - *o.reference) / std::abs(*o.reference);
  if (!std::isfinite(relative)) return std::nullopt;
  return relative;
}

// (mean - reference) / stderr: the deviation in standard errors, where both are known and the
// deviation is finite.
std::optional<double> standard_errors_off(const ObservableResult& o) {
  if (!o.reference || !(o.standard_error > 0.0)) return std::nullopt;
  const double z = (o.mean - *o.reference) / o.standard_error;
  if (!std::isfinite(z)) return std::nullopt;
  return z;
}

// Whether an observable has an exact value and agrees with it: within 4 standard errors for a noisy
// estimate, within 0.1% for a noise-free one (stderr 0, as from a continuum solver).
bool agrees(const ObservableResult& o) {
  if (!o.reference) return false;
  const double deviation = std::abs(o.mean - *o.reference);
  if (o.standard_error > 0.0) return deviation <= kAgreementStandardErrors * o.standard_error;
  return deviation <= kNoiseFreeTolerance * std::abs(*o.reference);
}

// The larger of the deviation and the standard error, relative to the exact value: a run has
// "reached 1% error" when this is at most 1%, so that luck alone does not count.
std::optional<double> error_bound(const ObservableResult& o) {
  const auto relative = relative_error(o);
  if (!relative) return std::nullopt;
  const double relative_stderr = o.standard_error / std::abs(*o.reference);
  if (!std::isfinite(relative_stderr)) return std::nullopt;
  return std::max(*relative, relative_stderr);
}

// ---------------------------------------------------------------------------------------------
// Runs

// Whether a run finished (its observables are judged; unstable and failed runs are not).
bool finished(const RunRecord& run) { return run.status == "ok"; }

// The value of one of the swept parameters of a run.
std::optional<double> parameter(const RunRecord& run, const std::string& key) {
  const auto found = run.parameters.find(key);
  if (found == run.parameters.end()) return std::nullopt;
  return found->second;
}

// The methods of a comparison, in the order of their first run.
std::vector<std::string> methods(const Comparison& comparison) {
  std::vector<std::string> out;
  for (const auto& run : comparison.runs)
    if (std::find(out.begin(), out.end(), run.method) == out.end()) out.push_back(run.method);
  return out;
}

// The runs of one method, in comparison order.
std::vector<const RunRecord*> runs_of(const Comparison& comparison, const std::string& method) {
  std::vector<const RunRecord*> out;
  for (const auto& run : comparison.runs)
    if (run.method == method) out.push_back(&run);
  return out;
}

// The names of the observables of some runs, in the order of their first appearance.
std::vector<std::string> observable_names(const std::vector<const RunRecord*>& runs) {
  std::vector<std::string> out;
  for (const auto* run : runs)
    for (const auto& o : run->observables)
      if (std::find(out.begin(), out.end(), o.name) == out.end()) out.push_back(o.name);
  return out;
}

// The observable the speed-accuracy chart and the cost sentences judge: eta_p (homogeneous
// shear) or u_mid_peak (start-up Couette flow, where the steady u_mid = 1/2 is trivially
// exact) when a finished run has a nonzero exact value of it, else the first such observable
// in run order.
std::optional<std::string> headline_observable(const Comparison& comparison) {
  std::optional<std::string> first;
  for (const auto& run : comparison.runs) {
    if (!finished(run)) continue;
    for (const auto& o : run.observables) {
      if (!relative_error(o)) continue;
      if (o.name == "eta_p" || o.name == "u_mid_peak") return o.name;
      if (!first) first = o.name;
    }
  }
  return first;
}

// ---------------------------------------------------------------------------------------------
// Conclusions

// "2 runs unstable: LABEL (reason, at t = 3.2); ..." for each status other than "ok", or
// "all 6 runs finished" when every run did.
std::vector<std::string> stability_sentences(const Comparison& comparison) {
  std::vector<std::pair<std::string, std::vector<const RunRecord*>>> by_status;
  for (const auto& run : comparison.runs) {
    if (finished(run)) continue;
    auto group = std::find_if(by_status.begin(), by_status.end(),
                              [&](const auto& g) { return g.first == run.status; });
    if (group == by_status.end()) group = by_status.insert(by_status.end(), {run.status, {}});
    group->second.push_back(&run);
  }
  if (by_status.empty())
    return {comparison.runs.size() == 1
                ? "the run finished"
                : "all " + count_of(comparison.runs.size(), "run") + " finished"};
  std::vector<std::string> out;
  for (const auto& [status, runs] : by_status) {
    std::string sentence = count_of(runs.size(), "run") + " " + status + ":";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const RunRecord& run = *runs[i];
      std::vector<std::string> details;
      if (run.failure_reason) details.push_back(*run.failure_reason);
      if (run.failure_time) details.push_back("at t = " + number(*run.failure_time));
      sentence += (i == 0 ? " " : "; ") + run.label;
      if (!details.empty())
        sentence += " (" + details[0] + (details.size() > 1 ? ", " + details[1] : "") + ")";
    }
    out.push_back(sentence);
  }
  return out;
}

// "ensemble: 14 of 14 observables within 4 standard errors of the exact value", counting every
// observable with an exact value over the method's finished runs.
std::string agreement_sentence(const std::string& method,
                               const std::vector<const RunRecord*>& runs) {
  std::size_t judged = 0, agreeing = 0;
  bool noise_free = false;
  for (const auto* run : runs) {
    if (!finished(*run)) continue;
    for (const auto& o : run->observables) {
      if (!o.reference) continue;
      ++judged;
      if (agrees(o)) ++agreeing;
      if (!(o.standard_error > 0.0)) noise_free = true;
    }
  }
  if (judged == 0) return method + ": no finished run has an observable with an exact value";
  return method + ": " + std::to_string(agreeing) + " of " + count_of(judged, "observable") +
         " within " + number(kAgreementStandardErrors) + " standard errors of the exact value" +
         (noise_free ? " (noise-free ones within " + percent(kNoiseFreeTolerance) + ")" : "");
}

// "ensemble: the largest deviation is eta_p at shear_rate=10 (2.1 standard errors above the
// exact value)", over the method's finished runs; nothing when no deviation is measurable.
std::optional<std::string> largest_deviation_sentence(const std::string& method,
                                                      const std::vector<const RunRecord*>& runs) {
  const RunRecord* worst_run = nullptr;
  const ObservableResult* worst = nullptr;
  double worst_z = 0.0;
  for (const auto* run : runs) {
    if (!finished(*run)) continue;
    for (const auto& o : run->observables) {
      const auto z = standard_errors_off(o);
      if (z && (worst == nullptr || std::abs(*z) > std::abs(worst_z))) {
        worst_run = run, worst = &o, worst_z = *z;
      }
    }
  }
  if (worst == nullptr) return std::nullopt;
  return method + ": the largest deviation is " + worst->name + " " + run_place(*worst_run) + " (" +
         standard_errors_text(std::abs(worst_z)) + " " + (worst_z >= 0.0 ? "above" : "below") +
         " the exact value)";
}

// "ensemble: reaching 1% error in eta_p took 0.8 CPU-s at dumbbells=10000": the cheapest
// finished run whose deviation and standard error are both within 1% of the exact value, or
// the closest run when none is; nothing when no run has an exact value of the observable.
std::optional<std::string> cost_sentence(const std::string& method,
                                         const std::vector<const RunRecord*>& runs,
                                         const std::string& headline) {
  const RunRecord* cheapest = nullptr;
  const RunRecord* closest = nullptr;
  double closest_bound = 0.0;
  for (const auto* run : runs) {
    const auto* o = run->observable(headline);
    if (!finished(*run) || o == nullptr) continue;
    const auto bound = error_bound(*o);
    if (!bound) continue;
    if (*bound <= kTargetRelativeError && (!cheapest || run->cost.cpu_s < cheapest->cost.cpu_s))
      cheapest = run;
    if (!closest || *bound < closest_bound) closest = run, closest_bound = *bound;
  }
  const std::string target = percent(kTargetRelativeError) + " error in " + headline;
  if (cheapest)
    return method + ": reaching " + target + " (deviation and standard error both below it) took " +
           number(cheapest->cost.cpu_s, 3) + " CPU-s " + run_place(*cheapest);
  if (closest)
    return method + ": no run reached " + target + " (closest: " + percent(closest_bound) + " in " +
           number(closest->cost.cpu_s, 3) + " CPU-s " + run_place(*closest) + ")";
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Charts

// A chart as gnuplot draws it: the data file NAME.dat and the commands that plot it once the
// terminal and output are set.
struct Chart {
  std::string name;     // file stem in charts/
  std::string caption;  // plain text, escaped when written into the page
  std::string data;     // content of NAME.dat
  std::string plot;     // gnuplot commands
};

// A chart that was drawn, or the reason it was not.
struct DrawnChart {
  Chart chart;
  std::optional<std::string> problem;
};

// Blocks of a gnuplot data file, separated by two blank lines and selected with `index`.
class DataFile {
 public:
  // Appends a block of rows, after a comment naming it, and returns its index.
  int add(const std::string& comment, const std::string& rows) {
    if (blocks_ > 0) text_ += "\n\n";
    text_ += "# " + comment + "\n" + rows;
    return blocks_++;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  int blocks_ = 0;
};

// The curves of one gnuplot `plot` command, separated as gnuplot continues a line.
std::string joined_curves(const std::vector<std::string>& curves) {
  std::string text;
  for (std::size_t k = 0; k < curves.size(); ++k) text += (k ? ", \\\n     " : "") + curves[k];
  return text;
}

// The gnuplot source of one block of a chart's data file.
std::string source(const std::string& chart, int block) {
  return gnuplot_string(chart + ".dat") + " index " + std::to_string(block);
}

// The style of the i-th measured point set: its own colour and point type.
std::string point_style(std::size_t i) {
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                  "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  static const int point_types[] = {7, 5, 9, 13, 11, 15};
  return std::string("lc rgb '") + colours[i % 8] + "' pt " + std::to_string(point_types[i % 6]);
}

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

// Whether values are all positive and span more than a decade, so a log axis shows them best.
bool spans_more_than_a_decade(const std::vector<double>& values) {
  if (values.empty()) return false;
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  return *low > 0.0 && *high > 10.0 * *low;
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
// error); nothing when no run has an exact value of the observable.
std::optional<std::string> set_agreement(const PointSet& set, const std::string& observable) {
  std::size_t judged = 0, agreeing = 0;
  bool noisy = false;
  std::optional<std::pair<double, double>> worst;  // (signed size, shear rate)
  for (const auto* run : set.runs) {
    const auto* o = run->observable(observable);
    if (o == nullptr || !o->reference || !std::isfinite(o->mean)) continue;
    ++judged;
    if (agrees(*o)) ++agreeing;
    const auto z = standard_errors_off(*o);
    const auto relative = relative_error(*o);
    noisy = noisy || z.has_value();
    const std::optional<double> size =
        z ? z : relative ? std::optional<double>((o->mean >= *o->reference ? 1.0 : -1.0) * *relative) : std::nullopt;
    if (size && (!worst || std::abs(*size) > std::abs(worst->first)))
      worst = std::make_pair(*size, *parameter(*run, "shear_rate"));
  }
  if (judged == 0) return std::nullopt;
  std::string sentence = set.title + ": within " +
                         (noisy ? number(kAgreementStandardErrors) + " standard errors" : percent(kNoiseFreeTolerance)) +
                         " of the exact value at " + std::to_string(agreeing) + " of " +
                         count_of(judged, "shear rate");
  if (worst)
    sentence += ", the largest deviation " +
                (noisy ? signed_standard_errors(worst->first) + " standard errors"
                       : (worst->first >= 0.0 ? "+" : "-") + percent(std::abs(worst->first))) +
                " at shear_rate=" + number(worst->second, 10);
  return sentence;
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
      if (comparison.runs[i].method == method && !startup_series(comparison.runs[i]).empty())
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

// The N^-1/2 law through the point (n0, y0), dashed in the colour of a point set's style.
std::string inverse_root_law(double n0, double y0, const std::string& style, const std::string& method) {
  return number(y0, 10) + " * sqrt(" + number(n0, 10) + " / x) with lines dt 2 " + style.substr(0, style.find(" pt")) +
         " title " + gnuplot_string(method + ": N^-1/2");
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

// ---- Start-up Couette flow (the grid methods) ----------------------------------------------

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
// ---- end start-up Couette ---------------------------------------------------------------------

// ---- The Q scatter of SPH particles (the seed paper's Fig. 7) ----------------------------------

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
// ---- end Q scatter ------------------------------------------------------------------------------

// ---- The stability map (compare/stability.h) --------------------------------------------------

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

std::vector<std::string> map_methods(const Comparison& comparison) {
  std::vector<std::string> out;
  for (const auto& p : comparison.stability)
    if (std::find(out.begin(), out.end(), p.method) == out.end()) out.push_back(p.method);
  return out;
}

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

// Every chart the comparison's records allow, in page order.
std::vector<Chart> charts_of(const Comparison& comparison) {
  std::vector<Chart> out;
  for (const auto& figure : kSteadyShearFigures)
    if (auto chart = steady_shear_chart(comparison, figure)) out.push_back(std::move(*chart));
  if (auto chart = speed_accuracy_chart(comparison)) out.push_back(std::move(*chart));
  if (auto chart = noise_chart(comparison)) out.push_back(std::move(*chart));
  if (auto chart = couette_mid_gap_chart(comparison)) out.push_back(std::move(*chart));
  if (auto chart = couette_noise_chart(comparison)) out.push_back(std::move(*chart));
  if (auto chart = couette_profiles_chart(comparison)) out.push_back(std::move(*chart));
  for (const std::size_t i : startup_runs(comparison))
    out.push_back(startup_chart(comparison.runs[i], i));
  if (auto chart = seed_paper_startup_chart(comparison)) out.push_back(std::move(*chart));
  for (std::size_t i = 0; i < comparison.runs.size(); ++i)
    if (finished(comparison.runs[i]) && !comparison.runs[i].scatters.empty())
      out.push_back(scatter_chart(comparison.runs[i], i));
  for (const auto& method : map_methods(comparison)) out.push_back(stability_chart(comparison, method));
  return out;
}

// The gnuplot script of a chart: the plot drawn once as PNG and once as SVG. The variable
// `suffix` (empty unless set on the command line) lets the report draw to temporary names.
std::string gnuplot_script(const Chart& chart) {
  std::string script = "# qflow report chart " + chart.name +
                       ". Re-plot inside this directory with: gnuplot " + chart.name + ".gp\n" +
                       "if (!exists(\"suffix\")) suffix = ''\nset encoding utf8\n";
  const std::pair<const char*, const char*> terminals[] = {
      {"png", "pngcairo size 1000,640 noenhanced font 'Sans,11' background rgb 'white'"},
      {"svg", "svg size 1000,640 noenhanced font 'Sans,11' background rgb 'white'"}};
  for (const auto& [extension, terminal] : terminals) {
    script += std::string("\nset terminal ") + terminal + "\n" + "set output " +
              gnuplot_string(chart.name + "." + extension) + ".suffix\n" + chart.plot +
              "unset output\n";
  }
  return script;
}

// The exit status and diagnostics of one gnuplot run.
struct GnuplotRun {
  int exit_status;
  std::string messages;
};

// Runs gnuplot on one script inside the charts directory, drawing to temporary names
// (suffix '.tmp'); its standard output and error are collected.
GnuplotRun run_gnuplot(const fs::path& gnuplot, const fs::path& charts, const std::string& script) {
  const fs::path log = charts / (script + ".log.tmp");
  std::string program = gnuplot.string(), option = "-e", suffix = "suffix='.tmp'", file = script;
  const std::string directory = charts.string(), log_name = log.string();
  char* argv[] = {program.data(), option.data(), suffix.data(), file.data(), nullptr};
  const pid_t pid = ::fork();
  if (pid < 0) return {-1, "cannot start gnuplot (fork failed)"};
  if (pid == 0) {
    const int input = ::open("/dev/null", O_RDONLY);
    const int output = ::open(log_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (input < 0 || output < 0 || ::chdir(directory.c_str()) != 0) ::_exit(126);
    ::dup2(input, STDIN_FILENO);
    ::dup2(output, STDOUT_FILENO);
    ::dup2(output, STDERR_FILENO);
    ::execv(argv[0], argv);
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  GnuplotRun result{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status),
                    read_text(log)};
  std::error_code ignored;
  fs::remove(log, ignored);
  return result;
}

// Writes a chart's data and script into charts/ and, when gnuplot is available, draws its PNG
// and SVG; returns the reason the drawing is missing, or nothing when it was drawn.
std::optional<std::string> draw(const Chart& chart, const fs::path& charts,
                                const std::optional<fs::path>& gnuplot) {
  write_atomically(charts / (chart.name + ".dat"), chart.data);
  write_atomically(charts / (chart.name + ".gp"), gnuplot_script(chart));
  if (!gnuplot) return "gnuplot was not found on PATH";
  const auto run = run_gnuplot(*gnuplot, charts, chart.name + ".gp");
  const fs::path png = charts / (chart.name + ".png"), svg = charts / (chart.name + ".svg");
  const fs::path png_temporary = png.string() + ".tmp", svg_temporary = svg.string() + ".tmp";
  std::optional<std::string> problem;
  if (run.exit_status != 0)
    problem =
        "gnuplot failed (exit status " + std::to_string(run.exit_status) + "):\n" + run.messages;
  else if (!fs::exists(png_temporary) || !fs::exists(svg_temporary))
    problem = "gnuplot wrote no PNG or no SVG:\n" + run.messages;
  if (problem) {
    std::error_code ignored;
    fs::remove(png_temporary, ignored);
    fs::remove(svg_temporary, ignored);
    return problem;
  }
  fs::rename(png_temporary, png);
  fs::rename(svg_temporary, svg);
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// The page

// The inline style sheet of the page.
const char* style_sheet() {
  return R"(body{font-family:sans-serif;margin:1.5em auto;max-width:78em;color:#222;padding:0 1em}
h1{margin-bottom:.2em}p.description{font-size:1.1em;color:#444}
table{border-collapse:collapse;margin:.6em 0 1.4em;font-size:.88em}
th,td{border:1px solid #bbb;padding:.25em .5em;vertical-align:top;text-align:left}
th{background:#eef}td.number{text-align:right;white-space:nowrap}
td.observable{white-space:nowrap}td.observable small{color:#555}
td.off{background:#ffe3c8}tr.unstable td,tr.failed td{background:#fdd}
figure{margin:1em 0 2em}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9em;color:#444}pre.problem{background:#fee;padding:.6em;white-space:pre-wrap}
ul.conclusions li{margin:.2em 0}div.scroll{overflow-x:auto})";
}

// The page header: title with the scene name, its description, and what was compared.
std::string header_section(const Comparison& comparison) {
  std::string method_list;
  for (const auto& method : methods(comparison))
    method_list += (method_list.empty() ? "" : ", ") + html_escape(method);
  return "<h1>qflow comparison: " + html_escape(comparison.scene_name) + "</h1>\n" +
         "<p class=\"description\">" + html_escape(comparison.description) + "</p>\n" + "<p>" +
         count_of(comparison.runs.size(), "run") + " of " +
         count_of(methods(comparison).size(), "method") + " (" + method_list +
         "); the comparison took " + number(comparison.wall_s, 3) +
         " s wall time. Observables are in reduced units (time lambda_H, length L0).</p>\n";
}

// The "Conclusions" list, generated from the numbers.
// Where a comparison's sections sit: their heading level, and the folder of their charts
// relative to the page (a suite's index page holds each case's sections, one level down).
struct PageLayout {
  std::string heading = "h2";
  std::string charts = "charts/";
  std::string title(const std::string& text) const {
    return "<" + heading + ">" + text + "</" + heading + ">\n";
  }
};

std::string conclusions_section(const Comparison& comparison, const PageLayout& layout) {
  std::string out = layout.title("Conclusions") + "<ul class=\"conclusions\">\n";
  for (const auto& sentence : conclusions(comparison))
    out += "<li>" + html_escape(sentence) + "</li>\n";
  return out +
         "</ul>\n<p><small>Generated from the runs below. Unstable and failed runs are "
         "not judged and not charted. Deviations are (mean - exact) / standard "
         "error.</small></p>\n";
}

// Links to the files of one chart in charts/.
std::string chart_links(const Chart& chart, bool drawn, const PageLayout& layout) {
  const std::string base = layout.charts + chart.name;
  std::string links =
      drawn ? "<a href=\"" + base + ".png\">PNG</a> · <a href=\"" + base + ".svg\">SVG</a> · " : "";
  return links + "<a href=\"" + base + ".gp\">gnuplot script</a> · <a href=\"" + base +
         ".dat\">data</a>";
}

// One chart: the SVG with the PNG as fallback, or the reason it is missing.
std::string figure(const DrawnChart& drawn, const PageLayout& layout) {
  const std::string base = layout.charts + drawn.chart.name;
  const std::string caption = html_escape(drawn.chart.caption);
  std::string out = "<figure>\n";
  if (drawn.problem)
    out += "<pre class=\"problem\">Chart " + html_escape(drawn.chart.name) +
           " was not drawn: " + html_escape(*drawn.problem) + "</pre>\n";
  else
    out += "<picture><source srcset=\"" + base + ".svg\" type=\"image/svg+xml\"><img src=\"" +
           base + ".png\" alt=\"" + caption + "\"></picture>\n";
  return out + "<figcaption>" + caption + " " + chart_links(drawn.chart, !drawn.problem, layout) +
         "</figcaption>\n</figure>\n";
}

// The charts, or, without gnuplot, a note and the scripts and data to draw them later.
std::string charts_section(const std::vector<DrawnChart>& charts, bool have_gnuplot, const PageLayout& layout) {
  std::string out = layout.title("Charts");
  if (charts.empty()) return out + "<p>The records hold nothing to chart.</p>\n";
  if (!have_gnuplot) {
    out +=
        "<p class=\"problem\">gnuplot was not found on PATH, so no chart was drawn. The "
        "scripts and data are in charts/: run <code>gnuplot NAME.gp</code> there.</p>\n<ul>\n";
    for (const auto& drawn : charts)
      out += "<li>" + html_escape(drawn.chart.caption) + " " + chart_links(drawn.chart, false, layout) +
             "</li>\n";
    return out + "</ul>\n";
  }
  for (const auto& drawn : charts) out += figure(drawn, layout);
  return out;
}

// The status of a run: "ok", or the status with the failure time and reason.
std::string status_cell(const RunRecord& run) {
  std::string out = html_escape(run.status);
  if (run.failure_time) out += " at t = " + number(*run.failure_time);
  if (run.failure_reason) out += ": " + html_escape(*run.failure_reason);
  return "<td>" + out + "</td>";
}

// One observable of one run: mean ± stderr, the exact value, the relative error and the
// deviation in standard errors; flagged when it disagrees with the exact value.
std::string observable_cell(const ObservableResult* o) {
  if (o == nullptr) return "<td class=\"observable\">-</td>";
  std::string text = number(o->mean) + " ± " + number(o->standard_error, 2);
  if (!o->reference)
    return "<td class=\"observable\">" + text + "<br><small>no exact value</small></td>";
  text += "<br><small>exact " + number(*o->reference);
  if (const auto relative = relative_error(*o)) text += "; error " + percent(*relative);
  if (const auto z = standard_errors_off(*o)) text += "; " + signed_standard_errors(*z) + " s.e.";
  return std::string("<td class=\"observable") + (agrees(*o) ? "" : " off") + "\">" + text +
         "</small></td>";
}

// A right-aligned number cell.
std::string number_cell(const std::string& text) {
  return "<td class=\"number\">" + text + "</td>";
}

// The table of one method's runs: label, parameters, status, every observable, cost.
std::string method_table(const Comparison& comparison, const std::string& method) {
  const auto runs = runs_of(comparison, method);
  const auto names = observable_names(runs);
  std::string out =
      "<h3>" + html_escape(method) +
      "</h3>\n<div class=\"scroll\"><table>\n<tr><th>run</th><th>parameters</th><th>status</th>";
  for (const auto& name : names) out += "<th>" + html_escape(name) + "</th>";
  out += "<th>wall s</th><th>CPU s</th><th>steps</th><th>threads</th><th>peak RSS MB</th></tr>\n";
  for (const auto* run : runs) {
    out += "<tr" +
           (finished(*run) ? std::string() : " class=\"" + html_escape(run->status) + "\"") +
           "><td>" + html_escape(run->label) + "</td><td>" + html_escape(parameter_list(*run)) +
           "</td>" + status_cell(*run);
    for (const auto& name : names) out += observable_cell(run->observable(name));
    out += number_cell(number(run->cost.wall_s, 3)) + number_cell(number(run->cost.cpu_s, 3)) +
           number_cell(std::to_string(run->cost.steps)) +
           number_cell(std::to_string(run->cost.threads)) +
           number_cell(number(run->cost.peak_rss_mb, 4)) + "</tr>\n";
  }
  return out + "</table></div>\n";
}

// One table per method, with a key to the observable cells.
std::string runs_section(const Comparison& comparison, const PageLayout& layout) {
  std::string out =
      layout.title("Runs") + "<p><small>Each observable: mean ± standard error; the exact "
      "value; the relative error; the deviation (mean - exact) / standard error "
      "(s.e.). Shaded cells disagree with the exact value (beyond " +
      number(kAgreementStandardErrors) + " s.e.).</small></p>\n";
  for (const auto& method : methods(comparison)) out += method_table(comparison, method);
  return out;
}

// The dimensionless groups of the first run.
std::string groups_section(const Comparison& comparison, const PageLayout& layout) {
  std::string out = layout.title("Dimensionless groups");
  if (comparison.runs.empty()) return out + "<p>No runs.</p>\n";
  const RunRecord& first = comparison.runs.front();
  if (first.groups.empty()) return out + "<p>The first run recorded no groups.</p>\n";
  out += "<p>Of the first run, " + html_escape(first.label) +
         ":</p>\n<table>\n<tr><th>group</th><th>value</th></tr>\n";
  for (const auto& [name, value] : first.groups)
    out += "<tr><td>" + html_escape(name) + "</td>" + number_cell(number(value, 6)) + "</tr>\n";
  return out + "</table>\n";
}

// The whole page.
// The body of a comparison's page below its header.
std::string comparison_sections(const Comparison& comparison, const std::vector<DrawnChart>& charts,
                                bool have_gnuplot, const PageLayout& layout) {
  return conclusions_section(comparison, layout) + charts_section(charts, have_gnuplot, layout) +
         runs_section(comparison, layout) + groups_section(comparison, layout);
}

std::string html_page(const Comparison& comparison, const std::vector<DrawnChart>& charts,
                      bool have_gnuplot) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>qflow "
         "comparison: " +
         html_escape(comparison.scene_name) + "</title>\n<style>\n" + style_sheet() +
         "\n</style>\n</head>\n<body>\n" + header_section(comparison) +
         comparison_sections(comparison, charts, have_gnuplot, {}) + "</body>\n</html>\n";
}

}  // namespace

namespace {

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

}  // namespace

std::vector<std::string> conclusions(const Comparison& comparison) {
  if (comparison.runs.empty() && comparison.stability.empty()) return {"the comparison holds no runs"};
  std::vector<std::string> out = stability_sentences(comparison);
  const auto headline = headline_observable(comparison);
  for (const auto& method : methods(comparison)) {
    const auto runs = runs_of(comparison, method);
    out.push_back(agreement_sentence(method, runs));
    if (auto sentence = largest_deviation_sentence(method, runs)) out.push_back(*sentence);
    if (headline)
      if (auto sentence = cost_sentence(method, runs, *headline)) out.push_back(*sentence);
  }
  for (const auto& method : map_methods(comparison)) out.push_back(stability_map_sentence(comparison, method));
  return out;
}

void write_suite_report(const std::string& name, const std::string& description,
                        const std::vector<SuiteEntry>& cases, double wall_s,
                        const std::filesystem::path& directory) {
  std::string body = "<h1>qflow suite: " + html_escape(name) + "</h1>\n<p class=\"description\">" +
                     html_escape(description) + "</p>\n<p>" + count_of(cases.size(), "comparison") +
                     "; the suite took " + number(wall_s, 3) + " s wall time.</p>\n<ul>\n";
  for (const auto& c : cases)
    body += "<li><a href=\"#" + html_escape(c.folder) + "\">" + html_escape(c.comparison.scene_name) + "</a>: " +
            html_escape(c.comparison.description) + "</li>\n";
  body += "</ul>\n";
  const auto gnuplot = find_on_path("gnuplot");
  for (const auto& c : cases) {
    const PageLayout layout{"h3", c.folder + "/charts/"};
    std::vector<DrawnChart> drawn;
    for (auto& chart : charts_of(c.comparison)) {
      const bool exists = fs::exists(directory / c.folder / "charts" / (chart.name + ".svg"));
      drawn.push_back({std::move(chart), exists ? std::nullopt
                                                : std::optional<std::string>("not drawn: see the case's own page")});
    }
    body += "<h2 id=\"" + html_escape(c.folder) + "\">" + html_escape(c.comparison.scene_name) + "</h2>\n<p>" +
            html_escape(c.comparison.description) + " (" + count_of(c.comparison.runs.size(), "run") + ", " +
            number(c.comparison.wall_s, 3) + " s; <a href=\"" + html_escape(c.folder) +
            "/report.html\">its own page</a>)</p>\n" +
            comparison_sections(c.comparison, drawn, gnuplot.has_value(), layout);
  }
  write_atomically(directory / "report.html",
                   "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>qflow suite: " +
                       html_escape(name) + "</title>\n<style>\n" + style_sheet() + "\n</style>\n</head>\n<body>\n" +
                       body + "</body>\n</html>\n");
}

void write_report(const Comparison& comparison, const std::filesystem::path& directory) {
  const fs::path charts = directory / "charts";
  fs::create_directories(charts);
  const auto gnuplot = find_on_path("gnuplot");
  std::vector<DrawnChart> drawn;
  for (auto& chart : charts_of(comparison)) {
    auto problem = draw(chart, charts, gnuplot);
    drawn.push_back({std::move(chart), std::move(problem)});
  }
  write_atomically(directory / "report.html", html_page(comparison, drawn, gnuplot.has_value()));
}

}  // namespace qflow::compare
