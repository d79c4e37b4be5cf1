// The comparison report: page content, chart files, generated conclusions and HTML escaping,
// on a small synthetic comparison of two methods over three shear rates (Hookean references,
// MODEL.md section 6).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <string>

#include "compare/report.h"

namespace qflow::compare {
namespace {

namespace fs = std::filesystem;

// A steady-shear observable measured `offset` standard errors away from its exact value.
ObservableResult measured(const std::string& name, double exact, double standard_error, double offset) {
  return {name, exact + offset * standard_error, standard_error, exact};
}

// The 2D Hookean start-up curves of tau_xy and q2_ratio at Wi (MODEL.md section 6), sampled
// with a small alternating error.
std::vector<Series> startup_series(double wi) {
  Series tau{"tau_xy", {}, {}, {}}, q2{"q2_ratio", {}, {}, {}};
  for (int i = 0; i <= 50; ++i) {
    const double s = 0.1 * i, wobble = (i % 2 ? 0.01 : -0.01);
    const double tau_exact = -wi * (1.0 - std::exp(-s));
    const double q2_exact = 1.0 + wi * wi * (1.0 - (1.0 + s) * std::exp(-s));
    tau.time.push_back(s), tau.value.push_back(tau_exact + wobble),
        tau.reference.push_back(tau_exact);
    q2.time.push_back(s), q2.value.push_back(q2_exact + wobble), q2.reference.push_back(q2_exact);
  }
  return {tau, q2};
}

// One run of `method` at shear rate Wi, every observable `offset` standard errors off.
RunRecord run_at(const std::string& method, double wi, double dumbbells, double offset) {
  RunRecord run;
  run.label =
      method + " shear_rate=" + std::to_string(wi) + " dumbbells=" + std::to_string(dumbbells);
  run.method = method;
  run.parameters = {{"shear_rate", wi}, {"dumbbells", dumbbells}};
  const double relative_stderr = 1.0 / std::sqrt(dumbbells);
  run.observables = {measured("eta_p", 1.0, relative_stderr, offset),
                     measured("psi1", 2.0, 2.0 * relative_stderr, offset),
                     measured("tau_xy", -wi, wi * relative_stderr, offset),
                     measured("n1", 2.0 * wi * wi, 2.0 * wi * wi * relative_stderr, offset),
                     measured("q2_ratio", 1.0 + wi * wi, (1.0 + wi * wi) * relative_stderr, offset),
                     {"q2", 2.0 * (1.0 + wi * wi), 0.01, std::nullopt}};
  run.groups = {{"Wi", wi}};
  run.cost = {0.1 * dumbbells / 1000.0, 0.2 * dumbbells / 1000.0, 1000, 2, 35.5};
  run.series = startup_series(wi);
  return run;
}

// Two methods over three shear rates; the bcf run at the highest rate went unstable.
Comparison synthetic_comparison() {
  Comparison comparison{"hookean_shear_sweep", "Hookean dumbbells in steady shear", {}, 12.5, {}, 0.0};
  for (const double wi : {0.1, 1.0, 10.0})
    comparison.runs.push_back(run_at("ensemble", wi, 10000, 0.5));
  for (const double wi : {0.1, 1.0, 10.0}) comparison.runs.push_back(run_at("bcf", wi, 1000, -1.0));
  RunRecord& unstable = comparison.runs.back();
  unstable.status = "unstable";
  unstable.failure_reason = "configuration field diverged";
  unstable.failure_time = 3.25;
  return comparison;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Each test writes into its own fresh temporary directory.
class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() /
                 ("qflow_report_" + std::to_string(::getpid()) + "_" + test->name());
    fs::remove_all(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }
  fs::path directory_;
};

TEST_F(ReportTest, PageNamesEveryRunAndTheUnstableReason) {
  const Comparison comparison = synthetic_comparison();
  write_report(comparison, directory_);
  ASSERT_TRUE(fs::exists(directory_ / "report.html"));
  const std::string html = read_text(directory_ / "report.html");
  EXPECT_NE(html.find("hookean_shear_sweep"), std::string::npos);
  EXPECT_NE(html.find("Hookean dumbbells in steady shear"), std::string::npos);
  for (const auto& run : comparison.runs)
    EXPECT_NE(html.find(run.label), std::string::npos) << run.label;
  EXPECT_NE(html.find("configuration field diverged"), std::string::npos);
  EXPECT_NE(html.find("class=\"unstable\""), std::string::npos);
  EXPECT_NE(html.find("Conclusions"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(directory_ / "charts"))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  EXPECT_FALSE(fs::exists(directory_ / "report.html.tmp"));
}

TEST_F(ReportTest, EveryReferencedChartExistsAndIsAnImage) {
  write_report(synthetic_comparison(), directory_);
  const std::string html = read_text(directory_ / "report.html");
  const std::regex reference("(?:src|srcset|href)=\"(charts/[^\"]+)\"");
  std::set<std::string> referenced;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), reference);
       it != std::sregex_iterator(); ++it)
    referenced.insert((*it)[1].str());
  ASSERT_FALSE(referenced.empty());
  std::size_t images = 0;
  for (const auto& name : referenced) {
    const fs::path file = directory_ / name;
    ASSERT_TRUE(fs::exists(file)) << name;
    const std::string content = read_text(file);
    if (file.extension() == ".png") {
      ++images;
      ASSERT_GE(content.size(), 8u) << name;
      EXPECT_EQ(content.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
    } else if (file.extension() == ".svg") {
      ++images;
      EXPECT_TRUE(content.rfind("<?xml", 0) == 0 || content.rfind("<svg", 0) == 0) << name;
      EXPECT_NE(content.find("</svg>"), std::string::npos) << name;
    }
  }
  // With gnuplot installed: the seed paper's Figs. 2-5, speed-accuracy and 4 start-up charts,
  // each as PNG and SVG.
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_EQ(images, 2u * (4 + 1 + 4));
    EXPECT_EQ(html.find("was not drawn"), std::string::npos);
  }
}

