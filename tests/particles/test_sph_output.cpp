// What the `sph` method leaves in a run folder: an exact checkpoint (a run killed by SIGKILL
// and restarted ends bit for bit where the uninterrupted run ends), snapshots with the XDMF
// file ParaView opens, and the window-averaged velocity profile with its exact line. A small
// box of the sph-shear scene (400 particles, r_c = 0.2: 50 neighbours) keeps it to seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

// The exit status of `qflow arguments` in cwd (128 + S for a death by signal S).
int run_qflow(const std::string& arguments, const fs::path& cwd, const std::string& environment = "") {
  return qflow::testing::run_qflow(arguments, cwd, environment).status;
}

class SphRunFolder : public qflow::testing::WorkingFolderTest {};

std::vector<double> state_array(const fs::path& result, const std::string& name) {
  const File file(result.string(), File::Mode::read);
  return file.root().open("state").read_doubles(name);
}

std::string text_of(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

// Checkpoints every 100 steps; the run is killed right after the one of step 200 and
// restarted. Positions, velocities, densities, Q, the profile, the spectrum of v' and every observable's mean
// and standard error come out bit for bit as in the run that was never interrupted.
TEST_F(SphRunFolder, KilledRunRestartsFromItsCheckpointBitForBit) {
  const std::string checkpointed = small_sheared_run + "--set output.checkpoint_every=100 --out ";
  ASSERT_EQ(run_qflow(checkpointed + "whole", cwd_), 0);
  ASSERT_EQ(run_qflow(checkpointed + "killed", cwd_, "QFLOW_KILL_AFTER_CHECKPOINT=200"), 128 + 9)
      << "the run should have died of SIGKILL";
  ASSERT_TRUE(fs::exists(cwd_ / "killed" / "checkpoint.h5"));
  ASSERT_FALSE(fs::exists(cwd_ / "killed" / "summary.json"));
  ASSERT_EQ(run_qflow("restart killed --quiet", cwd_), 0);
  for (const char* name : {"position", "velocity", "density", "q", "profile_v_x", "peculiar_spectrum_energy"}) {
    EXPECT_TRUE(same_bits(state_array(cwd_ / "whole" / "result.h5", name),
                          state_array(cwd_ / "killed" / "result.h5", name)))
        << name;
  }
  const std::string whole = text_of(cwd_ / "whole" / "summary.json");
  const std::string continued = text_of(cwd_ / "killed" / "summary.json");
  const auto observables = [](const std::string& summary) { return summary.substr(summary.find("\"observables\"")); };
  EXPECT_EQ(observables(whole).substr(0, observables(whole).find("\"cost\"")),
            observables(continued).substr(0, observables(continued).find("\"cost\"")));
}

// Snapshots every 100 steps: four files, each read by the XDMF collection with its time; the
// last holds exactly the final state of result.h5.
TEST_F(SphRunFolder, SnapshotsAndTheirXdmfCollection) {
  ASSERT_EQ(run_qflow(small_sheared_run + "--set output.snapshot_every=100 --out snap", cwd_), 0);
  const fs::path folder = cwd_ / "snap" / "snapshots";
  for (int step : {100, 200, 300, 400}) {
    char name[40];
    std::snprintf(name, sizeof name, "step-%09d.h5", step);
    ASSERT_TRUE(fs::exists(folder / name)) << name;
  }
  const File last((folder / "step-000000400.h5").string(), File::Mode::read);
  EXPECT_TRUE(same_bits(last.root().open("snapshot").read_doubles("position"),
                        state_array(cwd_ / "snap" / "result.h5", "position")));
  EXPECT_EQ(last.root().open("snapshot").read_doubles("q").size(), 400u * 2u);
  const std::string xdmf = text_of(cwd_ / "snap" / "snapshots.xdmf");
  EXPECT_NE(xdmf.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(xdmf.find("<Time Value=\"0.4\"/>"), std::string::npos) << xdmf.substr(0, 2000);
  EXPECT_NE(xdmf.find("snapshots/step-000000100.h5:/snapshot/position"), std::string::npos);
  EXPECT_NE(xdmf.find("Dimensions=\"400 2\""), std::string::npos);
  EXPECT_EQ(xdmf.find("@FILE@"), std::string::npos);
  std::size_t grids = 0;
  for (std::size_t at = xdmf.find("GridType=\"Uniform\""); at != std::string::npos;
       at = xdmf.find("GridType=\"Uniform\"", at + 1))
    ++grids;
  EXPECT_EQ(grids, 4u);
}

// The window-averaged v_x profile: 20 slabs of y against gdot (y - L0/2). Tolerance: the
// rms peculiar velocity v' the run reports, which is sqrt(20) = 4.5 standard errors of the
// mean of one slab's 20 particles at a single instant; the window average over 40 samples
// can only be closer.
TEST_F(SphRunFolder, VelocityProfileFollowsTheImposedLine) {
  ASSERT_EQ(run_qflow(small_sheared_run + "--out profile", cwd_), 0);
  const fs::path result = cwd_ / "profile" / "result.h5";
  const auto y = state_array(result, "profile_y"), v = state_array(result, "profile_v_x"),
             exact = state_array(result, "profile_v_x_reference");
  ASSERT_EQ(y.size(), 20u);
  ASSERT_EQ(v.size(), 20u);
  const File file(result.string(), File::Mode::read);
  const double peculiar = file.root().open("observables").open("peculiar_velocity_rms").read_double_attribute("mean");
  for (std::size_t b = 0; b < y.size(); ++b) {
    EXPECT_DOUBLE_EQ(exact[b], 2.0 * (y[b] - 0.5));
    EXPECT_NEAR(v[b], exact[b], peculiar) << "slab " << b;
  }
}

// The window-averaged spectrum of v' (sph_velocity_spectrum.h): 400 particles bin to 10 cells
// per side, shells n = 1 .. 5 at k = 2 pi n, every E(k) positive; its shells sum to at most
// the binned energy, whose share of the particles' kinetic energy the observable
// binned_energy_fraction gives, with the box's shell and the shear wave within it.
TEST_F(SphRunFolder, SpectrumOfThePeculiarVelocityOverTheWindow) {
  ASSERT_EQ(run_qflow(small_sheared_run + "--out spectrum", cwd_), 0);
  const fs::path result = cwd_ / "spectrum" / "result.h5";
  const auto k = state_array(result, "peculiar_spectrum_k"), energy = state_array(result, "peculiar_spectrum_energy");
  ASSERT_EQ(k.size(), 5u);
  ASSERT_EQ(energy.size(), 5u);
  for (std::size_t n = 0; n < k.size(); ++n) {
    EXPECT_DOUBLE_EQ(k[n], 2.0 * M_PI * static_cast<double>(n + 1));
    EXPECT_GT(energy[n], 0.0) << n;
  }
  const File file(result.string(), File::Mode::read);
  EXPECT_EQ(file.root().open("state").read_int64_attribute("peculiar_spectrum_cells"), 10);
  const auto mean = [&](const char* name) {
    return file.root().open("observables").open(name).read_double_attribute("mean");
  };
  EXPECT_GT(mean("binned_energy_fraction"), 0.0);
  EXPECT_LT(mean("box_mode_energy_fraction"), mean("binned_energy_fraction"));
  EXPECT_LT(mean("shear_wave_energy_fraction"), mean("box_mode_energy_fraction"));
}
