// The qflow command as scripts use it: exit statuses (0 ok, 1 run failed or unstable, 2 bad
// input), messages naming the key, and no output folder left behind by a refused scene.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "compare/hdf5.h"
#include "polymer/references.h"
#include "support/qflow_command.h"

namespace fs = std::filesystem;

namespace {

using qflow::testing::Outcome;
using qflow::testing::run_qflow;

class Cli : public qflow::testing::WorkingFolderTest {
 protected:
  // A refused scene: exit 2, the message names `expected`, and nothing was written.
  void expect_refused(const std::string& arguments, const std::string& expected) {
    const Outcome outcome = run_qflow(arguments, cwd_);
    EXPECT_EQ(outcome.status, 2) << arguments << "\n" << outcome.output;
    EXPECT_NE(outcome.output.find(expected), std::string::npos) << arguments << "\n" << outcome.output;
    EXPECT_FALSE(fs::exists(cwd_ / "runs")) << arguments;
    EXPECT_FALSE(fs::exists(cwd_ / "out")) << arguments;
  }
  void write(const std::string& name, const std::string& text) { std::ofstream(cwd_ / name) << text; }
};

}  // namespace

TEST_F(Cli, BadScenesExitWithStatusTwoAndWriteNothing) {
  expect_refused("run homogeneous-shear --set polymer.dumbels=10", "polymer.dumbbells");
  expect_refused("run homogeneous-shear --set time.dt=fast", "time.dt");
  expect_refused("run homogeneous-shear --set fluid.viscosity=-1", "fluid.viscosity");
  expect_refused("run homogeneous-shear --set polymer.dumbbells=0 --out out", "polymer.dumbbells");
  expect_refused("run missing.toml", "does not exist");
  expect_refused("run no-such-scene", "homogeneous-shear");
  write("broken.toml", "method = \"ensemble\"\n[polymer\n");
  expect_refused("run broken.toml", "malformed TOML");
  expect_refused("compare homogeneous-shear --set compare.ensemble.dumbbells=[0]", "compare.ensemble.dumbbells");
  expect_refused("run homogeneous-shear --set polymer.dumbbells=4000000000 --set dimension=3",
                 "more than");  // the memory guard, before allocating
  expect_refused("frobnicate", "subcommand");
}

TEST_F(Cli, RunWritesSummaryAndExitsZero) {
  const Outcome outcome =
      run_qflow("run homogeneous-shear --set polymer.dumbbells=1000 --set time.steps=1000 --out out --quiet", cwd_);
  EXPECT_EQ(outcome.status, 0) << outcome.output;
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "summary.json"));
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "result.h5"));
}

// Cohen dumbbells at rest (the equilibrium scene, 10^4 dumbbells for 50 lambda_H): <Q^2> and
// q2_ratio stay at the quadrature's <Q^2>_eq within 4 of the run's own standard errors (the
// estimator the coverage test shows calibrated, tests/compare/test_coverage.cpp).
TEST_F(Cli, CohenDumbbellsAtRestStayAtTheirEquilibrium) {
  const Outcome outcome =
      run_qflow("run equilibrium --set polymer.spring=cohen --set polymer.cohen_b=10 --out out --quiet", cwd_);
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  std::ifstream in(cwd_ / "out" / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  const double c2 = summary["scene"]["reduced"]["C2"];
  const double expected =
      c2 * c2 * qflow::polymer::reference::equilibrium_q2(2, qflow::polymer::Spring::cohen(10.0));
  const nlohmann::json& q2 = summary["observables"]["q2"];
  EXPECT_NEAR(q2["reference"].get<double>(), expected, 1e-12 * expected);
  EXPECT_NEAR(q2["mean"].get<double>(), expected, 4 * q2["stderr"].get<double>()) << q2;
  const nlohmann::json& ratio = summary["observables"]["q2_ratio"];
  EXPECT_NEAR(ratio["mean"].get<double>(), 1.0, 4 * ratio["stderr"].get<double>()) << ratio;
  EXPECT_EQ(summary["groups"]["b"].get<double>(), 10.0);
}

// Where a method has no model of Cohen's spring it refuses the scene: the continuum method's
// closures are Oldroyd-B and FENE-P, and sph between walls runs Hookean dumbbells only.
TEST_F(Cli, CohenSpringsAreRefusedWhereAMethodHasNoModelOfThem) {
  const std::string closure = "scene key 'polymer.spring' = \"cohen\": the continuum solver closes its conformation";
  expect_refused("run homogeneous-shear --set method=continuum --set polymer.spring=cohen", closure);
  expect_refused("run startup-couette --set method=continuum --set polymer.spring=cohen", closure);
  expect_refused("run startup-couette-sph --set polymer.spring=cohen",
                 "scene key 'polymer.spring' = \"cohen\": the sph method between walls runs Hookean dumbbells");
}

TEST_F(Cli, ScenesAndShow) {
  const Outcome scenes = run_qflow("scenes", cwd_);
  EXPECT_EQ(scenes.status, 0);
  EXPECT_NE(scenes.output.find("homogeneous-shear"), std::string::npos);
  const Outcome show = run_qflow("show homogeneous-shear --set flow.shear_rate=2.5", cwd_);
  EXPECT_EQ(show.status, 0);
  EXPECT_NE(show.output.find("shear_rate = 2.5"), std::string::npos) << show.output;
  // What show prints is a scene that runs.
  write("shown.toml", show.output);
  EXPECT_EQ(run_qflow("show shown.toml", cwd_).output.find("shear_rate = 2.5") != std::string::npos, true);
}

TEST_F(Cli, CompareWritesComparisonAndReport) {
  const Outcome outcome = run_qflow(
      "compare homogeneous-shear --set compare.shear_rates=[0.5,2.0] --set compare.ensemble.dumbbells=[500,2000] "
      "--set time.steps=1000 --set compare.methods='[\"ensemble\",\"continuum\"]' --out cmp --quiet", cwd_);
  EXPECT_EQ(outcome.status, 0) << outcome.output;
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "comparison.json"));
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "report.html"));
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "ensemble-rate0.5-dumbbells500" / "summary.json"));
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "ensemble-rate2-dumbbells2000" / "result.h5"));
}

