// The SPH fluid decomposed over the ranks of the job (particles/fluid/decomposed_fluid.h),
// through its interface, against the fluid on one process (built on rank 0 alone): every box
// property (moments, pressure tensor, velocity profile, wall forces) on every rank, and on the
// leader every particle's values, the polymer forces and the checkpoint, bit for bit, at
// several steps; the same after a change of a velocity and refresh(), with walls, and for the
// thermal model with every term. Run by ctest under
// `mpirun -n 2` and `-n 3` (tests/CMakeLists.txt); every rank runs every test, so the
// collectives of the decomposed fluid meet.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "particles/fluid.h"
#include "particles/time_step.h"
#include "particles/viscous.h"
#include "particles/walls.h"
#include "ranks/team.h"

namespace qflow::particles {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class Matrix>
void expect_same(const Matrix& a, const Matrix& b, const std::string& what) {
  for (int k = 0; k < a.size(); ++k) EXPECT_TRUE(same_bits(a(k), b(k))) << what << " entry " << k << ": " << a(k) << " vs " << b(k);
}

class FluidOverRanks : public ::testing::Test {
 protected:
  void build(const FluidParticleParameters& p) {
    if (team_.leader()) alone_ = FluidParticles::create(p);
    split_ = FluidParticles::create(p, team_);
  }

  void step(int steps) {
    for (int n = 0; n < steps; ++n) {
      if (alone_) alone_->step();
      split_->step();
    }
  }

  // Box properties on every rank (the leader's, sent to all: only it holds the fluid alone, so
  // the others hold the split fluid's against the leader's broadcast), particles on the leader.
  void expect_the_fluid_alone() {
    const FluidMoments m = split_->moments();
    const Eigen::Matrix3d pressure = split_->pressure_tensor();
    const std::vector<double> profile = split_->velocity_profile(7);
    const std::vector<Eigen::Vector3d> forces = split_->polymer_forces();
    const FluidCheckpoint c = split_->checkpoint();
    const double wall = split_->wall_force(Walls::bottom, 0);
    std::vector<double> box{m.kinetic_energy, m.peculiar_kinetic_energy, m.mean_density, m.shear_gradient_spread,
                            m.entropy, m.internal_energy, m.dumbbell_number, wall};
    for (int k = 0; k < 9; ++k) box.push_back(m.conformation(k)), box.push_back(pressure(k));
    box.insert(box.end(), profile.begin(), profile.end());
    const std::vector<double> leaders = team_.broadcast(box);
    for (std::size_t k = 0; k < box.size(); ++k) EXPECT_TRUE(same_bits(box[k], leaders[k])) << "box value " << k << " on rank " << team_.rank();
    if (!alone_) return;
    const FluidMoments a = alone_->moments();
    EXPECT_TRUE(same_bits(m.kinetic_energy, a.kinetic_energy));
    EXPECT_TRUE(same_bits(m.peculiar_kinetic_energy, a.peculiar_kinetic_energy));
    EXPECT_TRUE(same_bits(m.shear_gradient_spread, a.shear_gradient_spread));
    EXPECT_TRUE(same_bits(m.mean_density, a.mean_density));
    EXPECT_TRUE(same_bits(m.entropy, a.entropy));
    EXPECT_TRUE(same_bits(m.internal_energy, a.internal_energy));
    EXPECT_TRUE(same_bits(m.dumbbell_number, a.dumbbell_number));
    EXPECT_TRUE(same_bits(m.temperature_variance, a.temperature_variance));
    expect_same(m.momentum, a.momentum, "momentum");
    expect_same(m.conformation, a.conformation, "conformation");
    expect_same(m.extra_stress, a.extra_stress, "extra stress");
    expect_same(m.velocity_gradient, a.velocity_gradient, "velocity gradient");
    expect_same(pressure, alone_->pressure_tensor(), "pressure tensor");
    const std::vector<double> alone_profile = alone_->velocity_profile(7);
    for (std::size_t b = 0; b < profile.size(); ++b) EXPECT_TRUE(same_bits(profile[b], alone_profile[b])) << "profile bin " << b;
    for (int w = 0; w < 2; ++w)
      for (int a = 0; a < 3; ++a) EXPECT_TRUE(same_bits(split_->wall_force(w, a), alone_->wall_force(w, a))) << "wall " << w;
    const std::vector<Eigen::Vector3d> alone_forces = alone_->polymer_forces();
    ASSERT_EQ(forces.size(), alone_forces.size());
    for (std::size_t i = 0; i < forces.size(); ++i) expect_same(forces[i], alone_forces[i], "polymer force " + std::to_string(i));
    for (std::size_t i = 0; i < alone_->particles(); ++i)
      for (int a = 0; a < alone_->parameters().dimension; ++a) {
        ASSERT_TRUE(same_bits(split_->position(i, a), alone_->position(i, a))) << "position of " << i;
        ASSERT_TRUE(same_bits(split_->velocity(i, a), alone_->velocity(i, a))) << "velocity of " << i;
        ASSERT_TRUE(same_bits(split_->force(i, a), alone_->force(i, a))) << "force on " << i;
        ASSERT_TRUE(same_bits(split_->temperature(i), alone_->temperature(i))) << "temperature of " << i;
        for (std::size_t k = 0; k < alone_->parameters().dumbbells; ++k)
          ASSERT_TRUE(same_bits(split_->elongation(i, k, a), alone_->elongation(i, k, a))) << "Q of " << i;
      }
    const FluidCheckpoint expected = alone_->checkpoint();
    ASSERT_EQ(c.arrays.size(), expected.arrays.size());
    for (const auto& [name, values] : expected.arrays) {
      ASSERT_TRUE(c.arrays.count(name)) << name;
      ASSERT_EQ(c.arrays.at(name).size(), values.size()) << name;
      EXPECT_EQ(std::memcmp(c.arrays.at(name).data(), values.data(), values.size() * sizeof(double)), 0) << name;
    }
    EXPECT_EQ(c.steps, expected.steps);
    EXPECT_EQ(c.list_builds, expected.list_builds);
    EXPECT_TRUE(same_bits(c.offset, expected.offset));
  }

