// The tutorials' claims (tutorials/step-N/README.md): each page states its numbers in a
// "Claims" table, `| id | value ± standard error | ... |`. This test reruns the step's scenes
// (deterministic: the same seeds give the same numbers), checks that every stated number is
// what the code produces now, to the digits the page prints, and checks the physics the page
// draws from them, with tolerances from the estimators' standard errors. A page whose claim no
// longer holds fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <string>

#include "compare/runner.h"
#include "compare/scene.h"

namespace qflow::compare {
namespace {

namespace fs = std::filesystem;

const fs::path tutorials = fs::path(QFLOW_SOURCE_DIR) / "tutorials";

struct Stated {
  double value, error;
  int decimals;  // printed after the point, of the value
};

// The Claims table of a page: id -> stated value and standard error.
std::map<std::string, Stated> claims(const fs::path& page) {
  std::ifstream in(page);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::map<std::string, Stated> out;
  const std::regex row(R"(\| `([a-z0-9_.]+)` \| (-?[0-9]+\.?([0-9]*)) ± ([0-9.]+) \|)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), row); it != std::sregex_iterator(); ++it)
    out[(*it)[1]] = {std::stod((*it)[2]), std::stod((*it)[4]), static_cast<int>((*it)[3].length())};
  return out;
}

struct Measured {
  double value, error;
};

// The stated number is the measured one, rounded as the page prints it.
void expect_stated(const std::map<std::string, Stated>& page, const std::string& id, Measured m) {
  std::printf("claim %-28s measured %.6g +- %.3g\n", id.c_str(), m.value, m.error);
  const auto found = page.find(id);
  ASSERT_NE(found, page.end()) << "the page states no claim " << id;
  const double half_unit = 0.5 * std::pow(10.0, -found->second.decimals);
  EXPECT_LE(std::abs(found->second.value - m.value), half_unit * (1.0 + 1e-9))
      << id << ": the page says " << found->second.value << ", the code gives " << m.value;
  EXPECT_NEAR(found->second.error, m.error, std::max(0.5 * found->second.error, half_unit))
      << id << ": standard error";
}

RunRecord run(const std::string& scene, const std::vector<std::string>& overrides, const std::string& name) {
  const auto directory = fs::temp_directory_path() / ("qflow-tutorial-" + name);
  fs::remove_all(directory);
  RunRecord record = run_scene(load_scene((tutorials / scene).string(), overrides), {directory, 0, true});
  fs::remove_all(directory);
  EXPECT_EQ(record.status, "ok") << scene;
  return record;
}

Measured observable(const RunRecord& r, const std::string& name) {
  const ObservableResult* o = r.observable(name);
  EXPECT_NE(o, nullptr) << name;
  return o ? Measured{o->mean, o->standard_error} : Measured{NAN, NAN};
}

// The standard deviation over time of the ensemble-mean series of an observable in the
// steady window (t > discard), with its standard error from 8 blocks of the window.
Measured series_deviation(const RunRecord& r, const std::string& name, double discard) {
  const Series* s = nullptr;
  for (const auto& series : r.series)
    if (series.name == name) s = &series;
  EXPECT_NE(s, nullptr) << name;
  std::vector<double> window;
  for (std::size_t k = 0; k < s->time.size(); ++k)
    if (s->time[k] > discard) window.push_back(s->value[k]);
  auto deviation = [](const double* x, std::size_t n) {
    double mean = 0.0, squares = 0.0;
    for (std::size_t k = 0; k < n; ++k) mean += x[k] / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) squares += (x[k] - mean) * (x[k] - mean);
    return std::sqrt(squares / static_cast<double>(n - 1));
  };
  const std::size_t blocks = 8, size = window.size() / blocks;
  double sum = 0.0, squares = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const double d = deviation(window.data() + b * size, size);
    sum += d, squares += d * d;
  }
  const double mean = sum / blocks;
  const double spread = std::sqrt((squares / blocks - mean * mean) * blocks / (blocks - 1.0));
  return {deviation(window.data(), window.size()), spread / std::sqrt(static_cast<double>(blocks))};
}

// ---- step 1: dumbbells ------------------------------------------------------------------------

TEST(TutorialStep1, EulerMaruyamaBiasExactUpdateAndTheStressNoise) {
  const auto page = claims(tutorials / "step-1" / "README.md");
  // At rest, dt = 0.2: the exact update samples the equilibrium; Euler-Maruyama's discrete
  // equilibrium is <Q^2>/<Q^2>_eq = 1/(1 - dt/4) (the variance of its AR(1) recursion).
  const Measured exact = observable(run("step-1/rest.toml", {}, "rest-exact"), "q2_ratio");
  const Measured euler = observable(run("step-1/rest.toml", {"polymer.integrator=\"euler\""}, "rest-euler"), "q2_ratio");
  expect_stated(page, "rest.exact.q2_ratio", exact);
  expect_stated(page, "rest.euler.q2_ratio", euler);
  EXPECT_NEAR(exact.value, 1.0, 4.0 * exact.error);
  EXPECT_NEAR(euler.value, 1.0 / (1.0 - 0.2 / 4.0), 4.0 * euler.error);
  EXPECT_GT(euler.value - 1.0, 4.0 * euler.error);  // the bias is seen beyond the noise

  // In shear at Wi = 1: the instantaneous stress of N dumbbells scatters by
  // C3 sqrt(Var(Qx Qy)/N), Var(Qx Qy) = Cxx Cyy + Cxy^2 = 3 + 1 = 4 for the steady Hookean
  // conformation (MODEL.md section 6); the time-averaged eta_p's standard error falls as N^-1/2.
  const double c3 = 4.142e-3;
  std::map<int, Measured> relative_stderr;
  for (int n : {1000, 16000}) {
    const RunRecord r = run("step-1/shear.toml", {"polymer.dumbbells=" + std::to_string(n)}, "shear");
    const Measured scatter = series_deviation(r, "tau_xy", 10.0);
    const Measured scatter_per_unit = {scatter.value / (c3 * 2.0 / std::sqrt(n)), scatter.error / (c3 * 2.0 / std::sqrt(n))};
    expect_stated(page, "shear.n" + std::to_string(n) + ".scatter_ratio", scatter_per_unit);
    EXPECT_NEAR(scatter_per_unit.value, 1.0, 4.0 * scatter_per_unit.error) << "N = " << n;
    const Measured eta = observable(r, "eta_p");
    relative_stderr[n] = {100.0 * eta.error / c3, 0.0};
    EXPECT_NEAR(eta.value, c3, 4.0 * eta.error) << "N = " << n;
  }
  // Block standard errors of 20 blocks are themselves uncertain by 1/sqrt(2 * 19) = 16%: the
  // ratio of two is 4 within 4 x 23%.
  const double ratio = relative_stderr[1000].value / relative_stderr[16000].value;
  std::printf("claim %-28s measured %.6g (relative stderr of eta_p: %.3g%% at N = 1000, %.3g%% at 16000)\n",
              "shear.stderr_ratio", ratio, relative_stderr[1000].value, relative_stderr[16000].value);
  const auto stated_ratio = page.find("shear.stderr_ratio");
  ASSERT_NE(stated_ratio, page.end());
  EXPECT_LE(std::abs(stated_ratio->second.value - ratio), 0.5 * std::pow(10.0, -stated_ratio->second.decimals) * (1 + 1e-9));
  EXPECT_NEAR(ratio, 4.0, 4.0 * 4.0 * std::sqrt(2.0) / std::sqrt(2.0 * 19.0));
}

// ---- step 2: grids ----------------------------------------------------------------------------

TEST(TutorialStep2, BcfNoiseIsTheSameOnEveryGridAndConnffessitFallsWithTheCells) {
  const auto page = claims(tutorials / "step-2" / "README.md");
  std::map<std::string, std::map<int, Measured>> noise;
  for (const std::string method : {"bcf", "connffessit"}) {
    for (int cells : {16, 64, 256}) {
      const RunRecord r = run("step-2/startup.toml",
                              {"method=\"" + method + "\"", "couette.cells=" + std::to_string(cells)}, "startup");
      const std::string id = method + ".cells" + std::to_string(cells);
      noise[method][cells] = observable(r, "u_mid_std_startup");
      expect_stated(page, id + ".u_mid_std", noise[method][cells]);
      if (cells == 16) {
        const Measured peak = observable(r, "u_mid_peak");
        expect_stated(page, id + ".u_mid_peak", peak);
        EXPECT_NEAR(peak.value, *r.observable("u_mid_peak")->reference, 4.0 * peak.error) << method;
      }
    }
  }
  auto within = [](Measured a, Measured b) { return std::abs(a.value - b.value) <= 4.0 * std::hypot(a.error, b.error); };
  // BCF: the same fields on every grid, the same noise.
  EXPECT_TRUE(within(noise["bcf"][16], noise["bcf"][64]));
  EXPECT_TRUE(within(noise["bcf"][16], noise["bcf"][256]));
  // CONNFFESSIT: noisier than BCF at equal N, and falling as the root of the cell number.
  EXPECT_GT(noise["connffessit"][16].value - noise["bcf"][16].value,
            4.0 * std::hypot(noise["connffessit"][16].error, noise["bcf"][16].error));
  const Measured a = noise["connffessit"][16], b = noise["connffessit"][256];
  const double ratio = a.value / b.value, ratio_error = ratio * std::hypot(a.error / a.value, b.error / b.value);
  std::printf("connffessit u_mid_std 16 / 256 cells = %.3f +- %.3f (sqrt(16) = 4)\n", ratio, ratio_error);
  EXPECT_NEAR(ratio, 4.0, 4.0 * ratio_error);
  EXPECT_GT(ratio - 1.0, 4.0 * ratio_error);
}

}  // namespace
}  // namespace qflow::compare
