// The fluid-particle system (particles/fluid.h): forces across the Lees–Edwards boundary
// against an explicitly unrolled periodic tiling, momentum conservation, crossings, thread
// independence, refusal of bad input, the Hookean equilibrium of the dumbbells, the split of
// the kinetic energy, and checkpoints.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <cstring>
#include <string>

#include "particles_support.h"

using namespace qflow::particles;
using namespace qflow::particles::testing;

namespace {

// The pair force on i of MODEL.md sections 5 and 9, summed over every image of every j in a
// 3^D tiling of the box: image (n_x, n_y, n_z) of j sits at r_j + n_y (offset, L) + n_x L e_x
// + n_z L e_z and moves at v_j + n_y gdot L e_x. No nearest-image rule, no cell list.
Eigen::Vector3d unrolled_force(const FluidParticles& f, std::size_t i) {
  const auto& p = f.parameters();
  const int d = p.dimension;
  const double m = 1.0 / static_cast<double>(f.particles());
  const Box& box = f.box();
  auto stress = [&](std::size_t k) {  // Pi_k / d_k^2
    Eigen::Matrix3d pi = Eigen::Matrix3d::Zero();
    for (std::size_t n = 0; n < p.dumbbells; ++n)
      for (int a = 0; a < d; ++a)
        for (int b = 0; b < d; ++b)
          pi(a, b) -= p.polymer_stress_scale * f.elongation(k, n, a) * f.elongation(k, n, b) / p.dumbbells;
    const double pressure = p.sound_speed_squared * f.density(k) + (p.dumbbells > 0 ? p.polymer_stress_scale : 0.0);
    for (int a = 0; a < d; ++a) pi(a, a) += pressure;
    const double number = f.density(k) / m;
    return Eigen::Matrix3d(pi / (number * number));
  };
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  const int zrange = d == 3 ? 1 : 0;
  for (std::size_t j = 0; j < f.particles(); ++j) {
    for (int ny = -1; ny <= 1; ++ny)
      for (int nx = -1; nx <= 1; ++nx)
        for (int nz = -zrange; nz <= zrange; ++nz) {
          if (j == i && nx == 0 && ny == 0 && nz == 0) continue;
          Eigen::Vector3d r = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
          for (int a = 0; a < d; ++a) {
            r[a] = f.position(i, a) - f.position(j, a);
            v[a] = f.velocity(i, a) - f.velocity(j, a);
          }
          r[0] -= ny * box.offset + nx * box.length;
          r[1] -= ny * box.length;
          r[2] -= nz * box.length;
          v[0] -= ny * box.boundary_speed();
          const double distance = r.norm();
          if (distance >= p.cutoff) continue;
          const double s = 1.0 - distance / p.cutoff;
          const double c_w = d == 2 ? 5.0 / (M_PI * p.cutoff * p.cutoff) : 105.0 / (16.0 * M_PI * std::pow(p.cutoff, 3));
          const double kernel_f = 12.0 * c_w * s * s / (p.cutoff * p.cutoff);
          const double didj = f.density(i) * f.density(j) / (m * m);
          force += kernel_f * ((stress(i) + stress(j)) * r) -
                   kernel_f / didj * (p.viscous.a * v + p.viscous.b * r * r.dot(v) / (distance * distance));
        }
  }
  return force;
}

void expect_forces_equal_unrolled_copy(int dimension, std::size_t per_side) {
  FluidParticleParameters p = small_system(dimension, per_side);
  p.shear_rate = 3.0;
  p.dumbbells = 2;
  p.polymer_stress_scale = 0.5;  // a large polymer stress, so that its pair term counts
  auto f = FluidParticles::create(p);
  for (int n = 0; n < 150; ++n) f->step();  // offset well away from 0, many crossings
  ASSERT_GT(f->box().offset, 0.05);
  f->refresh();
  double scale = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < f->particles(); ++i) {
    const Eigen::Vector3d expected = unrolled_force(*f, i);
    for (int a = 0; a < dimension; ++a) {
      worst = std::max(worst, std::abs(f->force(i, a) - expected[a]));
      scale = std::max(scale, std::abs(expected[a]));
    }
  }
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-9 * scale) << "largest force " << scale;
}

}  // namespace

TEST(LeesEdwards, ForcesEqualThoseOfTheUnrolledPeriodicCopy2D) { expect_forces_equal_unrolled_copy(2, 16); }
TEST(LeesEdwards, ForcesEqualThoseOfTheUnrolledPeriodicCopy3D) { expect_forces_equal_unrolled_copy(3, 7); }