  ranks::Team team_ = ranks::Team::world();
  std::unique_ptr<FluidParticles> alone_, split_;
};

// The seed paper's 2D fluid in Lees–Edwards shear with 2 dumbbells a particle (1600 particles).
FluidParticleParameters sheared() {
  FluidParticleParameters p;
  p.particles_per_side = 40;
  p.cutoff = 0.1;
  p.dumbbells = 2;
  p.shear_rate = 1.0;
  p.viscous = stated_viscous_coefficients(2, 0.01, 0.0);
  p.dt = 0.5 * time_step_limits(p).limit();
  return p;
}

TEST(Ranks, ThisTestRunsOnSeveralRanks) { EXPECT_GT(ranks::Team::world().size(), 1); }

TEST_F(FluidOverRanks, ShearedFluidGivesTheSingleProcessBitsAtEveryLook) {
  build(sheared());
  for (int look = 0; look < 3; ++look) {
    step(12);
    expect_the_fluid_alone();
  }
}

TEST_F(FluidOverRanks, AVelocitySetOnItsOwnerAndRefreshedGivesTheSingleProcessBits) {
  build(sheared());
  step(5);
  for (FluidParticles* f : {alone_.get(), split_.get()})
    if (f) {
      f->set_velocity(17, 1, 0.25);
      f->set_elongation(900, 1, 0, 2.5);
      f->refresh();
    }
  step(7);
  expect_the_fluid_alone();
}

// The thermal model with every term (conduction, SDPD noise keyed by the pairs' ids, dumbbell
// exchange) in shear.
TEST_F(FluidOverRanks, TheThermalModelGivesTheSingleProcessBits) {
  FluidParticleParameters p = sheared();
  p.dumbbells = 1;
  p.density = DensityForm::summed;
  p.thermal.energy = EnergyEquation::ideal_gas;
  p.thermal.conductivity = 0.01;
  p.thermal.polymer_diffusivity = 0.02;
  p.thermal.fluctuations = true;
  p.dt = 0.5 * time_step_limits(p).limit();
  build(p);
  step(15);
  expect_the_fluid_alone();
}

TEST_F(FluidOverRanks, WallsGiveTheSingleProcessBits) {
  StartupCouette c;
  c.gap_particles = 14;
  build(startup_couette_fluid(c));
  step(30);
  expect_the_fluid_alone();
}

}  // namespace
}  // namespace qflow::particles

int main(int argc, char** argv) {
  qflow::ranks::Session session(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  // Only the leader reports (the other ranks' failures show in their exit status).
  if (!qflow::ranks::Team::world().leader()) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