TEST_F(ReportTest, WithoutGnuplotThePageSaysSo) {
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", directory_.c_str(), 1);  // a directory without gnuplot
  write_report(synthetic_comparison(), directory_);
  ::setenv("PATH", path.c_str(), 1);
  const std::string html = read_text(directory_ / "report.html");
  EXPECT_NE(html.find("gnuplot was not found on PATH"), std::string::npos);
  EXPECT_EQ(html.find(".svg\""), std::string::npos);
  EXPECT_TRUE(fs::exists(directory_ / "charts" / "fig4_eta_p_psi1.gp"));
  EXPECT_TRUE(fs::exists(directory_ / "charts" / "fig4_eta_p_psi1.dat"));
}

TEST_F(ReportTest, FailingGnuplotPutsItsErrorInThePage) {
  const fs::path bin = directory_ / "bin";
  fs::create_directories(bin);
  {
    std::ofstream fake(bin / "gnuplot");
    fake << "#!/bin/sh\necho 'line 7: unknown terminal' >&2\nexit 3\n";
  }
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", bin.c_str(), 1);
  write_report(synthetic_comparison(), directory_ / "out");
  ::setenv("PATH", path.c_str(), 1);
  const std::string html = read_text(directory_ / "out" / "report.html");
  EXPECT_NE(html.find("gnuplot failed (exit status 3)"), std::string::npos);
  EXPECT_NE(html.find("line 7: unknown terminal"), std::string::npos);
  EXPECT_EQ(html.find(".png\""), std::string::npos);
}

TEST_F(ReportTest, ConclusionsFollowTheNumbers) {
  Comparison comparison = synthetic_comparison();
  const auto before = conclusions(comparison);
  auto contains = [](const std::vector<std::string>& sentences, const std::string& text) {
    return std::any_of(sentences.begin(), sentences.end(),
                       [&](const std::string& s) { return s.find(text) != std::string::npos; });
  };
  // ensemble: 3 finished runs with 5 referenced observables each, all 0.5 s.e. off.
  EXPECT_TRUE(contains(before, "ensemble: 15 of 15 observables within 4 standard errors"));
  EXPECT_TRUE(contains(before, "bcf: 10 of 10 observables within 4 standard errors"));
  EXPECT_TRUE(contains(before, "1 run unstable: bcf"));
  EXPECT_TRUE(contains(before, "configuration field diverged, at t = 3.25"));
  EXPECT_TRUE(contains(before, "ensemble: reaching 1% error in eta_p"));
  EXPECT_TRUE(contains(before, "bcf: no run reached 1% error in eta_p"));

  // Move ensemble's psi1 at shear_rate=10 from 0.5 to 6 standard errors off.
  ObservableResult& psi1 = comparison.runs[2].observables[1];
  ASSERT_EQ(psi1.name, "psi1");
  psi1.mean = *psi1.reference + 6.0 * psi1.standard_error;
  const auto after = conclusions(comparison);
  EXPECT_NE(before, after);
  EXPECT_TRUE(contains(after, "ensemble: 14 of 15 observables within 4 standard errors"));
  EXPECT_TRUE(
      contains(after, "ensemble: the largest deviation is psi1 at dumbbells=10000, shear_rate=10"));
  EXPECT_TRUE(contains(after, "(6 standard errors above the exact value)"));
}

