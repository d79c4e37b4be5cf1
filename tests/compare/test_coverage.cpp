// Coverage of the error bars: are the standard errors qflow prints honest? For cases with
// exact answers, K independent seeds each give z = (mean - exact) / stderr for every
// observable. Calibrated error bars give z of mean 0 and variance 1, and |z| <= 2 for 95.45% of
// the seeds. Each is checked within 3 of its own sampling errors: 1/sqrt(K) for the mean,
// sqrt(2/K) for the mean of z^2 (a chi-square with one degree of freedom has variance 2), and
// sqrt(p (1 - p) / K) for the binomial fraction.
//
// The windows span about a thousand integrated autocorrelation times: the autocorrelation
// estimate of tau_int then scatters by sqrt(2 (2M + 1) / n), about 10%, so the standard error
// by 5%, and z is normal to within E[z^2] - 1 of about 1%. At 50-100 correlation times (the
// default scenes) the standard error itself scatters by 20-40%, z follows roughly a t
// distribution with n / (2M + 1) (about 10) degrees of freedom, and a coverage test at that
// length reads |z| <= 2 for about 90% (README, "How honest are the error bars").
//
// A deliberately wrong estimator must fail: fixed blocks of one lambda_H, shorter than the
// correlation time of the stresses (about 1.5 lambda_H), make the standard errors too small.
//
// K = 100 seeds a case for the ensemble, 40 for SPH and the grid methods (about four
// CPU-minutes in all); QFLOW_COVERAGE_SEEDS=K sets K for every case, as for the README's table (K = 400).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "compare/runner.h"
#include "compare/scene.h"

