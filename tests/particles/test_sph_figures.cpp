// The seed paper's Figs. 2-7 drawn from an sph comparison: a small sweep of the sph-shear scene
// (400 particles, r_c = 0.2: 50 neighbours; three of the paper's shear rates, 4 lambda_H each,
// Q of every particle recorded at the six times of Fig. 7) run by `qflow compare`, and the
// charts, data and sentences of its report; the scatter in result.h5 and through a checkpoint;
// bad scatter times refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compare/hdf5.h"
#include "particles_support.h"
#include "support/qflow_command.h"

namespace fs = std::filesystem;
using qflow::compare::hdf5::File;

namespace {

using qflow::particles::testing::small_sheared_run;
using qflow::testing::Outcome;
using qflow::testing::run_qflow;

std::string text_of(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The blocks of a gnuplot data file the report writes: each its comment and its rows of numbers.
struct DataBlock {
  std::string comment;
  std::vector<std::vector<double>> rows;
};
std::vector<DataBlock> data_blocks(const fs::path& path) {
  std::vector<DataBlock> blocks;
  std::istringstream in(text_of(path));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# ", 0) == 0) {
      blocks.push_back({line.substr(2), {}});
    } else if (!line.empty() && !blocks.empty()) {
      std::istringstream numbers(line);
      std::vector<double> row;
      for (std::string word; numbers >> word;) row.push_back(std::strtod(word.c_str(), nullptr));
      blocks.back().rows.push_back(row);
    }
  }
  return blocks;
}

bool all_finite(const DataBlock& block) {
  for (const auto& row : block.rows)
    for (double x : row)
      if (!std::isfinite(x)) return false;
  return !block.rows.empty();
}

const std::string small_sweep =
    "sph-shear --set sph.particles=400 --set sph.cutoff=0.2 --set time.dt=1.0e-3 --set time.steps=4000 "
    "--set statistics.discard=1.0 --set statistics.blocks=5 --set statistics.sample_every=10 "
    "--set output.series_every=20 --set compare.sph.particles=[400] "
    "--set 'compare.shear_rates=[0.15625, 1.25, 10.0]' "
    "--set 'sph.scatter_times=[0.1, 0.3, 0.6, 1.0, 2.0, 4.0]' --quiet";

class SphFigures : public ::testing::Test {
 protected:
  // The sweep runs once for every test of the suite.
  static void SetUpTestSuite() {
    cwd_ = new fs::path(fs::temp_directory_path() / ("qflow-sph-figures-" + std::to_string(::getpid())));
    fs::remove_all(*cwd_);
    fs::create_directories(*cwd_);
    status_ = run_qflow("compare " + small_sweep + " --jobs 1 --out sweep", *cwd_).status;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*cwd_);
    delete cwd_;
  }
  void SetUp() override { ASSERT_EQ(status_, 0) << "qflow compare of the small sph sweep failed"; }
  static fs::path charts() { return *cwd_ / "sweep" / "charts"; }
  static fs::path* cwd_;
  static int status_;
};
fs::path* SphFigures::cwd_ = nullptr;
int SphFigures::status_ = -1;

// Figs. 2-5: one chart each, drawn (SVG), with the three measured points and the three exact
// values of every panel, all finite.
TEST_F(SphFigures, SteadyShearFiguresHaveFinitePointsAndExactLines) {
  const std::vector<std::pair<std::string, std::size_t>> figures = {
      {"fig2_tau_xy", 1}, {"fig3_normal_stress", 1}, {"fig4_eta_p_psi1", 2}, {"fig5_q2", 1}};
  for (const auto& [name, panels] : figures) {
    ASSERT_TRUE(fs::exists(charts() / (name + ".svg"))) << name;
    const auto blocks = data_blocks(charts() / (name + ".dat"));
    ASSERT_EQ(blocks.size(), 2 * panels) << name;  // measured and exact, per panel
    for (const auto& block : blocks) {
      EXPECT_EQ(block.rows.size(), 3u) << name << ": " << block.comment;
      EXPECT_TRUE(all_finite(block)) << name << ": " << block.comment;
    }
    EXPECT_NE(blocks[1].comment.find("reference"), std::string::npos) << name;
    EXPECT_NE(text_of(charts() / (name + ".gp")).find("title 'exact'"), std::string::npos) << name;
  }
  // The exact Hookean lines (MODEL.md section 6, 2D): q2_ratio = 1 + Wi^2.
  const auto q2 = data_blocks(charts() / "fig5_q2.dat");
  for (const auto& row : q2[1].rows) EXPECT_NEAR(row[1], 1.0 + row[0] * row[0], 1e-8 * row[1]);
}

// Fig. 6: the start-up of q2_ratio at shear rate 0.15625, every series point with its exact
// curve 1 + Wi^2 (1 - (1 + t) e^-t).
TEST_F(SphFigures, StartupFigureAtTheSeedPaperRate) {
  ASSERT_TRUE(fs::exists(charts() / "fig6_startup_q2.svg"));
  const auto blocks = data_blocks(charts() / "fig6_startup_q2.dat");
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_NE(blocks[0].comment.find("rate0.15625"), std::string::npos) << blocks[0].comment;
  EXPECT_EQ(blocks[0].rows.size(), 4000u / 20u + 1u);  // t = 0 and every series_every
  EXPECT_TRUE(all_finite(blocks[0]));
  const double wi = 0.15625;
  for (const auto& row : blocks[0].rows)
    EXPECT_NEAR(row[2], 1.0 + wi * wi * (1.0 - (1.0 + row[0]) * std::exp(-row[0])), 1e-8);
}