// A uniform translation along y, added to the sheared state, carries every particle across
// the boundary many times without changing the forces (Galilean invariance of the
// Lees–Edwards box): v_x - gdot (y - L/2) + gdot V t stays the particle's peculiar velocity,
// as small as in the same run without the translation. A missing or wrong-signed shift of v_x
// at a crossing would put it off by gdot L for every particle that crossed.
TEST(LeesEdwards, AParticleCrossingManyTimesKeepsTheRightVelocity) {
  FluidParticleParameters p = viscous_system(2, 16);
  p.shear_rate = 1.0;
  auto rms_peculiar_velocity = [&](double lift) {  // lift V in L0 / lambda_H
    auto f = FluidParticles::create(p);
    for (std::size_t i = 0; i < f->particles(); ++i) f->set_velocity(i, 1, lift);
    f->refresh();
    const int steps = static_cast<int>(std::ceil(0.4 / p.dt));
    for (int n = 0; n < steps; ++n) f->step();
    double sum = 0.0;
    for (std::size_t i = 0; i < f->particles(); ++i) {
      const double peculiar = f->velocity(i, 0) - p.shear_rate * (f->position(i, 1) - 0.5) +
                              p.shear_rate * lift * f->time();
      sum += peculiar * peculiar;
    }
    EXPECT_NEAR(f->moments().momentum[1], lift, 1e-12);
    return std::sqrt(sum / static_cast<double>(f->particles()));
  };
  const double still = rms_peculiar_velocity(0.0), lifted = rms_peculiar_velocity(12.5);  // 5 crossings
  EXPECT_LT(still, 0.1 * p.shear_rate);
  EXPECT_LT(lifted, 0.1 * p.shear_rate);  // gdot L = 1 if a crossing went wrong
  EXPECT_NEAR(lifted, still, 0.1 * still);
}

TEST(Momentum, IsConservedToRoundOffOver1000Steps) {
  for (double rate : {0.0, 2.0}) {
    FluidParticleParameters p = small_system(2, 16);
    p.shear_rate = rate;
    p.dumbbells = 1;
    p.polymer_stress_scale = 0.05;
    auto f = FluidParticles::create(p);
    const Eigen::Vector3d start = f->moments().momentum;
    double largest_speed = 0.0;
    for (int n = 0; n < 1000; ++n) {
      f->step();
      largest_speed = std::max(largest_speed, std::sqrt(2.0 * f->moments().kinetic_energy));
    }
    const Eigen::Vector3d end = f->moments().momentum;
    EXPECT_GT(largest_speed, 1e-3);                           // the particles did move
    EXPECT_LT(std::abs(end[1] - start[1]), 1e-13) << "rate " << rate;  // y always
    if (rate == 0.0) {
      EXPECT_LT(std::abs(end[0] - start[0]), 1e-13);  // x in a periodic box
    }
  }
}

TEST(Determinism, SameBitsAtOneAndTwoThreads) {
  FluidParticleParameters p = small_system(2, 40);
  p.shear_rate = 2.0;
  p.dumbbells = 3;
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    auto f = FluidParticles::create(p);
    for (int n = 0; n < 40; ++n) f->step();
    std::vector<double> state;
    for (std::size_t i = 0; i < f->particles(); ++i) {
      for (int a = 0; a < 2; ++a) {
        state.push_back(f->position(i, a));
        state.push_back(f->velocity(i, a));
        for (std::size_t k = 0; k < p.dumbbells; ++k) state.push_back(f->elongation(i, k, a));
      }
      state.push_back(f->density(i));
    }
    const auto m = f->moments();
    state.push_back(m.kinetic_energy);
    state.push_back(m.conformation(0, 1));
    return state;
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(2);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0);
}

namespace {

std::string refusal(const FluidParticleParameters& p) { return refusal_of(p); }

}  // namespace