TEST_F(ReportTest, NoiseChartPoolsTheRelativeStandardErrorPerEnsembleSize) {
  // The synthetic ensemble runs have eta_p's relative standard error 1/sqrt(N): with a second
  // size, N = 1000, the chart's data are 1/sqrt(1000) and 1/sqrt(10000), pooled over the rates.
  Comparison comparison = synthetic_comparison();
  for (const double wi : {0.1, 1.0, 10.0}) comparison.runs.push_back(run_at("ensemble", wi, 1000, 0.5));
  write_report(comparison, directory_);
  const std::string data = read_text(directory_ / "charts" / "noise.dat");
  EXPECT_NE(data.find("\n1000 0.0316227766\n"), std::string::npos) << data;  // 1/sqrt(1000), 10 digits
  EXPECT_NE(data.find("10000 0.01\n"), std::string::npos) << data;
  // Without a second size there is no chart.
  fs::remove_all(directory_);
  write_report(synthetic_comparison(), directory_);
  EXPECT_FALSE(fs::exists(directory_ / "charts" / "noise.dat"));
}

// The caption of chart `name` in a report page (its <figcaption> text up to the links).
std::string caption_of(const std::string& html, const std::string& name) {
  const auto image = html.find("charts/" + name + ".svg");
  if (image == std::string::npos) return "";
  const auto start = html.find("<figcaption>", image), end = html.find("</figcaption>", start);
  return html.substr(start, end - start);
}

// Figs. 2-5: each caption states, per point set, at how many shear rates the measurement agrees
// with the exact value and the largest deviation in standard errors, from the numbers (the
// synthetic runs are 0.5 (ensemble) and -1 (bcf) standard errors off, but for the changes below).
TEST_F(ReportTest, SteadyShearFiguresStateTheirAgreement) {
  Comparison comparison = synthetic_comparison();
  // ensemble's n1 at shear rate 1: 6 standard errors below the exact value.
  ObservableResult& n1 = comparison.runs[1].observables[3];
  ASSERT_EQ(n1.name, "n1");
  n1.mean = *n1.reference - 6.0 * n1.standard_error;
  // tau_xy: ensemble's at shear rate 1 is +2 standard errors off, bcf's at 0.1 is -3.
  for (const auto& [run, offset] : {std::pair<std::size_t, double>{1, 2.0}, {3, -3.0}}) {
    ObservableResult& tau = comparison.runs[run].observables[2];
    ASSERT_EQ(tau.name, "tau_xy");
    tau.mean = *tau.reference + offset * tau.standard_error;
  }
  write_report(comparison, directory_);
  const std::string html = read_text(directory_ / "report.html");
  const std::string fig2 = caption_of(html, "fig2_tau_xy");
  EXPECT_NE(fig2.find("Fig. 2 of the seed paper"), std::string::npos) << fig2;
  EXPECT_NE(fig2.find("tau_xy: ensemble: within 4 standard errors of the exact value at 3 of 3 shear rates, "
                      "the largest deviation +2.0 standard errors at shear_rate=1; bcf: within 4 standard "
                      "errors of the exact value at 2 of 2 shear rates, the largest deviation -3.0 standard "
                      "errors at shear_rate=0.1."),
            std::string::npos)
      << fig2;
  EXPECT_NE(fig2.find("the negative of the paper&#39;s pressure-tensor tau_xy"), std::string::npos) << fig2;
  const std::string fig3 = caption_of(html, "fig3_normal_stress");
  EXPECT_NE(fig3.find("ensemble: within 4 standard errors of the exact value at 2 of 3 shear rates, the "
                      "largest deviation -6.0 standard errors at shear_rate=1;"),
            std::string::npos)
      << fig3;
  const std::string fig4 = caption_of(html, "fig4_eta_p_psi1");
  EXPECT_NE(fig4.find("eta_p: ensemble:"), std::string::npos) << fig4;
  EXPECT_NE(fig4.find("psi1: ensemble:"), std::string::npos) << fig4;
  EXPECT_NE(read_text(directory_ / "charts" / "fig4_eta_p_psi1.gp").find("set multiplot layout 1,2"), std::string::npos);
}