// ---- Checkpoints and exact restart, one case per method that checkpoints ----------------------
// Run N steps; run again, killed (SIGKILL) right after a checkpoint, and restart: the final
// state, the series and the observables are those of the uninterrupted run, bit for bit. A
// kill in the middle of a later checkpoint write leaves the earlier checkpoint usable.
namespace {

struct RestartCase {
  std::string name;
  std::string run;                   // a `qflow run` with output.checkpoint_every = 50 or 250
  std::vector<std::string> datasets;  // "group/dataset" of result.h5, compared bit for bit
  std::uint64_t kill_after, kill_during;  // checkpoint steps
};

// The chosen datasets and the observables of a run folder.
struct RunResult {
  std::vector<std::vector<double>> state;
  std::string observables;
};

RunResult read_result(const fs::path& dir, const std::vector<std::string>& datasets) {
  const qflow::compare::hdf5::File file((dir / "result.h5").string(), qflow::compare::hdf5::File::Mode::read);
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  RunResult result{{}, summary["observables"].dump()};
  for (const auto& path : datasets) {
    const std::size_t slash = path.find('/');
    result.state.push_back(file.root().open(path.substr(0, slash)).read_doubles(path.substr(slash + 1)));
  }
  return result;
}

void expect_bit_identical(const RunResult& whole, const RunResult& continued, const std::vector<std::string>& datasets) {
  for (std::size_t k = 0; k < datasets.size(); ++k) {
    ASSERT_EQ(whole.state[k].size(), continued.state[k].size()) << datasets[k];
    EXPECT_EQ(std::memcmp(whole.state[k].data(), continued.state[k].data(), whole.state[k].size() * sizeof(double)), 0)
        << datasets[k] << " differs from the uninterrupted run's";
  }
  EXPECT_EQ(whole.observables, continued.observables);
}

const std::string couette_checkpointed =
    "run startup-couette --set time.steps=200 --set statistics.discard=0 --set statistics.blocks=2 "
    "--set polymer.dumbbells=100 --set couette.realisations=2 --set output.checkpoint_every=50 --quiet";
const std::vector<std::string> couette_state{"state/velocity", "state/n1", "state/u_mid_realisations",
                                             "state/velocity_profiles", "series/time", "series/u_mid",
                                             "series/wall_shear_stress"};

void PrintTo(const RestartCase& c, std::ostream* out) { *out << c.name; }

class Restart : public Cli, public ::testing::WithParamInterface<RestartCase> {};

}  // namespace