TEST(Validation, RefusesBadInputWithAClearMessage) {
  const FluidParticleParameters good = small_system(2, 16);
  EXPECT_EQ(refusal(good), "");
  auto with = [&](auto change) {
    FluidParticleParameters p = good;
    change(p);
    return refusal(p);
  };
  EXPECT_NE(with([](auto& p) { p.cutoff = 0.5; }).find("at most L0/3"), std::string::npos);
  EXPECT_NE(with([](auto& p) { p.cutoff = 0.1; }).find("at least 20 are needed"), std::string::npos);
  EXPECT_NE(with([](auto& p) { p.viscous.a = -1.0; }).find("viscous coefficients must be >= 0"), std::string::npos);
  EXPECT_NE(with([](auto& p) { p.polymer_stress_scale = -1.0; }).find("C3"), std::string::npos);
  EXPECT_NE(with([](auto& p) { p.sound_speed_squared = -1.0; }).find("C5"), std::string::npos);
  EXPECT_NE(with([](auto& p) { p.dt = 1e-2; }).find("limit set by the sound speed"), std::string::npos);
  EXPECT_NE(with([](auto& p) { p.particles_per_side = 2; }).find("at least 3 particles"), std::string::npos);
  EXPECT_NE(with([](auto& p) { p.dimension = 4; }).find("dimension"), std::string::npos);
  EXPECT_THROW(FluidParticles::create(FluidParticleParameters{[&] {
                 FluidParticleParameters p = good;
                 p.dt = 1.0;
                 return p;
               }()}),
               std::invalid_argument);
}

