// Scenes: every built-in parses; bad input is refused with a message naming the key, the
// value and what is allowed; --set overrides; `show` output reads back to the same scene.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "compare/scene.h"

using namespace qflow::compare;

namespace {

// The message of the SceneError that loading (name, overrides) throws, or "" if none.
std::string refusal(const std::string& scene, const std::vector<std::string>& overrides) {
  try {
    load_scene(scene, overrides);
  } catch (const SceneError& error) {
    return error.what();
  }
  return "";
}

std::string refusal_of_text(const std::string& text) {
  try {
    parse_scene(text, "inline");
  } catch (const SceneError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST(Scene, EveryBuiltinParsesAndShowsItself) {
  ASSERT_FALSE(builtin_scenes().empty());
  for (const auto& builtin : builtin_scenes()) {
    const Scene scene = load_scene(builtin.name);
    EXPECT_FALSE(builtin.summary.empty()) << builtin.name;
    // `qflow show` output is a complete scene: reading it back gives the same resolution.
    const Scene again = parse_scene(scene.to_toml(), builtin.name);
    EXPECT_EQ(again.to_toml(), scene.to_toml()) << builtin.name;
  }
}

TEST(Scene, SeedPaperGroupsFollowFromTheSIInputs) {
  // MODEL.md section 5: C2^2 = 2.20e-5, C3 = 4.142e-3, C4 = 188.5, C5 = 1386, C1 = 1/60.
  const Scene s = load_scene("homogeneous-shear");
  EXPECT_NEAR(s.reduced.c2 * s.reduced.c2, 2.20e-5, 0.01e-5);
  EXPECT_NEAR(s.reduced.c3, 4.142e-3, 0.001e-3);
  EXPECT_NEAR(s.reduced.c4, 188.5, 0.1);
  EXPECT_NEAR(s.reduced.c5, 1386.0, 0.5);
  EXPECT_NEAR(s.reduced.c1, 1.0 / 60.0, 1e-6);
  EXPECT_NEAR(s.reduced.c4, s.reduced.c3 / (s.reduced.c2 * s.reduced.c2), 1e-9 * s.reduced.c4);
}

TEST(Scene, OverridesTakeTomlValuesAndBareWords) {
  const Scene s = load_scene("homogeneous-shear", {"flow.shear_rate=0.5", "polymer.spring=fene",
                                                   "polymer.fene_b=20", "dimension=3"});
  EXPECT_DOUBLE_EQ(s.flow.shear_rate, 0.5);
  EXPECT_EQ(s.polymer.spring, qflow::polymer::SpringLaw::fene);
  EXPECT_DOUBLE_EQ(s.polymer.fene_b, 20.0);
  EXPECT_EQ(s.dimension, 3);
  EXPECT_EQ(s.integrator(), qflow::polymer::Integrator::semi_implicit);
}

TEST(Scene, CohenSpringTakesItsOwnExtensibilityKey) {
  const Scene s = load_scene("homogeneous-shear", {"polymer.spring=cohen", "polymer.cohen_b=20"});
  EXPECT_EQ(s.spring().law, qflow::polymer::SpringLaw::cohen);
  EXPECT_DOUBLE_EQ(s.spring().b, 20.0);
  EXPECT_EQ(s.integrator(), qflow::polymer::Integrator::semi_implicit);
  EXPECT_NE(s.to_toml().find("cohen_b = 20.0"), std::string::npos) << s.to_toml();
  const std::string fene_key = refusal("homogeneous-shear", {"polymer.spring=cohen", "polymer.fene_b=20"});
  EXPECT_NE(fene_key.find("polymer.fene_b"), std::string::npos) << fene_key;
  const std::string cohen_key = refusal("homogeneous-shear", {"polymer.spring=fene", "polymer.cohen_b=20"});
  EXPECT_NE(cohen_key.find("polymer.spring = \"cohen\""), std::string::npos) << cohen_key;
  const std::string exact = refusal("homogeneous-shear", {"polymer.spring=cohen", "polymer.integrator=exact"});
  EXPECT_NE(exact.find("polymer.integrator"), std::string::npos) << exact;
  EXPECT_NE(exact.find("Cohen SDE is not linear"), std::string::npos) << exact;
  EXPECT_NE(refusal("homogeneous-shear", {"polymer.spring=cohen", "polymer.cohen_b=0"}).find("polymer.cohen_b"),
            std::string::npos);
}

TEST(Scene, UnknownKeySuggestsTheNearestName) {
  const std::string message = refusal("homogeneous-shear", {"polymer.dumbels=10"});
  EXPECT_NE(message.find("polymer.dumbels"), std::string::npos) << message;
  EXPECT_NE(message.find("polymer.dumbbells"), std::string::npos) << message;
  EXPECT_NE(refusal("homogeneous-shear", {"flow.shear=1"}).find("flow.shear_rate"), std::string::npos);
}

TEST(Scene, WrongTypeNamesKeyValueAndWhatIsAllowed) {
  const std::string message = refusal("homogeneous-shear", {"time.dt=\"fast\""});
  EXPECT_NE(message.find("time.dt"), std::string::npos) << message;
  EXPECT_NE(message.find("fast"), std::string::npos) << message;
  EXPECT_NE(message.find("must be a number"), std::string::npos) << message;
}

TEST(Scene, OutOfRangeValuesAreRefused) {
  const std::string viscosity = refusal("homogeneous-shear", {"fluid.viscosity=-1e-3"});
  EXPECT_NE(viscosity.find("fluid.viscosity"), std::string::npos) << viscosity;
  EXPECT_NE(viscosity.find("> 0"), std::string::npos) << viscosity;
  const std::string zero = refusal("homogeneous-shear", {"polymer.dumbbells=0"});
  EXPECT_NE(zero.find("polymer.dumbbells"), std::string::npos) << zero;
  EXPECT_NE(zero.find("from 1"), std::string::npos) << zero;
  EXPECT_NE(refusal("homogeneous-shear", {"dimension=4"}).find("dimension"), std::string::npos);
  EXPECT_NE(refusal("homogeneous-shear", {"polymer.spring=rubber"}).find("\"hookean\", \"fene\""),
            std::string::npos);
}

TEST(Scene, KeysThatDoNotApplyAreRefused) {
  const std::string message = refusal("homogeneous-shear", {"polymer.fene_b=50"});
  EXPECT_NE(message.find("polymer.fene_b"), std::string::npos) << message;
  EXPECT_NE(message.find("polymer.spring = \"fene\""), std::string::npos) << message;
  EXPECT_NE(refusal("equilibrium", {"fluid.viscosity=1e-3"}).find("units = \"si\""), std::string::npos);
  EXPECT_NE(refusal("homogeneous-shear", {"polymer.spring=fene", "polymer.integrator=exact"})
                .find("polymer.integrator"),
            std::string::npos);
}

TEST(Scene, RelationsBetweenKeysAreChecked) {
  const std::string window = refusal("homogeneous-shear", {"time.steps=100"});
  EXPECT_NE(window.find("statistics.discard"), std::string::npos) << window;
  const std::string gradient =
      refusal("equilibrium", {"flow.type=gradient", "flow.velocity_gradient=[0.0, 1.0, 0.0]"});
  EXPECT_NE(gradient.find("flow.velocity_gradient"), std::string::npos) << gradient;
}

// sph.pressure = "relative" (particles/fluid.h PressureForm): it needs the summed density and
// the isothermal model, its background applies only to it and lies in [-1, 1] of C5 rho0.
TEST(Scene, TheRelativePressureIsRefusedWhereItDoesNotApply) {
  const std::string relative = "sph.pressure=\"relative\"";
  EXPECT_NE(refusal("sph-shear", {relative}).find("needs sph.density = \"summed\""), std::string::npos);
  EXPECT_NE(refusal("sph-shear", {relative, "sph.density=\"summed\"", "sph.energy=\"ideal-gas\""})
                .find("scene key 'sph.pressure'"),
            std::string::npos);
  EXPECT_NE(refusal("sph-shear", {"sph.background_pressure=0.1"}).find("applies only when"), std::string::npos);
  EXPECT_NE(refusal("sph-shear", {relative, "sph.density=\"summed\"", "sph.background_pressure=1.5"})
                .find("sph.background_pressure"),
            std::string::npos);
  EXPECT_EQ(refusal("sph-shear", {relative, "sph.density=\"summed\"", "sph.background_pressure=0.1"}), "");
  EXPECT_EQ(refusal("sph-shear", {relative, "sph.density=\"summed\"", "sph.background_pressure=-0.05"}), "");
  EXPECT_EQ(load_scene("sph-shear-reproduced").sph.pressure, SphPressure::relative);
}

// A key of the scene file that an override switches off (a method dropped from
// compare.methods) is left out, not refused; one that does not apply in the file itself, or
// one the override gives, still is.
TEST(Scene, AnOverrideSwitchesOffTheFilesKeysWithoutARefusal) {
  const std::string file = "method = \"sph\"\n[compare]\nmethods = [\"sph\", \"ensemble\"]\n[sph]\nparticles = 900\n";
  EXPECT_EQ(parse_scene(file, "f", {"compare.methods=[\"ensemble\"]", "method=\"ensemble\""}).to_toml().find("[sph]"),
            std::string::npos);
  EXPECT_EQ(parse_scene(file, "f", {}).sph.particles, 900u);
  try {
    parse_scene(file, "f", {"compare.methods=[\"ensemble\"]", "method=\"ensemble\"", "sph.cutoff=0.1"});
    ADD_FAILURE() << "a switched-off key given by --set was accepted";
  } catch (const SceneError& error) {
    EXPECT_NE(std::string(error.what()).find("'sph.cutoff' applies only when"), std::string::npos) << error.what();
  }
  const std::string wrong = "method = \"ensemble\"\n[sph]\nparticles = 900\n";
  EXPECT_THROW(parse_scene(wrong, "w", {"seed=3"}), SceneError);
}

// sph.artificial_stress (particles/fluid/pair_terms.h): epsilon >= 0, for the isothermal sph
// model only (the thermal model's energy balance has no heat for its work).
TEST(Scene, TheArtificialStressIsRefusedWhereItDoesNotApply) {
  EXPECT_EQ(refusal("sph-shear", {"sph.artificial_stress=0.3"}), "");
  EXPECT_EQ(load_scene("sph-shear").sph.artificial_stress, 0.0);
  EXPECT_NE(refusal("sph-shear", {"sph.artificial_stress=-0.3"}).find("sph.artificial_stress"), std::string::npos);
  const std::string thermal = refusal("viscous-heating", {"sph.artificial_stress=0.3"});
  EXPECT_NE(thermal.find("applies only when sph.energy = \"isothermal\""), std::string::npos) << thermal;
  EXPECT_NE(refusal("equilibrium", {"sph.artificial_stress=0.3"}).find("applies only when"), std::string::npos);
}

TEST(Scene, MalformedTomlMissingFileAndUnknownBuiltin) {
  const std::string malformed = refusal_of_text("method = \"ensemble\"\n[polymer\n");
  EXPECT_NE(malformed.find("malformed TOML"), std::string::npos) << malformed;
  EXPECT_NE(malformed.find("line 2"), std::string::npos) << malformed;
  EXPECT_NE(refusal("/nonexistent/scene.toml", {}).find("does not exist"), std::string::npos);
  const std::string unknown = refusal("no-such-scene", {});
  EXPECT_NE(unknown.find("homogeneous-shear"), std::string::npos) << unknown;  // lists the built-ins
}

TEST(Scene, EditDistance) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
}

TEST(Scene, AnEmptySceneFileIsRefused) {
  const std::string path = "/tmp/qflow-test-empty-" + std::to_string(::getpid()) + ".toml";
  for (const char* text : {"", "# only a comment\n\n"}) {
    std::ofstream(path) << text;
    EXPECT_NE(refusal(path, {}).find("sets no key"), std::string::npos) << text;
  }
  std::ofstream(path) << "method = \"ensemble\"\n";
  EXPECT_EQ(refusal(path, {}), "");
  std::remove(path.c_str());
}

TEST(Scene, DumbbellsDefaultToTheMethodsOwn) {
  // The seed paper's SPH model carries one Q per particle; the ensemble 10,000 dumbbells.
  EXPECT_EQ(parse_scene("method = \"sph\"", "inline").polymer.dumbbells, 1u);
  EXPECT_EQ(parse_scene("method = \"ensemble\"", "inline").polymer.dumbbells, 10000u);
  EXPECT_EQ(parse_scene("method = \"sph\"\n[polymer]\ndumbbells = 8", "inline").polymer.dumbbells, 8u);
  // A comparison's variants each get their method's default.
  EXPECT_EQ(parse_scene("method = \"ensemble\"", "inline", {"method=\"sph\""}).polymer.dumbbells, 1u);
}

TEST(Scene, ASuiteTakesOnlyItsCasesAndShowsOnlyThem) {
  EXPECT_NE(refusal("default", {"time.steps=5"}).find("a suite (compare.cases) takes only"), std::string::npos);
  EXPECT_NE(refusal_of_text("seed = 3\n[compare]\ncases = [\"homogeneous-shear\"]").find("'seed'"), std::string::npos);
  const std::string shown = load_scene("default").to_toml();
  EXPECT_NE(shown.find("cases = "), std::string::npos);
  for (const char* physics : {"[polymer]", "[time]", "seed =", "method ="}) EXPECT_EQ(shown.find(physics), std::string::npos) << physics;
  EXPECT_EQ(parse_scene(shown, "default").compare.cases, load_scene("default").compare.cases);  // reads back
}