// Fig. 7: for each run, six panels of 400 particles and their exact contours; result.h5 holds
// the same points, 6 x 400 per component, at the requested times.
TEST_F(SphFigures, ScatterFigureAndItsDataShape) {
  for (int run = 0; run < 3; ++run) {
    const std::string name = "fig7_q_scatter_run" + std::to_string(run);
    ASSERT_TRUE(fs::exists(charts() / (name + ".svg"))) << name;
    const auto blocks = data_blocks(charts() / (name + ".dat"));
    ASSERT_EQ(blocks.size(), 12u) << name;
    for (std::size_t k = 0; k < blocks.size(); k += 2) {
      EXPECT_EQ(blocks[k].rows.size(), 400u) << blocks[k].comment;
      EXPECT_TRUE(all_finite(blocks[k])) << blocks[k].comment;
      EXPECT_NE(blocks[k + 1].comment.find("exact 2-sigma contour"), std::string::npos);
      EXPECT_TRUE(all_finite(blocks[k + 1])) << blocks[k + 1].comment;
    }
  }
  const File file((*cwd_ / "sweep" / "sph-rate10-particles400" / "result.h5").string(), File::Mode::read);
  const auto scatter = file.root().open("state").open("q_scatter");
  const std::vector<double> time = scatter.read_doubles("time");
  ASSERT_EQ(time.size(), 6u);
  const double expected[] = {0.1, 0.3, 0.6, 1.0, 2.0, 4.0};
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(time[k], expected[k], 0.5e-3) << k;
  EXPECT_EQ(scatter.read_doubles("q_x").size(), 6u * 400u);
  EXPECT_EQ(scatter.read_doubles("q_y").size(), 6u * 400u);
  // The last row is the final Q of every particle (dumbbell 0, components x and y).
  const std::vector<double> q = file.root().open("state").read_doubles("q"), qx = scatter.read_doubles("q_x");
  for (std::size_t i = 0; i < 400; ++i) ASSERT_EQ(qx[5 * 400 + i], q[2 * i]) << i;
}

// Every figure's caption ends with its sentence from the numbers.
TEST_F(SphFigures, EachFigureHasItsSentence) {
  const std::string html = text_of(*cwd_ / "sweep" / "report.html");
  for (int figure = 2; figure <= 7; ++figure)
    EXPECT_NE(html.find("Fig. " + std::to_string(figure) + " of the seed paper"), std::string::npos) << figure;
  // The sweep's windows (3 lambda_H) span fewer than 50 correlation times of the stresses, so the
  // figures say their values are not judged rather than judging them by unreliable errors.
  EXPECT_NE(html.find("tau_xy: sph: 3 shear rates not judged, their windows shorter than 50 correlation times"),
            std::string::npos);
  EXPECT_NE(html.find("the measured q2_ratio lies on average "), std::string::npos);
  EXPECT_NE(html.find("t = 4: &lt;Q_x^2&gt; "), std::string::npos);
}

class SphScatterRun : public qflow::testing::WorkingFolderTest {};

// A run killed after its checkpoint at t = 0.2 and restarted has the scatter of t = 0.1 (from
// the checkpoint) and of t = 0.3 (after it) bit for bit as the uninterrupted run.
TEST_F(SphScatterRun, ScattersSurviveACheckpointRestart) {
  const std::string run =
      small_sheared_run + "--set 'sph.scatter_times=[0.1, 0.3]' --set output.checkpoint_every=100 --out ";
  ASSERT_EQ(run_qflow(run + "whole", cwd_).status, 0);
  ASSERT_EQ(run_qflow(run + "killed", cwd_, "QFLOW_KILL_AFTER_CHECKPOINT=200").status, 128 + 9);
  ASSERT_EQ(run_qflow("restart killed --quiet", cwd_).status, 0);
  for (const char* name : {"time", "q_x", "q_y"}) {
    const File whole((cwd_ / "whole" / "result.h5").string(), File::Mode::read);
    const File killed((cwd_ / "killed" / "result.h5").string(), File::Mode::read);
    const auto a = whole.root().open("state").open("q_scatter").read_doubles(name);
    const auto b = killed.root().open("state").open("q_scatter").read_doubles(name);
    ASSERT_EQ(a.size(), b.size()) << name;
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << name;
  }
}

// Scatter times beyond the run, out of order or between walls are refused before the run (exit 2),
// naming the key.
TEST_F(SphScatterRun, BadScatterTimesAreRefused) {
  const Outcome late = run_qflow(small_sheared_run + "--set 'sph.scatter_times=[0.1, 0.5]' --out late", cwd_);
  EXPECT_EQ(late.status, 2);
  EXPECT_NE(late.output.find("sph.scatter_times"), std::string::npos) << late.output;
  EXPECT_NE(late.output.find("the run ends at t"), std::string::npos) << late.output;
  const Outcome unordered =
      run_qflow(small_sheared_run + "--set 'sph.scatter_times=[0.3, 0.1]' --out unordered", cwd_);
  EXPECT_EQ(unordered.status, 2);
  EXPECT_NE(unordered.output.find("must increase"), std::string::npos) << unordered.output;
  EXPECT_FALSE(fs::exists(cwd_ / "late"));
  // Between walls there is no scatter to record.
  const Outcome walls = run_qflow("run startup-couette-sph --set 'sph.scatter_times=[0.1]' --quiet --out walls", cwd_);
  EXPECT_EQ(walls.status, 2);
  EXPECT_NE(walls.output.find("not between walls"), std::string::npos) << walls.output;
}

}  // namespace