TEST(ViscousCoefficients, FollowMODELSection9) {
  const auto three = stated_viscous_coefficients(3, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(three.a, 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(three.b, 5.0 / 3.0);
  const auto two = stated_viscous_coefficients(2, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(two.a, 2.0);
  EXPECT_DOUBLE_EQ(two.b, 0.0);
  for (int d : {2, 3}) {
    const auto c = stated_viscous_coefficients(d, 0.7, 0.3);
    EXPECT_NEAR(shear_viscosity(d, c), 0.7, 1e-15);
    EXPECT_NEAR(bulk_viscosity(d, c), 0.3, 1e-15);
  }
  EXPECT_NEAR(shear_viscosity(2, paper_viscous_coefficients(1.0)), 25.0 / 24.0, 1e-15);
}

// Hookean dumbbells in the fluid at rest: <Q^2> = D kT/H (MODEL.md section 2). The exact
// Ornstein–Uhlenbeck relaxation has no time-step bias; the fluid's own small velocity
// gradients are the only perturbation. Samples 1 lambda_H apart (Q Q decorrelates as
// e^-t), block-averaged standard error, tolerance 4 of them.
TEST(HookeanEquilibrium, MeanSquareLengthIsDkTOverH) {
  for (int d : {2, 3}) {
    FluidParticleParameters p = small_system(d, d == 2 ? 20 : 8);
    p.sound_speed_squared = 25.0;  // a softer solvent: larger time steps, same equilibrium
    p.dt = 0.5 * time_step_limits(p).limit();
    p.dumbbells = 4;
    auto f = FluidParticles::create(p);
    std::vector<double> samples;
    const int every = static_cast<int>(std::round(1.0 / p.dt));
    for (int n = 1; n <= 30 * every; ++n) {
      f->step();
      if (n % every == 0) samples.push_back(f->moments().conformation.trace());
    }
    const auto [q2, se] = block_mean(samples, 10);
    // Independent samples: SE about sqrt(2 D / (M N_d samples)).
    const double expected_se = std::sqrt(2.0 * d / (f->particles() * p.dumbbells * samples.size()));
    EXPECT_LT(se, 2.5 * expected_se);
    EXPECT_NEAR(q2, d, 4 * se) << "D = " << d;
  }
}

// The run starts on the imposed profile v_x = gdot (y - L0/2), so the peculiar kinetic energy
// is exactly zero and the lab-frame one is the streaming part; a velocity given to one
// particle across the flow adds exactly m u^2 / 2 to the peculiar part.
TEST(Moments, SplitTheKineticEnergyIntoStreamingAndPeculiarParts) {
  FluidParticleParameters p = small_system(2, 20);
  p.shear_rate = 2.0;
  auto f = FluidParticles::create(p);
  const double m = 1.0 / static_cast<double>(f->particles());
  double streaming = 0.0;
  for (std::size_t i = 0; i < f->particles(); ++i) streaming += 0.5 * m * std::pow(f->velocity(i, 0), 2);
  FluidMoments moments = f->moments();
  EXPECT_EQ(moments.peculiar_kinetic_energy, 0.0);
  EXPECT_NEAR(moments.kinetic_energy, streaming, 1e-15);
  f->set_velocity(7, 1, 0.3);
  moments = f->moments();
  EXPECT_NEAR(moments.peculiar_kinetic_energy, 0.5 * m * 0.09, 1e-17);
}

// A checkpoint restored into a fresh fluid continues bit for bit; one missing an array or
// with an array of the wrong length is refused, naming the array.
TEST(Checkpoint, RestoredFluidContinuesBitForBitAndBadOnesAreRefused) {
  FluidParticleParameters p = small_system(2, 20);
  p.shear_rate = 1.0;
  auto whole = FluidParticles::create(p);
  for (int n = 0; n < 30; ++n) whole->step();
  const FluidCheckpoint checkpoint = whole->checkpoint();
  auto continued = FluidParticles::create(p);
  continued->restore(checkpoint);
  for (int n = 0; n < 30; ++n) {
    whole->step();
    continued->step();
  }
  for (std::size_t i = 0; i < whole->particles(); ++i)
    for (int a = 0; a < 2; ++a) {
      ASSERT_EQ(whole->position(i, a), continued->position(i, a));
      ASSERT_EQ(whole->elongation(i, 0, a), continued->elongation(i, 0, a));
    }
  FluidCheckpoint missing = checkpoint;
  missing.arrays.erase("density");
  try {
    FluidParticles::create(p)->restore(missing);
    ADD_FAILURE() << "a checkpoint without 'density' was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("'density'"), std::string::npos) << error.what();
  }
  FluidCheckpoint short_array = checkpoint;
  short_array.arrays["velocity_y"].pop_back();
  EXPECT_THROW(FluidParticles::create(p)->restore(short_array), std::invalid_argument);
}

// The memory estimate that compare/ checks before it builds a fluid (estimated_state_bytes)
// comes from the table of arrays that state_bytes counts: close to what a fluid holds, for
// the isothermal system in 2D and 3D, with Model A's dumbbells, and for the thermal model with
// every per-particle array (the dumbbell exchange's included).
TEST(Memory, TheEstimateIsWhatTheFluidHolds) {
  FluidParticleParameters thermal = small_system(2, 30);
  thermal.thermal.energy = EnergyEquation::ideal_gas;
  thermal.density = DensityForm::summed;
  thermal.thermal.polymer_diffusivity = 1e-3;
  thermal.dt = 0.5 * time_step_limits(thermal).limit();
  FluidParticleParameters model_a = small_system(2, 30);
  model_a.dumbbells = 8;
  for (const FluidParticleParameters& p : {small_system(2, 30), small_system(3, 12), model_a, thermal}) {
    const double held = static_cast<double>(FluidParticles::create(p)->state_bytes());
    EXPECT_NEAR(static_cast<double>(estimated_state_bytes(p)) / held, 1.0, 0.1)
        << "dimension " << p.dimension << ", " << held << " bytes held";
  }
}

// Shared noise (DumbbellNoise::shared, BCF's keying carried by particles): dumbbell k of every
// particle starts from the same Q_k and receives the same increments, so under the imposed
// gradient every particle holds the same vectors, bit for bit, while independent keying gives
// every particle its own; under Eq. 28 the shared vectors drift apart only through the
// particles' gradients, far less than independent ones differ.
TEST(DumbbellNoise, SharedKeyingGivesEveryParticleTheSameFields) {
  FluidParticleParameters p = small_system(2, 12);
  p.shear_rate = 1.0;
  p.dumbbells = 3;
  auto spread = [](const FluidParticles& f, std::size_t k) {  // largest |Q_ik - Q_0k|
    double largest = 0.0;
    for (std::size_t i = 0; i < f.fluid_particles(); ++i)
      for (int a = 0; a < 2; ++a) largest = std::max(largest, std::abs(f.elongation(i, k, a) - f.elongation(0, k, a)));
    return largest;
  };
  std::map<std::string, double> largest;
  for (auto noise : {DumbbellNoise::shared, DumbbellNoise::independent}) {
    for (auto gradient : {DumbbellGradient::imposed, DumbbellGradient::local}) {
      p.dumbbell_noise = noise;
      p.dumbbell_gradient = gradient;
      auto f = FluidParticles::create(p);
      for (int n = 0; n < 40; ++n) f->step();
      const std::string name = std::string(noise == DumbbellNoise::shared ? "shared" : "independent") +
                               (gradient == DumbbellGradient::imposed ? "/imposed" : "/local");
      for (std::size_t k = 0; k < p.dumbbells; ++k) largest[name] = std::max(largest[name], spread(*f, k));
      std::printf("%-20s largest |Q_ik - Q_0k| = %.3g\n", name.c_str(), largest[name]);
    }
  }
  EXPECT_EQ(largest["shared/imposed"], 0.0);
  EXPECT_GT(largest["shared/local"], 0.0);
  EXPECT_LT(largest["shared/local"], 0.1 * largest["independent/local"]);
  EXPECT_GT(largest["independent/imposed"], 1.0);  // equilibrium vectors differ by O(1)
}