// Point sets are per resolution: an sph sweep at two particle numbers gives two sets.
TEST_F(ReportTest, PointSetsSeparateTheParticleNumbers) {
  Comparison comparison{"sph", "SPH sweep", {}, 1.0, {}, 0.0};
  for (const double particles : {400.0, 1600.0})
    for (const double wi : {0.15625, 1.25}) {
      RunRecord run = run_at("sph", wi, 1000, 0.5);
      run.parameters = {{"shear_rate", wi}, {"particles", particles}};
      comparison.runs.push_back(run);
    }
  write_report(comparison, directory_);
  const std::string data = read_text(directory_ / "charts" / "fig2_tau_xy.dat");
  EXPECT_NE(data.find("# sph, particles=400: shear_rate mean stderr"), std::string::npos) << data;
  EXPECT_NE(data.find("# sph, particles=1600: shear_rate mean stderr"), std::string::npos) << data;
}

// Fig. 6: the q2_ratio start-up of the finest run at shear rate 0.15625, and its sentence: the
// measured curve is 0.01 above the exact one (the residual's alternating part averages out).
TEST_F(ReportTest, StartupFigureAtTheSeedPaperRate) {
  Comparison comparison = synthetic_comparison();
  write_report(comparison, directory_);
  EXPECT_FALSE(fs::exists(directory_ / "charts" / "fig6_startup_q2.dat"));  // no run at 0.15625
  fs::remove_all(directory_);
  RunRecord run = run_at("ensemble", 0.15625, 10000, 0.5);
  for (auto& s : run.series)
    for (std::size_t i = 0; i < s.value.size(); ++i) s.value[i] = s.reference[i] + 0.01 + (i % 2 ? 1e-3 : -1e-3);
  comparison.runs.push_back(run);
  write_report(comparison, directory_);
  const std::string data = read_text(directory_ / "charts" / "fig6_startup_q2.dat");
  EXPECT_NE(data.find("q2_ratio: time measured exact"), std::string::npos) << data;
  const std::string caption = caption_of(read_text(directory_ / "report.html"), "fig6_startup_q2");
  EXPECT_NE(caption.find("Fig. 6 of the seed paper"), std::string::npos) << caption;
  EXPECT_NE(caption.find("over 0 &lt;= t &lt;= 5 the measured q2_ratio lies on average 0.01 ± "), std::string::npos)
      << caption;
  EXPECT_NE(caption.find("above the exact curve"), std::string::npos) << caption;
  // A noise-free method (every standard error 0) is judged by its largest deviation.
  RunRecord exact = run_at("continuum", 0.15625, 10000, 0.0);
  exact.label = "continuum at 0.15625";
  for (auto& o : exact.observables) o.standard_error = 0.0;
  for (auto& s : exact.series)
    for (std::size_t i = 0; i < s.value.size(); ++i) s.value[i] = s.reference[i] + (i == 7 ? 2e-6 : 1e-6);
  comparison.runs.push_back(exact);
  fs::remove_all(directory_);
  write_report(comparison, directory_);
  const std::string both = caption_of(read_text(directory_ / "report.html"), "fig6_startup_q2");
  EXPECT_NE(both.find("continuum at 0.15625: over 0 &lt;= t &lt;= 5 the largest |measured - exact| of q2_ratio is 2e-06"),
            std::string::npos)
      << both;
}