TEST_P(Restart, KilledRunRestartsFromItsCheckpointBitForBit) {
  const RestartCase& c = GetParam();
  ASSERT_EQ(run_qflow(c.run + " --out whole", cwd_).status, 0);
  const Outcome killed = run_qflow(c.run + " --out killed", cwd_, "QFLOW_KILL_AFTER_CHECKPOINT=" + std::to_string(c.kill_after));
  ASSERT_EQ(killed.status, 128 + 9) << "the run should have died of SIGKILL: " << killed.output;
  ASSERT_TRUE(fs::exists(cwd_ / "killed" / "checkpoint.h5"));
  ASSERT_FALSE(fs::exists(cwd_ / "killed" / "summary.json"));
  const Outcome restarted = run_qflow("restart killed --quiet", cwd_);
  ASSERT_EQ(restarted.status, 0) << restarted.output;
  expect_bit_identical(read_result(cwd_ / "whole", c.datasets), read_result(cwd_ / "killed", c.datasets), c.datasets);
  EXPECT_FALSE(fs::exists(cwd_ / "killed" / "checkpoint.h5")) << "a finished run keeps no checkpoint";
}

TEST_P(Restart, KillDuringACheckpointWriteLeavesThePreviousOneUsable) {
  const RestartCase& c = GetParam();
  ASSERT_EQ(run_qflow(c.run + " --out whole", cwd_).status, 0);
  const Outcome killed = run_qflow(c.run + " --out killed", cwd_, "QFLOW_KILL_DURING_CHECKPOINT=" + std::to_string(c.kill_during));
  ASSERT_EQ(killed.status, 128 + 9) << killed.output;
  ASSERT_TRUE(fs::exists(cwd_ / "killed" / "checkpoint.h5.partial")) << "the kill came mid-write";
  const Outcome restarted = run_qflow("restart killed --quiet", cwd_);  // from the checkpoint before
  ASSERT_EQ(restarted.status, 0) << restarted.output;
  expect_bit_identical(read_result(cwd_ / "whole", c.datasets), read_result(cwd_ / "killed", c.datasets), c.datasets);
}

INSTANTIATE_TEST_SUITE_P(
    Methods, Restart,
    ::testing::Values(
        RestartCase{"ensemble",
                    "run homogeneous-shear --set polymer.dumbbells=3000 --set time.steps=1000 --set statistics.discard=5 "
                    "--set output.checkpoint_every=250 --quiet",
                    {"state/q", "series/time", "series/tau_xy", "series/q2"}, 500, 750},
        RestartCase{"continuum", couette_checkpointed + " --set method=continuum", couette_state, 100, 150},
        RestartCase{"bcf", couette_checkpointed + " --set method=bcf", couette_state, 100, 150},
        RestartCase{"connffessit", couette_checkpointed + " --set method=connffessit", couette_state, 100, 150}),
    [](const ::testing::TestParamInfo<RestartCase>& info) { return info.param.name; });

TEST_F(Cli, RestartWithoutACheckpointIsBadInput) {
  expect_refused("restart nowhere", "no checkpoint");
}

