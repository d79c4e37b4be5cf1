// The grid methods through the comparison driver: the built-in startup-couette scene, its
// [couette] keys and their refusals, the three adapters' observables and references, and the
// resolution ladders.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>
#include <string>

#include "compare/comparison.h"
#include "compare/hdf5.h"
#include "compare/method.h"
#include "compare/runner.h"
#include "compare/scene.h"

namespace qflow::compare {
namespace {

// Loading (and building the method of) the scene with these overrides fails with a
// SceneError whose message contains `expected`.
void expect_refused(const std::vector<std::string>& overrides, const std::string& expected) {
  try {
    const Scene scene = load_scene("startup-couette", overrides);
    find_method(scene.method).build(scene);
    ADD_FAILURE() << "accepted; expected a refusal naming " << expected;
  } catch (const SceneError& error) {
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
  }
}

TEST(GridMethods, BadCouetteInputIsRefusedNamingTheKey) {
  expect_refused({"couette.Wi=0"}, "couette.Wi");
  expect_refused({"couette.Wi=-1"}, "couette.Wi");
  expect_refused({"couette.Re=0"}, "couette.Re");
  expect_refused({"couette.cells=1"}, "couette.cells");
  expect_refused({"couette.cells=0"}, "couette.cells");
  expect_refused({"couette.beta=0"}, "couette.beta");
  expect_refused({"time.dt=0"}, "time.dt");
  // Beyond the stability limit of the explicit stress coupling (many cells, little solvent).
  expect_refused({"couette.cells=256", "couette.beta=0.01", "time.dt=0.2", "time.steps=100",
                  "statistics.discard=1.0"},
                 "time.dt");
  // Keys that do not apply, and methods that cannot run the flow.
  expect_refused({"flow.type=\"shear\""}, "couette.beta");
  expect_refused({"method=\"ensemble\""}, "flow.type");
  // sph runs start-up Couette between walls of particles, at its own time step (startup-couette-sph).
  expect_refused({"method=\"sph\""}, "time.dt");
}

TEST(GridMethods, StochasticGridMethodsRefuseHomogeneousFlows) {
  for (const std::string method : {"bcf", "connffessit"}) {
    try {
      const Scene scene = load_scene("homogeneous-shear", {"method=\"" + method + "\""});
      find_method(method).build(scene);
      ADD_FAILURE() << method << " accepted simple shear";
    } catch (const SceneError& error) {
      EXPECT_NE(std::string(error.what()).find("startup-couette"), std::string::npos) << error.what();
    }
  }
}

// Cohen dumbbells between walls: bcf and connffessit step them (the exact Oldroyd-B curves are
// no reference for them: none along the run, the steady linear profile u(h/2) = U/2 only); the
// continuum method has no closure for them and refuses.
TEST(GridMethods, StochasticGridMethodsRunCohenDumbbellsAndTheContinuumRefusesThem) {
  const std::vector<std::string> cohen = {"polymer.spring=cohen", "polymer.cohen_b=20", "polymer.dumbbells=50",
                                          "couette.realisations=2"};
  for (const std::string method : {"bcf", "connffessit"}) {
    std::vector<std::string> overrides = cohen;
    overrides.push_back("method=\"" + method + "\"");
    const Scene scene = load_scene("startup-couette", overrides);
    const auto m = find_method(method).build(scene);
    for (int n = 0; n < 20; ++n) m->step();
    EXPECT_FALSE(m->instability().has_value()) << method;
    EXPECT_EQ(m->observable_names()[0], "u_mid");
    EXPECT_FALSE(m->reference_at(0, m->time()).has_value()) << method;
    EXPECT_EQ(m->steady_reference(0), 0.5) << method;
    EXPECT_EQ(m->groups().at("b"), 20.0) << method;
  }
  std::vector<std::string> overrides = cohen;
  overrides.push_back("method=\"continuum\"");
  expect_refused(overrides, "Cohen springs have no closure");
}

// The continuum method on a homogeneous scene is one conformation cell: Oldroyd-B follows the
// exact Hookean start-up and reaches the steady state; FENE-P reaches its own steady shear.
TEST(GridMethods, ContinuumOnAHomogeneousSceneIsOneConformationCell) {
  for (const std::string spring : {"hookean", "fene"}) {
    std::vector<std::string> overrides = {"method=\"continuum\"", "flow.shear_rate=5"};
    if (spring == "fene") overrides.insert(overrides.end(), {"polymer.spring=\"fene\"", "polymer.fene_b=20"});
    const Scene scene = load_scene("homogeneous-shear", overrides);
    const auto m = find_method("continuum").build(scene);
    ASSERT_EQ(m->observable_names().size(), 6u);
    EXPECT_EQ(m->observable_names()[2], "eta_p");
    std::vector<double> values;
    for (int n = 0; n < 50; ++n) m->step();  // t = 1
    m->observe(values);
    if (spring == "hookean") {
      for (std::size_t k = 0; k < values.size(); ++k)
        EXPECT_NEAR(values[k], *m->reference_at(k, 1.0), 1e-6 * std::abs(*m->reference_at(k, 1.0)))
            << m->observable_names()[k];
    } else {
      EXPECT_FALSE(m->reference_at(2, 1.0).has_value());  // no closed-form FENE-P start-up
    }
    for (int n = 50; n < 2000; ++n) m->step();  // t = 40: e^-40 of the start left
    EXPECT_FALSE(m->instability().has_value());
    m->observe(values);
    for (std::size_t k = 0; k < values.size(); ++k)
      EXPECT_NEAR(values[k], *m->steady_reference(k), 1e-6 * std::abs(*m->steady_reference(k)))
          << spring << " " << m->observable_names()[k];
  }
}

// Checkpoints of the continuum cell: run 600 steps; run 300, write a checkpoint, restore it into
// a fresh method and run on: the same conformation, bit for bit (ARKODE restarts at the
// checkpoint steps in both runs).
TEST(GridMethods, ContinuumCellRestoredFromACheckpointContinuesBitForBit) {
  const Scene scene = load_scene("homogeneous-shear", {"method=\"continuum\"", "flow.shear_rate=5",
                                                       "output.checkpoint_every=300", "time.steps=600"});
  const auto uninterrupted = find_method("continuum").build(scene);
  ASSERT_TRUE(uninterrupted->can_checkpoint());
  for (int n = 0; n < 600; ++n) uninterrupted->step();
  const auto first = find_method("continuum").build(scene);
  for (int n = 0; n < 300; ++n) first->step();
  const auto path = std::filesystem::temp_directory_path() / ("qflow-cell-checkpoint-" + std::to_string(::getpid()) + ".h5");
  {
    hdf5::File file(path.string());
    first->write_checkpoint(file.root().group("method"));
  }
  const auto restored = find_method("continuum").build(scene);
  {
    hdf5::File file(path.string(), hdf5::File::Mode::read);
    restored->restore_checkpoint(file.root().open("method"));
  }
  std::filesystem::remove(path);
  EXPECT_EQ(restored->steps_taken(), 300u);
  for (int n = 300; n < 600; ++n) restored->step();
  std::vector<double> a, b;
  uninterrupted->observe(a);
  restored->observe(b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    EXPECT_EQ(std::memcmp(&a[k], &b[k], sizeof(double)), 0) << uninterrupted->observable_names()[k];
}

// A deterministic method's window averages carry no statistical error: the runner reports
// their standard error as 0, and the report judges them against the noise-free tolerance.
TEST(GridMethods, DeterministicRunsReportNoStandardError) {
  const auto directory = std::filesystem::temp_directory_path() / "qflow_noise_free_run";
  std::filesystem::remove_all(directory);
  for (const std::string scene : {"homogeneous-shear", "startup-couette"}) {
    std::vector<std::string> overrides = {"method=\"continuum\""};
    if (scene == "homogeneous-shear") overrides.push_back("time.steps=1500");  // 30 lambda_H
    const Scene s = load_scene(scene, overrides);
    EXPECT_TRUE(find_method("continuum").build(s)->noise_free());
    const RunRecord run = run_scene(s, {directory / scene, 1, true});
    ASSERT_EQ(run.status, "ok");
    for (const auto& o : run.observables) {
      const bool whole_run = o.name == "u_mid_peak" || o.name == "t_u_mid_peak" || o.name == "u_mid_rms_error";
      if (!whole_run) {
        EXPECT_EQ(o.standard_error, 0.0) << scene << " " << o.name;
      }
    }
  }
  EXPECT_FALSE(find_method("ensemble").build(load_scene("homogeneous-shear", {}))->noise_free());
  std::filesystem::remove_all(directory);
}

TEST(GridMethods, EachMethodReportsTheStartupObservablesAgainstTheExactCurve) {
  for (const std::string method : {"continuum", "bcf", "connffessit"}) {
    const Scene scene = load_scene("startup-couette", {"method=\"" + method + "\"", "couette.cells=16",
                                                       "polymer.dumbbells=200", "couette.realisations=4"});
    const auto m = find_method(method).build(scene);
    const bool stochastic = method != "continuum";
    ASSERT_EQ(m->observable_names().size(), stochastic ? 3u : 2u);
    EXPECT_EQ(m->observable_names()[0], "u_mid");
    EXPECT_EQ(m->observable_names()[1], "wall_shear_stress");
    for (int n = 0; n < 50; ++n) m->step();  // t = 0.5: past the overshoot
    EXPECT_FALSE(m->instability().has_value());
    std::vector<double> values;
    m->observe(values);
    // Within 0.05 U of the exact u(h/2, 0.5) (16 cells, dt = 0.01; the noise of 4 x 200
    // CONNFFESSIT dumbbells per cell is about 0.02).
    EXPECT_NEAR(values[0], *m->reference_at(0, m->time()), 0.05) << method;
    EXPECT_EQ(*m->steady_reference(0), 0.5);
    const auto whole = m->run_observables();
    ASSERT_EQ(whole.size(), stochastic ? 4u : 3u);
    EXPECT_EQ(whole[0].name, "u_mid_peak");
    EXPECT_EQ(whole[1].name, "t_u_mid_peak");
    EXPECT_EQ(whole[2].name, "u_mid_rms_error");
    if (stochastic) {
      // The start-up noise: positive, and its standard error that of one sample deviation of
      // 4 realisations, sigma / sqrt(6).
      EXPECT_EQ(whole[3].name, "u_mid_std_startup");
      EXPECT_GT(whole[3].mean, 0.0) << method;
      EXPECT_NEAR(whole[3].standard_error, whole[3].mean / std::sqrt(6.0), 1e-15) << method;
    }
    EXPECT_NEAR(whole[0].mean, *whole[0].reference, 0.05) << method;
    EXPECT_EQ(whole[0].standard_error > 0.0, stochastic) << method;
    EXPECT_EQ(m->groups().at("Wi"), 1.0);
    EXPECT_NEAR(m->groups().at("E"), 10.0, 1e-12);
  }
}

// The largest |u - exact| over the velocity profiles the continuum method records through
// the start-up (t = 0.05 ... 1 lambda and the end of the run).
double largest_profile_error(std::size_t cells) {
  const Scene scene = load_scene("startup-couette", {"method=\"continuum\"", "couette.cells=" + std::to_string(cells),
                                                     "time.steps=200", "statistics.discard=1.0"});
  const auto m = find_method("continuum").build(scene);
  for (std::uint64_t n = 0; n < scene.time.steps; ++n) m->step();
  const auto profiles = m->profiles();
  EXPECT_EQ(profiles.size(), 6u);  // t = 0.05, 0.1, 0.25, 0.5, 1 and 2 (the end)
  double largest = 0.0;
  for (const auto& p : profiles) {
    EXPECT_EQ(p.position.size(), cells + 1);
    EXPECT_EQ(p.reference.size(), p.position.size());
    for (std::size_t i = 0; i < p.position.size(); ++i)
      largest = std::max(largest, std::abs(p.value[i] - p.reference[i]));
  }
  return largest;
}

TEST(GridMethods, ContinuumVelocityProfilesConvergeToTheExactProfiles) {
  // Second order in space: doubling the cells divides the largest error by about 4.
  const double coarse = largest_profile_error(16), fine = largest_profile_error(32);
  std::printf("continuum profile error: 16 cells %.3e, 32 cells %.3e, ratio %.2f\n", coarse, fine, coarse / fine);
  EXPECT_LT(fine, coarse / 3.0);
  EXPECT_LT(fine, 1e-3);
}

TEST(GridMethods, TheReportDrawsTheCouetteCharts) {
  const auto directory = std::filesystem::temp_directory_path() / ("qflow-couette-report-" + std::to_string(::getpid()));
  std::filesystem::remove_all(directory);
  const std::vector<std::string> small = {"time.steps=50", "statistics.discard=0.25", "statistics.blocks=5",
                                          "couette.realisations=2", "compare.continuum.cells=[16]",
                                          "compare.bcf.fields=[50]", "compare.connffessit.dumbbells=[50]"};
  const Comparison comparison = run_comparison("startup-couette", small, {directory, 1, true, 1, {}});
  ASSERT_EQ(comparison.runs.size(), 6u);  // and sph in three forms, at its own time step (compare.sph.dt)
  for (const auto& run : comparison.runs) EXPECT_EQ(run.status, "ok") << run.label;
  // Every method's u(h/2, t) at the same times: sph takes 50 steps of 5e-4 per grid step of 0.01.
  auto times_of = [](const RunRecord& run) {
    for (const Series& s : run.series)
      if (s.name == "u_mid") return s.time;
    return std::vector<double>{};
  };
  const std::vector<double> grid = times_of(comparison.runs.front());
  ASSERT_FALSE(grid.empty());
  for (const auto& run : comparison.runs) {
    const std::vector<double> times = times_of(run);
    ASSERT_EQ(times.size(), grid.size()) << run.label;
    for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(times[k], grid[k], 1e-12) << run.label << " point " << k;
  }
  if (std::system("command -v gnuplot > /dev/null") == 0) {
    for (const char* chart : {"couette_mid_gap", "couette_profiles"})
      EXPECT_TRUE(std::filesystem::exists(directory / "charts" / (std::string(chart) + ".png"))) << chart;
  }
  // Every method on the shared charts: the chart data hold a block per method's finest run.
  for (const char* chart : {"couette_mid_gap", "couette_profiles"}) {
    std::ifstream in(directory / "charts" / (std::string(chart) + ".dat"));
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* run : {"# continuum-cells16", "# bcf-dumbbells50", "# connffessit-dumbbells50",
                            "# sph-model-a-gap_particles10", "# sph-model-b-gap_particles10",
                            "# sph-shared-fields-gap_particles10"})
      EXPECT_NE(data.find(run), std::string::npos) << chart << " lacks " << run;
  }
  std::filesystem::remove_all(directory);
}

TEST(GridMethods, TheComparisonRunsEveryMethodOverItsLadder) {
  const auto plan = plan_comparison("startup-couette", {});
  std::vector<std::string> folders;
  for (const auto& run : plan) folders.push_back(run.folder);
  const std::vector<std::string> expected = {"continuum-cells16",    "continuum-cells64",
                                             "bcf-dumbbells100",     "bcf-dumbbells1000",
                                             "connffessit-dumbbells100", "connffessit-dumbbells1000",
                                             "sph-model-a-gap_particles10", "sph-model-b-gap_particles10",
                                             "sph-shared-fields-gap_particles10"};
  EXPECT_EQ(folders, expected);
}

}  // namespace
}  // namespace qflow::compare