// Fig. 7: one panel per recorded time with the exact contour, and the sentence comparing the
// sample second moments with the exact covariance: four points (+-2, +-1), (+-2, 0) have
// <Q_x^2> = 4 and <Q_x Q_y> = 1; against an exact (2, 1, 1), <Q_x^2> is twice the exact value,
// (4 - 2) / sqrt((2 * 2 + 2^2) / 4) = +1.4 standard errors off, <Q_x Q_y> on it.
TEST_F(ReportTest, ScatterFigureComparesTheMomentsWithTheExactCovariance) {
  Comparison comparison = synthetic_comparison();
  RunRecord& run = comparison.runs[0];
  run.scatters = {{"q", 0.5, {2.0, -2.0, 2.0, -2.0}, {1.0, -1.0, 0.0, 0.0}, {2.0, 1.0, 1.0}},
                  {"q", 1.0, {1.0, -1.0, 1.0, -1.0}, {1.0, -1.0, -1.0, 1.0}, {}}};
  write_report(comparison, directory_);
  const std::string data = read_text(directory_ / "charts" / "fig7_q_scatter_run0.dat");
  EXPECT_NE(data.find("# t = 0.5: Q_x Q_y\n2 1\n-2 -1\n2 0\n-2 0\n"), std::string::npos) << data;
  EXPECT_NE(data.find("# t = 0.5: exact 2-sigma contour"), std::string::npos) << data;
  EXPECT_EQ(data.find("# t = 1: exact"), std::string::npos) << data;  // no exact covariance known
  const std::string caption = caption_of(read_text(directory_ / "report.html"), "fig7_q_scatter_run0");
  EXPECT_NE(caption.find("t = 0.5: &lt;Q_x^2&gt; 4 = 2 x exact (+1.4 s.e.), &lt;Q_x Q_y&gt; 1 = 1 x exact (+0.0 s.e.)"),
            std::string::npos)
      << caption;
}

// How often `needle` occurs in `text`.
std::size_t occurrences(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + needle.size())) ++n;
  return n;
}

// What headless Chromium drew of a report: a copy of the page with a probe appended that, once
// the page has loaded, lists the images and those that decoded (naturalWidth > 0), read back
// from the DOM Chromium dumps.
std::string rendered_images(const fs::path& report_directory) {
  std::string page = read_text(report_directory / "report.html");
  const std::string probe =
      "<script>window.addEventListener('load', () => {"
      "const all = Array.from(document.images);"
      "const drawn = all.filter(i => i.complete && i.naturalWidth > 0);"
      "const p = document.createElement('pre'); p.id = 'render-check';"
      "p.textContent = 'images ' + all.length + ' drawn ' + drawn.length + ' ' +"
      " drawn.map(i => i.currentSrc.split('/').pop()).join(' ');"
      "document.body.appendChild(p);});</script>";
  page.insert(page.rfind("</body>"), probe);
  const fs::path copy = report_directory / "render-probe.html";
  std::ofstream(copy) << page;
  const std::string command =
      "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync --user-data-dir='" +
      (report_directory / "browser-profile").string() + "' --virtual-time-budget=10000 --dump-dom 'file://" +
      copy.string() + "' 2> /dev/null";
  std::string dom;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) dom.append(buffer, n);
    pclose(pipe);
  }
  std::smatch found;
  if (!std::regex_search(dom, found, std::regex("<pre id=\"render-check\">([^<]*)</pre>"))) return "";
  return found[1].str();
}

TEST_F(ReportTest, RendersInHeadlessChromiumWithEveryChart) {
  ASSERT_TRUE(std::system("command -v chromium > /dev/null") == 0)
      << "the browser test needs Debian's chromium package (scripts/install-deps.sh installs it)";
  ASSERT_TRUE(std::system("command -v gnuplot > /dev/null") == 0) << "the charts need gnuplot";
  write_report(synthetic_comparison(), directory_);
  const std::string html = read_text(directory_ / "report.html");
  const std::size_t tags = occurrences(html, "<img ");
  ASSERT_GT(tags, 0u);
  // Every chart drawn, from its SVG (the <picture> source Chromium prefers).
  const std::string drawn = rendered_images(directory_);
  EXPECT_EQ(drawn.substr(0, drawn.find(" ", drawn.find("drawn ") + 6)),
            "images " + std::to_string(tags) + " drawn " + std::to_string(tags))
      << drawn;
  EXPECT_EQ(occurrences(drawn, ".svg"), tags) << drawn;
  // The check sees a broken chart: one SVG replaced by text that is not an image.
  fs::path first_svg;
  for (const auto& entry : fs::directory_iterator(directory_ / "charts"))
    if (entry.path().extension() == ".svg") first_svg = entry.path();
  ASSERT_FALSE(first_svg.empty());
  std::ofstream(first_svg) << "not an image";
  const std::string broken = rendered_images(directory_);
  EXPECT_NE(broken.find("images " + std::to_string(tags) + " drawn " + std::to_string(tags - 1)), std::string::npos)
      << broken;
}