// ---- Forced instabilities, one per method ------------------------------------------------------
// A run that goes unstable stops with exit status 1; summary.json says "unstable", why and
// when, and reports no averages; result.h5 holds the last good state, which is the state an
// uninterrupted run of that many steps ends with, bit for bit.
namespace {

struct UnstableRun {
  nlohmann::json summary;
  std::int64_t state_step;  // of the state in result.h5
  double state_time;
  std::vector<double> state;
};

UnstableRun read_run(const fs::path& dir, const std::string& dataset) {
  const qflow::compare::hdf5::File file((dir / "result.h5").string(), qflow::compare::hdf5::File::Mode::read);
  const auto state = file.root().open("state");
  std::ifstream in(dir / "summary.json");
  return {nlohmann::json::parse(in), state.read_int64_attribute("step"), state.read_double_attribute("time"),
          state.read_doubles(dataset)};
}

class Instability : public Cli {
 protected:
  // Runs `arguments` (which must go unstable with `reason`) and checks what it leaves; then,
  // if the last good state is past the start, checks it against a run of that many steps.
  void expect_unstable(const std::string& arguments, const std::string& reason, const std::string& dataset,
                       double dt, const std::string& environment = "") {
    const Outcome outcome = run_qflow(arguments + " --quiet --out unstable", cwd_, environment);
    ASSERT_EQ(outcome.status, 1) << outcome.output;
    EXPECT_NE(outcome.output.find(reason), std::string::npos) << outcome.output;
    const UnstableRun run = read_run(cwd_ / "unstable", dataset);
    EXPECT_EQ(run.summary["status"], "unstable");
    const std::string summary_reason = run.summary["failure"]["reason"];
    EXPECT_NE(summary_reason.find(reason), std::string::npos) << summary_reason;
    ASSERT_TRUE(run.summary["failure"]["time"].is_number()) << run.summary["failure"];
    const double failure_time = run.summary["failure"]["time"];
    // Every step is observed in these scenes but sph's, so the last good state is the step
    // before the failure (sph: the last observed step before it).
    EXPECT_LT(run.state_time, failure_time);
    EXPECT_NEAR(run.state_time, static_cast<double>(run.state_step) * dt, 1e-9 * failure_time);
    for (const auto& [name, observable] : run.summary["observables"].items()) {
      EXPECT_TRUE(observable["mean"].is_null()) << name << " of an unstable run: " << observable;
    }
    for (double x : run.state) ASSERT_TRUE(std::isfinite(x)) << "the last good state is not finite";
    if (run.state_step == 0) return;

    const Outcome shorter = run_qflow(arguments + " --set time.steps=" + std::to_string(run.state_step) +
                                      " --quiet --out shorter", cwd_);
    ASSERT_EQ(shorter.status, 0) << shorter.output;
    const UnstableRun whole = read_run(cwd_ / "shorter", dataset);
    ASSERT_EQ(whole.state.size(), run.state.size());
    EXPECT_EQ(std::memcmp(whole.state.data(), run.state.data(), run.state.size() * sizeof(double)), 0)
        << "the last good state differs from that of an uninterrupted run of " << run.state_step << " steps";
  }
};

// Euler–Maruyama FENE dumbbells at Wi = 50 step past Q0 within a few steps.
const std::string euler_fene = " --set polymer.spring=fene --set polymer.fene_b=50 --set polymer.integrator=euler";
// Start-up Couette flow, 100 steps, averages from the start.
const std::string couette_run = "run startup-couette --set time.steps=100 --set statistics.discard=0 --set statistics.blocks=2 "
                                "--set polymer.dumbbells=100 --set couette.realisations=2";

}  // namespace

TEST_F(Instability, EnsembleFeneExtension) {
  expect_unstable("run fene-shear --set polymer.integrator=euler --set flow.shear_rate=50 --set polymer.dumbbells=1000 "
                  "--set statistics.discard=0 --set statistics.blocks=2",
                  "FENE extension exceeded", "q", 0.01);
}

// The poisoned observations of step 250 (QFLOW_POISON_AT_STEP) stand for a state gone
// non-finite; the last good state, step 249, is recomputed from the checkpoint of step 200.
TEST_F(Instability, EnsembleNonFiniteFromTheLastCheckpoint) {
  expect_unstable("run homogeneous-shear --set polymer.dumbbells=500 --set time.steps=400 --set statistics.discard=0 "
                  "--set output.checkpoint_every=100",
                  "non-finite observable 'tau_xy'", "q", 0.02, "QFLOW_POISON_AT_STEP=250");
  EXPECT_TRUE(fs::exists(cwd_ / "unstable" / "checkpoint.h5")) << "an unstable run keeps its checkpoint";
}

TEST_F(Instability, BcfFeneExtension) {
  expect_unstable(couette_run + " --set method=bcf --set couette.Wi=20" + euler_fene, "FENE extension exceeded",
                  "velocity", 0.01);
}

TEST_F(Instability, ConnffessitFeneExtension) {
  expect_unstable(couette_run + " --set method=connffessit --set couette.Wi=20" + euler_fene,
                  "FENE extension exceeded", "velocity", 0.01);
}

// ARKODE's error control keeps the continuum solution sound however hard the flow: its
// instability is forced through the observations.
TEST_F(Instability, ContinuumNonFinite) {
  expect_unstable(couette_run + " --set method=continuum", "non-finite observable 'u_mid'", "velocity", 0.01,
                  "QFLOW_POISON_AT_STEP=60");
}

// sph observes every 40th step (sph-shear), so the poisoned step 160 falls back on step 120.
TEST_F(Instability, SphNonFinite) {
  expect_unstable("run sph-shear --set sph.particles=400 --set sph.cutoff=0.15 --set time.steps=200 "
                  "--set statistics.discard=0 --set statistics.blocks=2",
                  "non-finite observable 'tau_xy'", "velocity", 1.25e-4, "QFLOW_POISON_AT_STEP=160");
}
