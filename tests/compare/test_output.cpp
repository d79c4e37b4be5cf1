// A run writes result.h5 and summary.json with what DESIGN.md promises scripts.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "compare/runner.h"
#include "compare/scene.h"
#include "support/fresh_directory.h"

using namespace qflow::compare;
namespace fs = std::filesystem;

namespace {

using qflow::testing::fresh_directory;

hsize_t dataset_length(hid_t file, const char* path) {
  const hid_t set = H5Dopen2(file, path, H5P_DEFAULT);
  if (set < 0) return 0;
  const hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(set);
  return dims[0];
}

}  // namespace

TEST(Output, SummaryJsonHoldsTheContractFields) {
  const fs::path dir = fresh_directory("summary");
  const Scene scene = load_scene("homogeneous-shear", {"polymer.dumbbells=2000", "time.steps=1000"});
  const RunRecord record = run_scene(scene, {dir, 1, true});
  ASSERT_EQ(record.status, "ok");

  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"qflow_version", "method", "scene", "status", "cost", "observables", "groups"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["method"], "ensemble");
  EXPECT_EQ(j["status"], "ok");
  for (const char* key : {"wall_s", "cpu_s", "steps", "threads", "ranks", "peak_rss_mb"}) EXPECT_TRUE(j["cost"].contains(key)) << key;
  EXPECT_EQ(j["cost"]["steps"], 1000);
  EXPECT_EQ(j["cost"]["ranks"], 1);  // a single process
  for (const char* name : {"eta_p", "psi1", "tau_xy", "n1", "q2", "q2_ratio"}) {
    ASSERT_TRUE(j["observables"].contains(name)) << name;
    for (const char* field : {"mean", "stderr", "reference"}) EXPECT_TRUE(j["observables"][name].contains(field));
  }
  EXPECT_NEAR(j["observables"]["eta_p"]["reference"].get<double>(), scene.reduced.c3, 1e-12);
  // The error measures: bias = mean - exact, rms_error = sqrt(bias^2 + stderr^2).
  const auto& eta = j["observables"]["eta_p"];
  const double bias = eta["mean"].get<double>() - eta["reference"].get<double>();
  EXPECT_EQ(eta["bias"].get<double>(), bias);
  EXPECT_EQ(eta["rms_error"].get<double>(), std::hypot(bias, eta["stderr"].get<double>()));
  EXPECT_EQ(j["groups"]["Wi"], 1.0);
  EXPECT_EQ(j["scene"]["polymer"]["dumbbells"], 2000);
  EXPECT_FALSE(fs::exists(dir / "summary.json.partial"));
  fs::remove_all(dir);
}

// reference_window: the exact start-up averaged over the window's samples. The ensemble starts
// from equilibrium dumbbells at Wi = 1: eta_p(t) = C3 (1 - e^-t), psi_1(t) = 2 C3 [1 - (1 + t)
// e^-t] (MODEL.md section 6), here sampled every 0.02 lambda_H over 1 < t <= 4, where they
// are still 12% and 33% below their steady values on average. The report judges by it.
TEST(Output, ReferenceWindowIsTheExactStartupAveragedOverTheWindow) {
  const fs::path dir = fresh_directory("window-reference");
  const Scene scene = load_scene("homogeneous-shear", {"polymer.dumbbells=2000", "time.steps=200",
                                                       "statistics.discard=1.0", "statistics.blocks=5"});
  const RunRecord record = run_scene(scene, {dir, 1, true});
  ASSERT_EQ(record.status, "ok");
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  double eta = 0.0, psi = 0.0;
  int samples = 0;
  for (int n = 51; n <= 200; ++n, ++samples) {  // t = 0.02 n > 1
    const double t = 0.02 * n;
    eta += scene.reduced.c3 * (1.0 - std::exp(-t));
    psi += 2.0 * scene.reduced.c3 * (1.0 - (1.0 + t) * std::exp(-t));
  }
  EXPECT_NEAR(j["observables"]["eta_p"]["reference_window"].get<double>(), eta / samples, 1e-12);
  EXPECT_NEAR(j["observables"]["psi1"]["reference_window"].get<double>(), psi / samples, 1e-12);
  EXPECT_NEAR(j["observables"]["psi1"]["reference"].get<double>(), 2.0 * scene.reduced.c3, 1e-12);  // steady
  EXPECT_LT(psi / samples, 0.8 * 2.0 * scene.reduced.c3);
  fs::remove_all(dir);
}

TEST(Output, ResultFileHasSeriesStateAndTheSceneAttribute) {
  const fs::path dir = fresh_directory("h5");
  const Scene scene = load_scene("homogeneous-shear", {"polymer.dumbbells=1000", "time.steps=1000",
                                                       "output.series_every=100"});
  run_scene(scene, {dir, 1, true});
  const hid_t file = H5Fopen((dir / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(dataset_length(file, "/series/time"), 11u);  // t = 0 and every 100 steps
  EXPECT_EQ(dataset_length(file, "/series/tau_xy"), 11u);
  EXPECT_EQ(dataset_length(file, "/series/tau_xy_reference"), 11u);
  EXPECT_EQ(dataset_length(file, "/state/q"), 1000u);
  EXPECT_GT(H5Aexists(file, "scene"), 0);
  H5Fclose(file);
  fs::remove_all(dir);
}

TEST(Output, UnstableRunIsRecordedAsSuch) {
  const fs::path dir = fresh_directory("unstable");
  const Scene scene = load_scene("fene-shear", {"polymer.integrator=euler", "flow.shear_rate=50",
                                                "polymer.dumbbells=2000"});
  const RunRecord record = run_scene(scene, {dir, 1, true});
  EXPECT_EQ(record.status, "unstable");
  ASSERT_TRUE(record.failure_reason.has_value());
  EXPECT_NE(record.failure_reason->find("FENE extension"), std::string::npos);
  ASSERT_TRUE(record.failure_time.has_value());
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "unstable");
  EXPECT_TRUE(j["failure"].contains("reason"));
  EXPECT_TRUE(j["failure"].contains("time"));
  fs::remove_all(dir);
}
