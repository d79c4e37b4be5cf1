// "Adding a method" (docs/DESIGN.md, the contributor's guide) done as a test: a method defined
// here, outside compare/, with its adapter of compare/method.h and its registry entry
// (register_method), run by the runner (qflow run: summary.json with its reference) and by the
// comparison beside the ensemble (qflow compare: records, summaries, comparison.json, report).
//
// The method: one dumbbell moment relaxing at rest, A = <Q_x Q_x> in kT/H of Hookean
// dumbbells started from A(0) = 2 (MODEL.md section 6 with kappa = 0):
//     dA/dt = -(A - 1),   A(t) = 1 + e^-t   (t in lambda_H),
// advanced by the exact update A <- 1 + (A - 1) e^-dt, so that its only error is rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "compare/comparison.h"
#include "compare/method.h"
#include "compare/runner.h"
#include "support/fresh_directory.h"

namespace qflow::compare {
namespace {

constexpr const char* kName = "moment-relaxation";

// A(t) = 1 + e^-t: the exact solution, the method's reference along the run.
double relaxing_moment(double t) { return 1.0 + std::exp(-t); }

class MomentRelaxation final : public Method {
 public:
  explicit MomentRelaxation(const Scene& scene) : dt_(scene.time.dt), dimension_(scene.dimension) {
    if (scene.flow.type != FlowType::rest) {
      throw SceneError("scene key 'flow.type': the moment-relaxation method relaxes at rest; set flow.type = \"rest\"");
    }
  }

  void step() override {
    moment_ = 1.0 + (moment_ - 1.0) * std::exp(-dt_);
    ++steps_;
  }
  std::uint64_t steps_taken() const override { return steps_; }
  double time() const override { return static_cast<double>(steps_) * dt_; }
  const std::vector<std::string>& observable_names() const override { return names_; }
  void observe(std::vector<double>& values) const override { values = {moment_}; }
  std::optional<double> steady_reference(std::size_t) const override { return 1.0; }
  std::optional<double> reference_at(std::size_t, double t) const override { return relaxing_moment(t); }
  std::optional<std::string> instability() const override {
    if (!std::isfinite(moment_)) return std::string("non-finite moment");
    return std::nullopt;
  }
  bool noise_free() const override { return true; }
  std::map<std::string, double> groups() const override {
    return {{"Wi", 0.0}, {"dimension", static_cast<double>(dimension_)}};
  }
  void write_state(const hdf5::Group& group) const override {
    group.write("A", std::vector<double>{moment_});
    group.attribute("step", static_cast<std::int64_t>(steps_));
    group.attribute("time", time());
  }

