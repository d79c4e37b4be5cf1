#pragma once
// The comparison report (DESIGN.md "Interface that scripts and reports rely on"): one
// self-contained HTML page with gnuplot charts of the measured observables against their exact
// references (MODEL.md section 6), a table of every run, and conclusions drawn from the numbers.
// Its parts are in compare/report/: the chart builders, one file per figure family (charts.h
// lists them), the gnuplot runner (gnuplot.h), the conclusions, and the page (page.h), rendered
// from the template report.mustache with the style sheet report.css.
#include <filesystem>
#include <string>
#include <vector>

#include "compare/run_record.h"

namespace qflow::compare {

// Writes directory/report.html and, in directory/charts/, for each chart NAME its gnuplot script
// NAME.gp and data NAME.dat (kept so that users can re-plot) and the drawings NAME.png and
// NAME.svg. Charts: the seed paper's Figs. 2-5 from a shear sweep (tau_xy, N_1, eta_p and psi_1,
// <Q^2>/<Q^2>_eq against shear rate), relative error against CPU time, start-up curves, its
// Fig. 6 (<Q^2>(t) of the runs at shear rate 0.15625) and Fig. 7 (the Q scatters of a run with
// sph.scatter_times), each caption ending with a sentence from the numbers. gnuplot is found
// on PATH; when it is missing or fails, the page is written without the chart and says why.
// Every file is written under a temporary name and renamed into place, so a crash never leaves
// a half-written one. Throws std::runtime_error or std::filesystem::filesystem_error only when
// the directory cannot be written.
void write_report(const Comparison& comparison, const std::filesystem::path& directory);

// One case of a suite (suite.h): its folder under the suite's directory and its comparison.
struct SuiteEntry {
  std::string folder;
  Comparison comparison;
};

// Writes directory/report.html for a suite whose cases' reports are already written in their
// folders: one page holding, per case, its conclusions, its charts (from the case's charts/)
// and its tables, with a link to the case's own page.
void write_suite_report(const std::string& name, const std::string& description,
                        const std::vector<SuiteEntry>& cases, double wall_s,
                        const std::filesystem::path& directory);

// The sentences of the report's "Conclusions" list, generated from the numbers alone: which runs
// were unstable or failed, and for each method how many observables agree with their exact
// value (within 4 standard errors), the largest deviation, and the CPU time that reached 1%
// error in the headline observable (eta_p when it has an exact value).
std::vector<std::string> conclusions(const Comparison& comparison);

}  // namespace qflow::compare