TEST_F(ReportTest, EscapesHtmlInRecordStrings) {
  Comparison comparison = synthetic_comparison();
  comparison.runs[0].label = "odd <&> label";
  comparison.scene_name = "scene <b>";
  write_report(comparison, directory_);
  const std::string html = read_text(directory_ / "report.html");
  EXPECT_NE(html.find("odd &lt;&amp;&gt; label"), std::string::npos);
  EXPECT_EQ(html.find("<&>"), std::string::npos);
  EXPECT_NE(html.find("scene &lt;b&gt;"), std::string::npos);
  EXPECT_EQ(html.find("scene <b>"), std::string::npos);
}

}  // namespace
}  // namespace qflow::compare

namespace qflow::compare {
namespace {

// A value whose window spans fewer than 50 correlation times is marked and not judged, however
// far off it is; with four replicas, whose scatter gives its standard error, it is judged again.
TEST_F(ReportTest, UnconvergedValuesAreMarkedNotJudgedAndReplicasShowTheirCalibration) {
  Comparison comparison{"short_windows", "windows too short", {}, 1.0, {}, 0.0};
  RunRecord run = run_at("ensemble", 1.0, 10000, 10.0);  // every observable 10 s.e. off
  for (auto& o : run.observables) o.window = WindowStatistics{3.0, 12.0, false, o.standard_error, 0.0, 0.0};
  comparison.runs.push_back(run);
  write_report(comparison, directory_);
  std::string html = read_text(directory_ / "report.html");
  EXPECT_NE(html.find("class=\"observable unconverged\""), std::string::npos);
  EXPECT_EQ(html.find("observable off"), std::string::npos);  // not judged, so not shaded as off
  EXPECT_NE(html.find("tau_int 3, unconverged"), std::string::npos);
  const auto sentences = conclusions(comparison);
  const bool said = std::any_of(sentences.begin(), sentences.end(), [](const std::string& s) {
    return s.find("0 of 0 observables") != std::string::npos && s.find("5 values not judged") != std::string::npos;
  });
  EXPECT_TRUE(said);

  for (auto& o : comparison.runs[0].observables)
    if (o.window) o.replicas = ReplicaStatistics{4, o.standard_error, o.standard_error / 2.0, {}};
  fs::remove_all(directory_);
  write_report(comparison, directory_);
  html = read_text(directory_ / "report.html");
  EXPECT_EQ(html.find("observable unconverged"), std::string::npos);
  EXPECT_NE(html.find("observable off"), std::string::npos);  // judged again: 10 s.e. off
  EXPECT_NE(html.find("4 replicas, calibration 2"), std::string::npos);
}

}  // namespace
}  // namespace qflow::compare