 private:
  double dt_;
  int dimension_;
  double moment_ = relaxing_moment(0.0);
  std::uint64_t steps_ = 0;
  std::vector<std::string> names_ = {"A"};
};

// The registry entry, added once for the test program (every test below needs it).
void register_moment_relaxation() {
  static const bool registered = [] {
    register_method({kName, "one dumbbell moment relaxing at rest, A(t) = 1 + e^-t (a test's method)", true, 1,
                     on_one_rank(kName, "a test's method does not split over ranks",
                                 [](const Scene& scene) { return std::make_unique<MomentRelaxation>(scene); }),
                     [](const Scene&) { return 1.0; }});
    return true;
  }();
  (void)registered;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The equilibrium scene (rest) for 10 lambda_H, its window t in (5, 10].
const std::vector<std::string> kShortRun = {"time.dt=0.05", "time.steps=200", "statistics.discard=5"};

// The window mean of A over the samples t_j = j dt, j = 101..200, exactly: the mean of
// 1 + e^-t_j, a geometric sum.
double window_mean_of_the_exact_moment() {
  double sum = 0.0;
  for (int j = 101; j <= 200; ++j) sum += relaxing_moment(0.05 * j);
  return sum / 100.0;
}

TEST(MethodExercise, TheRegistryRefusesASecondMethodOfTheSameName) {
  register_moment_relaxation();
  MethodInfo again = find_method(kName);
  try {
    register_method(again);
    FAIL() << "a second '" << kName << "' was registered";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(std::string("'") + kName + "' is registered already"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(register_method(find_method("ensemble")), std::invalid_argument);
  EXPECT_THROW(register_method({"nameless-build", "", true, 1, {}, [](const Scene&) { return 1.0; }}),
               std::invalid_argument);
}

TEST(MethodExercise, ARegisteredMethodIsAChoiceOfTheSceneAndKeepsItsOwnRefusals) {
  register_moment_relaxation();
  const Scene scene = load_scene("equilibrium", {std::string("method=\"") + kName + "\""});
  EXPECT_EQ(scene.method, kName);
  EXPECT_EQ(load_scene("equilibrium", {std::string("compare.methods=[\"ensemble\", \"") + kName + "\"]"})
                .compare.methods.back(),
            kName);
  try {
    load_scene("equilibrium", {"method=\"no-such-method\""});
    FAIL() << "an unknown method was accepted";
  } catch (const SceneError& error) {
    EXPECT_NE(std::string(error.what()).find(kName), std::string::npos) << "the choices name it: " << error.what();
  }
  const Scene sheared = load_scene("homogeneous-shear", {std::string("method=\"") + kName + "\""});
  EXPECT_THROW(find_method(kName).build(sheared), SceneError);
}

TEST(MethodExercise, QflowRunWritesItsSummaryWithTheExactReference) {
  register_moment_relaxation();
  std::vector<std::string> overrides = kShortRun;
  overrides.push_back(std::string("method=\"") + kName + "\"");
  const auto directory = qflow::testing::fresh_directory("method-exercise-run");
  const RunRecord record = run_scene(load_scene("equilibrium", overrides), {directory, 1, true});
  ASSERT_EQ(record.status, "ok");
  const ObservableResult* a = record.observable("A");
  ASSERT_NE(a, nullptr);
  // Exact update: the window mean is the exact one to rounding (200 steps of a few ulp each).
  EXPECT_NEAR(a->mean, window_mean_of_the_exact_moment(), 1e-12);
  EXPECT_EQ(a->standard_error, 0.0) << "noise-free: no statistical error";
  EXPECT_EQ(a->reference, 1.0);
  ASSERT_TRUE(a->window_reference.has_value());
  EXPECT_NEAR(*a->window_reference, window_mean_of_the_exact_moment(), 1e-14);
  // The series carries the exact curve at its times.
  ASSERT_EQ(record.series.size(), 1u);
  const Series& series = record.series.front();
  ASSERT_EQ(series.time.size(), series.reference.size());
  for (std::size_t k = 0; k < series.time.size(); ++k) {
    EXPECT_NEAR(series.reference[k], relaxing_moment(series.time[k]), 1e-15);
    EXPECT_NEAR(series.value[k], series.reference[k], 1e-12) << "t = " << series.time[k];
  }

  const nlohmann::json summary = read_json(directory / "summary.json");
  EXPECT_EQ(summary["method"], kName);
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["scene"]["method"], kName);
  const nlohmann::json& entry = summary["observables"]["A"];
  EXPECT_EQ(entry["reference"].get<double>(), 1.0);
  EXPECT_NEAR(entry["reference_window"].get<double>(), window_mean_of_the_exact_moment(), 1e-14);
  EXPECT_EQ(entry["mean"].get<double>(), a->mean);
  EXPECT_EQ(summary["groups"]["Wi"].get<double>(), 0.0);
  EXPECT_TRUE(std::filesystem::exists(directory / "result.h5"));
  std::filesystem::remove_all(directory);
}

TEST(MethodExercise, QflowCompareRunsItBesideTheEnsembleAndReportsIt) {
  register_moment_relaxation();
  std::vector<std::string> overrides = kShortRun;
  overrides.insert(overrides.end(), {std::string("compare.methods=[\"ensemble\", \"") + kName + "\"]",
                                     "polymer.dumbbells=1000"});
  const auto directory = qflow::testing::fresh_directory("method-exercise-compare");
  ComparisonOptions options;
  options.directory = directory;
  options.threads = 1;
  options.quiet = true;
  options.jobs = 1;  // in this process: no worker
  const Comparison comparison = run_comparison("equilibrium", overrides, options);

  ASSERT_EQ(comparison.runs.size(), 2u);
  const RunRecord& ensemble = comparison.runs[0];
  const RunRecord& relaxation = comparison.runs[1];
  EXPECT_EQ(ensemble.method, "ensemble");
  EXPECT_EQ(ensemble.status, "ok");
  EXPECT_EQ(relaxation.method, kName);
  ASSERT_EQ(relaxation.status, "ok");
  ASSERT_NE(relaxation.observable("A"), nullptr);
  EXPECT_NEAR(relaxation.observable("A")->mean, window_mean_of_the_exact_moment(), 1e-12);
  // No ladder of its own (comparison.cpp resolution_ladder): one run, in a folder named after it.
  EXPECT_EQ(relaxation.label, kName);
  const nlohmann::json summary = read_json(directory / kName / "summary.json");
  EXPECT_EQ(summary["method"], kName);
  EXPECT_NEAR(summary["observables"]["A"]["reference_window"].get<double>(), window_mean_of_the_exact_moment(), 1e-14);

  const nlohmann::json all = read_json(directory / "comparison.json");
  ASSERT_EQ(all["runs"].size(), 2u);
  EXPECT_EQ(all["runs"][1]["method"], kName);
  // The report judges it against its reference, and draws its series against the exact curve.
  const std::string report = read_text(directory / "report.html");
  const std::string name(kName);
  EXPECT_NE(report.find(name + ": 1 of 1 observable within"), std::string::npos) << "its row in the summary";
  EXPECT_NE(report.find(name + ": measured series (points) and exact curve (line)"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(directory / "charts" / "startup_run1.svg"));
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace qflow::compare
