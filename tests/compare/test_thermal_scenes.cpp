// The scene side of the thermal SPH model (sph.energy = "ideal-gas"; particles/fluid.h): every
// thermal key refused with a message naming it when out of range or not applicable, the keys
// reaching the fluid (seen through the run's groups), the built-in scenes heat-conduction,
// polymer-diffusion and viscous-heating listed, shown and run, and the thermal observables in
// summary.json, checkpointed with the run. Short runs of the scenes' own 2500 particles keep
// each test to a second or two; the physics of the modes and of the heating is tested elsewhere.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "compare/hdf5.h"
#include "compare/method.h"
#include "compare/scene.h"
#include "support/qflow_command.h"

namespace fs = std::filesystem;
using namespace qflow::compare;

namespace {

const std::vector<std::string> thermal_scenes{"heat-conduction", "polymer-diffusion", "viscous-heating"};

const std::vector<std::string> thermal_observables{
    "temperature_mean", "temperature_variance", "temperature_mode", "entropy", "internal_energy",
    "total_energy", "dumbbell_number", "dumbbell_number_mode", "heating_rate"};

// The message of the SceneError that loading (and building, with `build`) the scene raises, or
// "" if it raises none.
std::string refusal(const std::string& scene, const std::vector<std::string>& overrides, bool build = false) {
  try {
    const Scene s = load_scene(scene, overrides);
    if (build) find_method("sph").build(s);
  } catch (const SceneError& error) {
    return error.what();
  }
  return "";
}

// Whether text holds every one of the parts.
::testing::AssertionResult mentions(const std::string& text, const std::vector<std::string>& parts) {
  for (const auto& part : parts) {
    if (text.find(part) == std::string::npos) {
      return ::testing::AssertionFailure() << "'" << part << "' missing from: " << (text.empty() ? "(accepted)" : text);
    }
  }
  return ::testing::AssertionSuccess();
}

std::string text_of(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A run of a few steps of a built-in scene: observed every 10 steps, all of it averaged.
std::string short_run(const std::string& scene, int steps) {
  return "run " + scene + " --quiet --set time.steps=" + std::to_string(steps) +
         " --set statistics.discard=0 --set statistics.blocks=2 --set statistics.sample_every=10"
         " --set output.series_every=10 ";
}

class ThermalScenes : public qflow::testing::WorkingFolderTest {};

}  // namespace

TEST(ThermalKeys, OutOfRangeValuesAreRefusedNamingTheKey) {
  const std::string hc = "heat-conduction";
  EXPECT_TRUE(mentions(refusal(hc, {"sph.energy=\"adiabatic\""}), {"sph.energy", "\"isothermal\", \"ideal-gas\""}));
  EXPECT_TRUE(mentions(refusal(hc, {"sph.heat_capacity_ratio=1.0"}), {"sph.heat_capacity_ratio", "must be > 1"}));
  EXPECT_TRUE(mentions(refusal(hc, {"sph.conductivity=-1.0"}), {"sph.conductivity", "must be >= 0"}));
  EXPECT_TRUE(mentions(refusal("polymer-diffusion", {"sph.polymer_diffusivity=-0.1"}),
                       {"sph.polymer_diffusivity", "must be >= 0"}));
  EXPECT_TRUE(mentions(refusal(hc, {"sph.thermal_noise=1"}), {"sph.thermal_noise", "must be true or false"}));
  EXPECT_TRUE(mentions(refusal(hc, {"sph.thermal_noise=true", "sph.molecules_per_particle=0"}),
                       {"sph.molecules_per_particle", "must be > 0"}));
  for (const char* amplitude : {"1.0", "-1.0", "1.5"}) {
    EXPECT_TRUE(mentions(refusal(hc, {std::string("sph.temperature_mode=") + amplitude}),
                         {"sph.temperature_mode", "must be > -1 and < 1"}));
    EXPECT_TRUE(mentions(refusal("polymer-diffusion", {std::string("sph.dumbbell_number_mode=") + amplitude}),
                         {"sph.dumbbell_number_mode", "must be > -1 and < 1"}));
  }
  EXPECT_TRUE(mentions(refusal(hc, {"sph.mode_number=0"}), {"sph.mode_number", "whole number from 1"}));
  EXPECT_TRUE(mentions(refusal(hc, {"sph.dumbbell_noise=\"off\""}), {"sph.dumbbell_noise", "\"none\""}));
  // 2500 particles: 50 a side, so at most 25 wavelengths across the box.
  EXPECT_TRUE(mentions(refusal(hc, {"sph.mode_number=26"}, true), {"sph.mode_number", "at most 25"}));
}

TEST(ThermalKeys, KeysThatDoNotApplyAreRefusedNamingTheCondition) {
  // On the isothermal sph-shear scene every thermal key is refused, naming sph.energy.
  for (const char* key : {"sph.heat_capacity_ratio=1.2", "sph.conductivity=1.0", "sph.polymer_diffusivity=0.1",
                          "sph.thermal_noise=true", "sph.temperature_mode=0.1", "sph.dumbbell_number_mode=0.1",
                          "sph.mode_number=2"}) {
    const std::string name = std::string(key).substr(0, std::string(key).find('='));
    EXPECT_TRUE(mentions(refusal("sph-shear", {key}), {"'" + name + "'", "applies only when", "sph.energy = \"ideal-gas\""}));
  }
  EXPECT_TRUE(mentions(refusal("heat-conduction", {"sph.molecules_per_particle=1e6"}),
                       {"'sph.molecules_per_particle'", "applies only when sph.thermal_noise = true"}));
  // The dumbbell number is Model B's: D_p and A_N need polymer.dumbbells = 1, and say so.
  for (const char* key : {"sph.polymer_diffusivity=0.1", "sph.dumbbell_number_mode=0.1"}) {
    EXPECT_TRUE(mentions(refusal("heat-conduction", {"polymer.dumbbells=4", key}),
                         {std::string(key).substr(0, std::string(key).find('=')), "polymer.dumbbells = 1"}));
  }
  // Not an sph scene, and sph between walls: no sph.energy.
  EXPECT_TRUE(mentions(refusal("equilibrium", {"sph.energy=\"ideal-gas\""}), {"'sph.energy'", "applies only when"}));
  EXPECT_TRUE(mentions(refusal("startup-couette-sph", {"sph.energy=\"ideal-gas\""}),
                       {"'sph.energy'", "applies only when", "startup-couette"}));
}

TEST(ThermalKeys, TheIdealGasNeedsTheSummedDensity) {
  EXPECT_TRUE(mentions(refusal("heat-conduction", {"sph.density=\"evolved\""}),
                       {"'sph.density' = \"evolved\"", "sph.density = \"summed\"", "Eq. 1", "energy"}));
  EXPECT_EQ(refusal("sph-shear", {"sph.density=\"evolved\""}), "");  // isothermal: either form
}

TEST(ThermalKeys, TimeStepRefusalNamesTheConductionAndDiffusionLimits) {
  const std::string message = refusal("heat-conduction", {"time.dt=0.01"}, true);
  EXPECT_TRUE(mentions(message, {"scene key 'time.dt'", "sound", "viscous", "conduction r_c^2 rho0 c_v/(32 kappa_T)",
                                 "diffusion r_c^2/(32 D_p)"}));
  EXPECT_FALSE(mentions(refusal("sph-shear", {"time.dt=0.01"}, true), {"conduction"}));  // isothermal: as before
}

// The keys reach the fluid: its parameters, through the groups of the built method.
TEST(ThermalKeys, TheKeysReachTheFluidAndItsGroups) {
  const auto conduction = find_method("sph").build(load_scene("heat-conduction"))->groups();
  const double c_v = 1386.0 / 0.11;  // C5 / (gamma - 1): C5 = 462 * 300 / 10^2 from the SI inputs
  EXPECT_DOUBLE_EQ(conduction.at("gamma"), 1.11);
  EXPECT_NEAR(conduction.at("c_v"), c_v, 1e-9 * c_v);
  EXPECT_NEAR(conduction.at("c_p"), 1.11 * c_v, 1e-9 * c_v);
  EXPECT_DOUBLE_EQ(conduction.at("kappa_T"), 354.27);
  EXPECT_DOUBLE_EQ(conduction.at("D_p"), 0.0);
  EXPECT_NEAR(conduction.at("thermal_diffusivity_cv"), 354.27 / c_v, 1e-12);
  EXPECT_NEAR(conduction.at("thermal_diffusivity_cp"), 354.27 / (1.11 * c_v), 1e-12);
  EXPECT_NEAR(conduction.at("mode_wavenumber"), 2.0 * M_PI, 1e-12);
  EXPECT_NEAR(conduction.at("entropy_mode_rate"), 1.0, 1e-5);  // the scene's design: e-folding in lambda_H
  EXPECT_NEAR(conduction.at("temperature_mode_rate_cv"), 1.11, 1e-5);
  EXPECT_DOUBLE_EQ(conduction.at("thermal_noise"), 0.0);

  const auto diffusion = find_method("sph").build(load_scene("polymer-diffusion", {"sph.mode_number=2"}))->groups();
  EXPECT_DOUBLE_EQ(diffusion.at("D_p"), 0.02533);
  EXPECT_NEAR(diffusion.at("dumbbell_number_mode_rate"), 4.0, 4e-4);  // D_p (4 pi)^2: the mode number counts
  EXPECT_DOUBLE_EQ(diffusion.at("entropy_mode_rate"), 0.0);

  const auto heating = find_method("sph").build(load_scene("viscous-heating"))->groups();
  EXPECT_NEAR(heating.at("Mach"), 0.5 / std::sqrt(1.11 * 25.0), 1e-6);  // the adiabatic sound speed
  EXPECT_DOUBLE_EQ(heating.at("kappa_T"), 0.0);
}

// The isothermal run keeps its observables and groups (users' scripts rely on them).
TEST(ThermalKeys, TheIsothermalRunIsUnchanged) {
  const auto method = find_method("sph").build(load_scene("sph-shear"));
  const std::vector<std::string> expected{"tau_xy", "n1", "eta_p", "psi1", "q2", "q2_ratio", "momentum_x",
                                          "momentum_y", "kinetic_energy", "peculiar_velocity_rms", "shear_rate_spread",
                                          "binned_energy_fraction", "box_mode_energy_fraction",
                                          "shear_wave_energy_fraction", "shear_wave_velocity_cos",
                                          "shear_wave_velocity_sin", "transverse_gradient_spread", "kappa_xx", "kappa_xy", "kappa_yx", "kappa_yy",
                                          "mean_gradient_growth_rate"};
  EXPECT_EQ(method->observable_names(), expected);
  const auto groups = method->groups();
  for (const char* name : {"gamma", "c_v", "kappa_T", "D_p", "entropy_mode_rate", "b"}) EXPECT_EQ(groups.count(name), 0u) << name;
  EXPECT_NEAR(groups.at("Mach"), 0.5 / std::sqrt(1386.0), 1e-6);
}

// FENE dumbbells run in the periodic box: the spring's default stepper (semi-implicit), the
// extensibility among the groups, and exact values only at rest (the FENE equilibrium).
TEST(ThermalKeys, FeneSpringsAreAllowedInThePeriodicBox) {
  const Scene sheared = load_scene("sph-shear", {"polymer.spring=fene", "polymer.fene_b=50"});
  EXPECT_EQ(sheared.integrator(), qflow::polymer::Integrator::semi_implicit);
  const auto shear = find_method("sph").build(sheared);
  EXPECT_DOUBLE_EQ(shear->groups().at("b"), 50.0);
  EXPECT_FALSE(shear->steady_reference(2).has_value());  // eta_p: no exact FENE value in shear
  const auto rest = find_method("sph").build(load_scene(
      "heat-conduction", {"polymer.spring=fene", "polymer.fene_b=50", "sph.dumbbell_noise=\"independent\""}));
  ASSERT_EQ(rest->observable_names()[3], "q2_ratio");
  EXPECT_DOUBLE_EQ(*rest->steady_reference(0), 0.0);  // tau_xy
  EXPECT_DOUBLE_EQ(*rest->steady_reference(3), 1.0);  // q2_ratio against D b / (b + D + 2)
  // The 2500 Q drawn from the FENE equilibrium at b = 5 (2D): Q^2 / b is Beta(1, b/2 + 1)
  // distributed, so <Q^2> = 2b/9 = 1.11 (Hookean: 2) with a relative spread sqrt(b/2 + 1) /
  // sqrt(b/2 + 3) = 0.80 per particle: q2_ratio = 1 within 4 standard errors of 0.80 / 50.
  const auto stiff = find_method("sph").build(load_scene(
      "heat-conduction", {"polymer.spring=fene", "polymer.fene_b=5", "sph.dumbbell_noise=\"independent\""}));
  std::vector<double> values;
  stiff->observe(values);
  EXPECT_NEAR(values[3], 1.0, 4.0 * 0.80 / 50.0);
  // Without Q noise every Q starts at 0 and stays there: so do the references.
  const auto still = find_method("sph").build(load_scene("heat-conduction"));
  EXPECT_DOUBLE_EQ(*still->steady_reference(3), 0.0);  // q2_ratio
  EXPECT_DOUBLE_EQ(*still->reference_at(2, 0.5), 0.0);  // q2
  // Between walls the references are Oldroyd-B: still Hookean only.
  EXPECT_TRUE(mentions(refusal("startup-couette-sph", {"polymer.spring=fene"}, true), {"polymer.spring", "between walls"}));
}

TEST_F(ThermalScenes, TheScenesAreListedAndShown) {
  const auto listed = qflow::testing::run_qflow("scenes", cwd_);
  ASSERT_EQ(listed.status, 0) << listed.output;
  for (const auto& scene : thermal_scenes) {
    EXPECT_NE(listed.output.find(scene + " "), std::string::npos) << listed.output;
    const auto shown = qflow::testing::run_qflow("show " + scene, cwd_);
    ASSERT_EQ(shown.status, 0) << shown.output;
    EXPECT_TRUE(mentions(shown.output, {"energy = \"ideal-gas\"", "density = \"summed\"", "heat_capacity_ratio = 1.11",
                                        "conductivity = ", "mode_number = 1"}));
    // What `show` prints is itself the scene.
    const Scene reread = parse_scene(shown.output, scene);
    EXPECT_EQ(reread.to_toml(), load_scene(scene).to_toml()) << scene;
  }
}

// A short run of each scene writes the thermal observables (finite window means) and groups.
TEST_F(ThermalScenes, EachSceneRunsAndReportsTheThermalObservables) {
  for (const auto& scene : thermal_scenes) {
    const auto outcome = qflow::testing::run_qflow(short_run(scene, 40) + "--out " + scene, cwd_);
    ASSERT_EQ(outcome.status, 0) << scene << ": " << outcome.output;
    const auto summary = nlohmann::json::parse(text_of(cwd_ / scene / "summary.json"));
    EXPECT_EQ(summary.at("status"), "ok") << scene;
    for (const auto& name : thermal_observables) {
      ASSERT_TRUE(summary.at("observables").contains(name)) << scene << ": " << name;
      EXPECT_TRUE(std::isfinite(summary.at("observables").at(name).at("mean").get<double>())) << scene << ": " << name;
    }
    for (const char* name : {"gamma", "c_v", "c_p", "kappa_T", "D_p", "thermal_diffusivity_cv", "thermal_diffusivity_cp",
                             "entropy_mode_rate", "temperature_mode_rate_cv", "dumbbell_number_mode_rate"})
      EXPECT_TRUE(summary.at("groups").contains(name)) << scene << ": " << name;
  }
}

// heating_rate is the change of internal_energy between consecutive observations over the time
// between them: with one observation every 10 steps from t = 0, its mean over the window of
// all of them telescopes to (E_end - E_start) / (t_end - t_start), up to the rounding of the
// energy differences (an ulp of E per observation, over the spacing).
TEST_F(ThermalScenes, TheHeatingRateTelescopesToTheEnergyChange) {
  const auto outcome = qflow::testing::run_qflow(short_run("viscous-heating", 40) + "--out heat", cwd_);
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  const auto summary = nlohmann::json::parse(text_of(cwd_ / "heat" / "summary.json"));
  const double mean = summary.at("observables").at("heating_rate").at("mean").get<double>();
  const qflow::compare::hdf5::File file((cwd_ / "heat" / "result.h5").string(), qflow::compare::hdf5::File::Mode::read);
  const auto series = file.root().open("series");
  const std::vector<double> time = series.read_doubles("time"), energy = series.read_doubles("internal_energy");
  ASSERT_EQ(time.size(), 5u);  // t = 0 and the 4 observations
  const double expected = (energy.back() - energy.front()) / (time.back() - time.front());
  const double rounding = 4.0 * std::numeric_limits<double>::epsilon() * std::abs(energy.front()) / (time[1] - time[0]);
  EXPECT_NEAR(mean, expected, rounding) << "E from " << energy.front() << " to " << energy.back();
  EXPECT_DOUBLE_EQ(series.read_doubles("heating_rate").front(), 0.0);  // the first observation has no predecessor
}

// A thermal run killed after a checkpoint and restarted reports the same observables, the
// heating rate included (its previous observation travels in the checkpoint).
TEST_F(ThermalScenes, AKilledThermalRunRestartsToTheSameObservables) {
  const std::string checkpointed = short_run("viscous-heating", 60) + "--set output.checkpoint_every=25 --out ";
  ASSERT_EQ(qflow::testing::run_qflow(checkpointed + "whole", cwd_).status, 0);
  ASSERT_EQ(qflow::testing::run_qflow(checkpointed + "killed", cwd_, "QFLOW_KILL_AFTER_CHECKPOINT=25").status, 128 + 9);
  ASSERT_EQ(qflow::testing::run_qflow("restart killed --quiet", cwd_).status, 0);
  const auto whole = nlohmann::json::parse(text_of(cwd_ / "whole" / "summary.json"));
  const auto continued = nlohmann::json::parse(text_of(cwd_ / "killed" / "summary.json"));
  for (const auto& name : thermal_observables) {
    EXPECT_EQ(whole.at("observables").at(name).dump(), continued.at("observables").at(name).dump()) << name;
  }
}