namespace qflow::compare {
namespace {

// The Green-Kubo charts: G(t) and G', G'' of every run that measured them, drawn, with the
// captions' numbers from the curves (a run exactly on the Maxwell model, 1% noise).
TEST_F(ReportTest, GreenKuboChartsDrawTheModuliAgainstTheMaxwellForms) {
  Comparison comparison{"green_kubo", "at rest", {}, 1.0, {}, 0.0};
  RunRecord run = run_at("ensemble", 0.0, 400, 0.0);
  GreenKuboCurves g;
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.1 * i, exact = std::exp(-t);
    g.lag.push_back(t), g.modulus.push_back(exact), g.modulus_stderr.push_back(0.01), g.modulus_reference.push_back(exact);
  }
  g.modulus[10] += 0.03;  // 3 standard errors off at t = 1
  for (double w : {0.1, 1.0, 10.0}) {
    g.omega.push_back(w);
    g.storage.push_back(w * w / (1 + w * w)), g.storage_stderr.push_back(0.01), g.storage_reference.push_back(w * w / (1 + w * w));
    g.loss.push_back(w / (1 + w * w)), g.loss_stderr.push_back(0.01), g.loss_reference.push_back(w / (1 + w * w));
  }
  g.cutoff = 5.0, g.blocks = 40, g.viscosity = 0.98, g.viscosity_stderr = 0.01, g.viscosity_reference = 1.0;
  run.green_kubo = g;
  comparison.runs.push_back(run);
  write_report(comparison, directory_);
  const std::string html = read_text(directory_ / "report.html");
  for (const char* chart : {"green_kubo_modulus", "green_kubo_moduli"}) {
    EXPECT_TRUE(fs::exists(directory_ / "charts" / (std::string(chart) + ".png"))) << chart;
    EXPECT_EQ(html.find(std::string("Chart ") + chart + " was not drawn"), std::string::npos) << chart;
  }
  EXPECT_NE(html.find("eta_p = 0.98 ± 0.01 against n kT lambda_H = 1 (-2.0 s.e.); G(t) within 3 s.e."), std::string::npos);
  EXPECT_NE(html.find("(largest at t = 1)"), std::string::npos);
}

// The mechanism chart: sph runs in shear at three background pressures, Newtonian and with
// dumbbells, each fluid a curve of v'_rms / gdot, the Eq. 28 spread / gdot and (with dumbbells)
// <Q^2>'s excess, the caption stating each curve's ends; a fluid at one pressure alone is no
// curve, and an ensemble run is not the sph fluid's.
TEST_F(ReportTest, MechanismChartDrawsThePeculiarVelocityAgainstTheBackgroundPressure) {
  Comparison comparison{"mechanism", "sheared sph particles", {}, 1.0, {}, 0.0};
  auto sph_run = [](double pressure, double dumbbells, double velocity, double particles) {
    RunRecord run;
    run.method = "sph";
    run.label = "sph p_b=" + std::to_string(pressure);
    run.groups = {{"Wi", 1.25}, {"dimension", 2.0}, {"particles", particles}, {"Reynolds", 125.0},
                  {"dumbbells_per_particle", dumbbells}, {"dumbbell_noise_none", 0.0},
                  {"background_pressure", pressure}};
    run.observables = {{"peculiar_velocity_rms", velocity * 1.25, 0.01, std::nullopt},
                       {"shear_rate_spread", 6.0 * velocity * 1.25, 0.02, std::nullopt},
                       {"q2_ratio", 2.5625 * (1.0 + velocity), 0.01, 2.5625}};
    return run;
  };
  for (double dumbbells : {0.0, 1.0})
    for (const auto& [pressure, velocity] : {std::pair{0.0, 0.006}, {1.0 / 7.0, 0.08}, {1.0, 0.18}})
      comparison.runs.push_back(sph_run(pressure, dumbbells, velocity, 2500));
  comparison.runs.push_back(sph_run(0.0, 0.0, 0.004, 10000));  // one pressure: no curve
  comparison.runs.push_back(run_at("ensemble", 1.25, 1000, 0.0));
  write_report(comparison, directory_);
  const std::string name = "peculiar_velocity_background";
  ASSERT_TRUE(fs::exists(directory_ / "charts" / (name + ".png")));
  const std::string data = read_text(directory_ / "charts" / (name + ".dat"));
  EXPECT_EQ(occurrences(data, "# 2D, 2500 particles"), 2u);
  EXPECT_EQ(data.find("10000 particles"), std::string::npos);
  const std::string gp = read_text(directory_ / "charts" / (name + ".gp"));
  EXPECT_NE(gp.find("layout 1,3"), std::string::npos);
  EXPECT_NE(gp.find("'0.143' 0.377964473"), std::string::npos) << gp;
  const std::string caption = caption_of(read_text(directory_ / "report.html"), name);
  EXPECT_NE(caption.find("2D, 2500 particles, Re 125, Newtonian: 0.18 ± 0.008 at p_b = 1, 0.006 ± 0.008 at 0"),
            std::string::npos)
      << caption;
  EXPECT_NE(caption.find("N_d = 1"), std::string::npos);
}

}  // namespace
}  // namespace qflow::compare