namespace qflow::compare {
namespace {

// The seeds of a case: `fallback`, or QFLOW_COVERAGE_SEEDS.
int seeds(int fallback) {
  const char* text = std::getenv("QFLOW_COVERAGE_SEEDS");
  return text != nullptr && std::atoi(text) > 1 ? std::atoi(text) : fallback;
}

namespace fs = std::filesystem;

// One run of a scene with its own seed, in a scratch folder.
RunRecord run_seed(const std::string& scene, std::vector<std::string> overrides, int seed) {
  overrides.push_back("seed=" + std::to_string(seed));
  const fs::path directory = fs::temp_directory_path() / ("qflow-coverage-" + std::to_string(::getpid()));
  RunRecord record = run_scene(load_scene(scene, overrides), {directory, 1, true});
  fs::remove_all(directory);
  EXPECT_EQ(record.status, "ok") << scene;
  return record;
}

// Which standard error a z-score divides by: the reported one, or the fixed-block estimate
// kept beside it (statistics.blocks).
enum class Error { reported, fixed_blocks };

using ZScores = std::map<std::string, std::vector<double>>;

// z for each named observable over `count` seeds from `first_seed`, by both standard errors.
std::map<Error, ZScores> z_scores(const std::string& scene, const std::vector<std::string>& overrides,
                                  const std::vector<std::string>& names, int first_seed, int count) {
  std::map<Error, ZScores> z;
  for (int k = 0; k < count; ++k) {
    const RunRecord r = run_seed(scene, overrides, first_seed + k);
    for (const auto& name : names) {
      const ObservableResult* o = r.observable(name);
      if (o == nullptr || !o->reference || !(o->standard_error > 0.0) || !o->window) {
        ADD_FAILURE() << name << " has no reference or no standard error";
        continue;
      }
      z[Error::reported][name].push_back((o->mean - *o->reference) / o->standard_error);
      z[Error::fixed_blocks][name].push_back((o->mean - *o->reference) / o->window->stderr_blocks);
    }
  }
  return z;
}

struct Coverage {
  double mean = 0.0, mean_square = 0.0, within_two = 0.0;
  std::size_t count = 0;
};

Coverage coverage(const std::vector<double>& z) {
  Coverage c;
  c.count = z.size();
  for (double x : z) c.mean += x, c.mean_square += x * x, c.within_two += std::abs(x) <= 2.0 ? 1.0 : 0.0;
  c.mean /= c.count, c.mean_square /= c.count, c.within_two /= c.count;
  return c;
}

constexpr double kWithinTwo = 0.954499736;  // P(|z| <= 2) of a standard normal

// Which of the three statistics lie outside 3 of their sampling errors (empty: calibrated).
std::string miscalibration(const Coverage& c) {
  const double k = static_cast<double>(c.count);
  std::string out;
  if (std::abs(c.mean) > 3.0 / std::sqrt(k)) out += " mean z";
  if (std::abs(c.mean_square - 1.0) > 3.0 * std::sqrt(2.0 / k)) out += " mean z^2";
  if (std::abs(c.within_two - kWithinTwo) > 3.0 * std::sqrt(kWithinTwo * (1.0 - kWithinTwo) / k)) out += " |z|<=2";
  return out;
}

void print(const std::string& label, const std::string& name, const Coverage& c) {
  std::printf("coverage %-34s %-18s K %3zu  mean z %+.3f  mean z^2 %.3f  |z|<=2 %.3f\n", label.c_str(),
              name.c_str(), c.count, c.mean, c.mean_square, c.within_two);
}

void expect_calibrated(const std::string& label, const ZScores& z) {
  for (const auto& [name, values] : z) {
    const Coverage c = coverage(values);
    print(label, name, c);
    EXPECT_EQ(miscalibration(c), "") << label << " " << name;
  }
}

// The estimator that must fail: its z-scores spread beyond the limits, the error bars too small.
void expect_miscalibrated(const std::string& label, const ZScores& z) {
  for (const auto& [name, values] : z) {
    const Coverage c = coverage(values);
    print(label, name, c);
    EXPECT_NE(miscalibration(c), "") << label << " " << name << ": too-small error bars passed the coverage test";
    EXPECT_GT(c.mean_square, 1.0 + 3.0 * std::sqrt(2.0 / c.count)) << label << " " << name;
  }
}

// The homogeneous ensemble: 100 Hookean dumbbells, the exact update (no time-step bias),
// 2000 lambda_H of steady shear sampled every 0.1 lambda_H; the fixed-block estimate beside
// the reported one with 2000 blocks of 1 lambda_H.
std::vector<std::string> ensemble_case(int dimension, double shear_rate) {
  return {"dimension=" + std::to_string(dimension), "flow.shear_rate=" + std::to_string(shear_rate),
          "polymer.dumbbells=100", "time.dt=0.05", "time.steps=40200", "statistics.discard=10",
          "statistics.sample_every=2", "statistics.blocks=2000", "output.series_every=40200"};
}
const std::vector<std::string> ensemble_observables = {"eta_p", "psi1", "q2_ratio"};

TEST(Coverage, HookeanEnsembleInSteadyShear2DAndShortFixedBlocksFail) {
  auto z = z_scores("homogeneous-shear", ensemble_case(2, 1.0), ensemble_observables, 1000, seeds(100));
  expect_calibrated("ensemble 2D Wi 1", z[Error::reported]);
  expect_miscalibrated("ensemble 2D Wi 1, blocks of 1", z[Error::fixed_blocks]);
  z = z_scores("homogeneous-shear", ensemble_case(2, 5.0), ensemble_observables, 3000, seeds(100));
  expect_calibrated("ensemble 2D Wi 5", z[Error::reported]);
}

TEST(Coverage, HookeanEnsembleInSteadyShear3D) {
  expect_calibrated("ensemble 3D Wi 1",
                    z_scores("homogeneous-shear", ensemble_case(3, 1.0), ensemble_observables, 5000, seeds(100))[Error::reported]);
}

// SPH particles in Lees-Edwards shear at Wi = 1 whose dumbbells (4 per particle) are advected by
// the imposed gradient (sph.dumbbell_gradient = "imposed"): their statistics are then the
// Hookean ensemble's, whatever the particles do. 64 particles in reduced units with a soft
// equation of state (C5 = 25) so that dt = 0.01 is stable; 500 lambda_H sampled every 0.05
// (tau_int of the stresses about 1.7 lambda_H: 300 correlation times).
const char* const kSphShearScene = R"(description = "coverage: SPH with the imposed gradient"
method = "sph"
dimension = 2
units = "reduced"
[reduced]
C1 = 0.083333333333333333
C2 = 4.69e-3
C3 = 4.142e-3
C5 = 25.0
[polymer]
spring = "hookean"
dumbbells = 4
[flow]
type = "shear"
shear_rate = 1.0
[time]
dt = 1.0e-2
steps = 50500
[statistics]
discard = 5.0
sample_every = 5
[output]
series_every = 50500
[sph]
particles = 64
cutoff = 0.33
dumbbell_gradient = "imposed"
)";

TEST(Coverage, SphWithTheImposedGradientInSteadyShear) {
  const fs::path scene = fs::temp_directory_path() / ("qflow-coverage-sph-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(scene) << kSphShearScene;
  expect_calibrated("sph imposed gradient, Wi 1",
                    z_scores(scene.string(), {}, ensemble_observables, 11000, seeds(40))[Error::reported]);
  fs::remove(scene);
}

// The grid methods in steady Couette flow (startup-couette, beta = 1/9, Wi = 1; 16 cells, two
// realisations of 10 fields or dumbbells per cell, dt = 0.01), 500 lambda_H sampled every
// 0.1 lambda_H: the wall shear stress, whose correlation time is about 1.5 lambda_H. BCF's
// fields carry no finite-ensemble bias, so its z is measured against the exact eta_0 U / h.
// CONNFFESSIT's wall stress is biased low by about 2.74 / N (tests/bcf/
// test_finite_ensemble_bias.cpp), so its exact value is not its expectation: its error bars are
// checked against the scatter of its seeds instead, sd(means)^2 / mean(stderr^2) = 1 within
// 3 sqrt(2 / (K - 1)).
std::vector<std::string> couette_case(const std::string& method) {
  return {"method=\"" + method + "\"", "polymer.dumbbells=10", "couette.cells=16", "couette.realisations=2",
          "time.steps=51000", "statistics.sample_every=10", "output.series_every=51000"};
}

TEST(Coverage, BcfWallStressInSteadyCouetteFlow) {
  expect_calibrated("bcf steady Couette",
                    z_scores("startup-couette", couette_case("bcf"), {"wall_shear_stress"}, 7000, seeds(40))[Error::reported]);
}

TEST(Coverage, ConnffessitWallStressScatterMatchesItsErrorBars) {
  std::vector<double> means, variances;
  for (int k = 0, count = seeds(40); k < count; ++k) {
    const ObservableResult* o =
        run_seed("startup-couette", couette_case("connffessit"), 9000 + k).observable("wall_shear_stress");
    ASSERT_NE(o, nullptr);
    means.push_back(o->mean);
    variances.push_back(o->standard_error * o->standard_error);
  }
  double mean = 0.0, mean_variance = 0.0, squares = 0.0;
  for (std::size_t k = 0; k < means.size(); ++k) mean += means[k] / means.size(), mean_variance += variances[k] / means.size();
  for (double m : means) squares += (m - mean) * (m - mean);
  const double ratio = squares / (means.size() - 1.0) / mean_variance;
  std::printf("coverage connffessit steady Couette: mean %.5f, sd(means)^2 / mean(stderr^2) = %.3f over K = %zu\n",
              mean, ratio, means.size());
  EXPECT_NEAR(ratio, 1.0, 3.0 * std::sqrt(2.0 / (means.size() - 1.0)));
}

}  // namespace
}  // namespace qflow::compare
