// Dumbbells carried by the fluid particles in Lees–Edwards shear (MODEL.md section 6): the
// steady polymer viscosity and <Q^2> of the single-Q variant at Wi = 1 and 5 in 2D and 3D,
// the start-up <Q^2>(t), and the 1/N_d variance of the particle stress with N_d explicit
// dumbbells per particle. Tolerances: 4 block-averaged standard errors of the run itself
// (steady values), or of the particle-to-particle scatter (start-up, variance). The solvent
// is laminar at the particle scale (C5 = 25, eta_s = 0.2: rms peculiar velocity below 0.5%
// of gdot L0 at Wi = 5 in 2D) and the polymer ten times more dilute than the paper's
// (C3 = 4.142e-4, eta_p / eta_s = 0.2%), so that the dumbbells test the kinematics of the
// coupling (Eq. 28, advection, relaxation, noise). With the paper's C3 and this solvent,
// one noisy Q per particle feeds back on its own particle's flow: measured at Wi = 5 in 2D,
// q2_ratio 24.4 +- 0.3 against 25.5 +- 0.3 at C3 / 10 (same seed). With the
// paper's own solvent (C5 = 1386, eta_s = 0.01) these small boxes are not: the particles'
// peculiar velocities reach a fifth to a half of gdot L0 (the pressure-driven structure
// dominates the solvent stress), kappa scatters by several times 1/lambda_H and at Wi = 5
// <Q^2> runs away; see the closing note of the SPH issue.
#include <gtest/gtest.h>

#include <cmath>

#include "particles_support.h"
#include "polymer/references.h"

using namespace qflow::particles;
using namespace qflow::particles::testing;
namespace ref = qflow::polymer::reference;

namespace {

FluidParticleParameters sheared_polymer_system(int dimension, double wi, std::size_t dumbbells) {
  FluidParticleParameters p = small_system(dimension, dimension == 2 ? 20 : 8);
  p.sound_speed_squared = 25.0;
  p.polymer_stress_scale = 4.142e-4;
  p.viscous = stated_viscous_coefficients(dimension, 0.2, 0.0);
  p.dumbbells = dumbbells;
  p.shear_rate = wi;
  p.dt = 0.5 * time_step_limits(p).limit();
  return p;
}

struct ShearCase {
  int dimension;
  double wi;
};

class SteadyShearInTheFluid : public ::testing::TestWithParam<ShearCase> {};

}  // namespace

// The dumbbells see the fluid's own velocity gradient, Eq. 28, whose box average on
// disordered particles is not exactly the imposed gdot (the discrete sum (1/d_i) sum_j F_ij
// r_ij r_ij is not exactly I; MODEL.md section 5): measured a few per cent low. So the test
// holds the polymer against Hookean theory at the measured mean shear rate Wi_f =
// <(grad v)_yx> (MODEL.md section 6): tau_xy = C3 Wi_f, <Q^2>/<Q^2>_eq = 1 + Wi_f^2 (2D),
// 1 + 2 Wi_f^2 / 3 (3D), and prints how far Wi_f is from the imposed Wi. Discard 8 lambda_H
// ((1 + t) e^-t = 3e-3 of the start-up left), then 24 lambda_H in 12 blocks of 2 lambda_H
// (the stress decorrelates as e^-t); tolerance 4 block-averaged standard errors.
TEST_P(SteadyShearInTheFluid, PolymerStressAndLengthMatchHookeanTheoryAtTheFluidsGradient) {
  const auto [d, wi] = GetParam();
  const FluidParticleParameters p = sheared_polymer_system(d, wi, 1);
  auto f = FluidParticles::create(p);
  std::vector<double> tau_xy, q2_ratio, gradient;
  const int every = std::max(1, static_cast<int>(std::round(0.05 / p.dt)));
  while (f->time() < 32.0) {
    f->step();
    if (f->time() > 8.0 && f->steps_taken() % every == 0) {
      const auto m = f->moments();
      tau_xy.push_back(p.polymer_stress_scale * m.conformation(0, 1));
      q2_ratio.push_back(m.conformation.trace() / d);
      gradient.push_back(m.velocity_gradient(1, 0));  // d_y v_x
    }
  }
  const auto [tau, tau_se] = block_mean(tau_xy, 12);
  const auto [ratio, ratio_se] = block_mean(q2_ratio, 12);
  const auto [fluid_wi, fluid_wi_se] = block_mean(gradient, 12);
  EXPECT_NEAR(tau, p.polymer_stress_scale * fluid_wi, 4 * tau_se) << "D = " << d << ", Wi = " << wi;
  EXPECT_NEAR(ratio, ref::hookean_q2_ratio_shear(d, fluid_wi), 4 * ratio_se) << "D = " << d << ", Wi = " << wi;
  EXPECT_LT(tau_se, 0.05 * p.polymer_stress_scale * wi);  // the test resolves a 20% error
  std::printf("D = %d, Wi = %g: fluid gradient %.5g +- %.2g; eta_p = %.5g +- %.2g (exact at Wi %.5g, at Wi_f "
              "%.5g), q2_ratio = %.5g +- %.2g (exact at Wi %.5g, at Wi_f %.5g)\n",
              d, wi, fluid_wi, fluid_wi_se, tau / wi, tau_se / wi, p.polymer_stress_scale,
              p.polymer_stress_scale * fluid_wi / wi, ratio, ratio_se, ref::hookean_q2_ratio_shear(d, wi),
              ref::hookean_q2_ratio_shear(d, fluid_wi));
}

INSTANTIATE_TEST_SUITE_P(WeissenbergNumbers, SteadyShearInTheFluid,
                         ::testing::Values(ShearCase{2, 1.0}, ShearCase{2, 5.0}, ShearCase{3, 1.0},
                                           ShearCase{3, 5.0}));

// Start-up from equilibrium with the profile already set (MODEL.md section 6, 2D):
// <Q^2>/<Q^2>_eq = 1 + Wi^2 (1 - (1 + t) e^-t). Standard error from the particle-to-particle
// scatter of Q^2 (independent noise per particle; 16 dumbbells each).
TEST(StartUpInTheFluid, MeanSquareLengthFollowsTheHookeanCurve) {
  const double wi = 2.0;
  const FluidParticleParameters p = sheared_polymer_system(2, wi, 16);
  auto f = FluidParticles::create(p);
  for (double t : {0.5, 1.0, 2.0, 4.0}) {
    while (f->time() < t - 1e-9) f->step();
    double sum = 0.0, squares = 0.0;
    const std::size_t m = f->particles();
    for (std::size_t i = 0; i < m; ++i) {
      double q2 = 0.0;
      for (std::size_t k = 0; k < p.dumbbells; ++k)
        for (int a = 0; a < 2; ++a) q2 += f->elongation(i, k, a) * f->elongation(i, k, a) / p.dumbbells;
      sum += q2 / 2.0;
      squares += q2 * q2 / 4.0;
    }
    const double mean = sum / m, se = std::sqrt((squares / m - mean * mean) / (m - 1.0));
    const double s = f->time();
    EXPECT_NEAR(mean, 1.0 + wi * wi * (1.0 - (1.0 + s) * std::exp(-s)), 4 * se) << "t = " << s;
  }
}

// With N_d explicit dumbbells per particle the particle's stress is their average, so its
// particle-to-particle variance falls as 1/N_d (MODEL.md section 6: Var(Q_x Q_y) = 1 at
// rest, in (C3)^2). Fluid at rest, C5 = 25 (cheap, same equilibrium), variances pooled over
// t = 2, 4, 6 (Q Q decorrelates as e^-t). The pooled relative error of the variance is
// about sqrt(8 / 4800) = 4% for N_d = 1, so 15% is more than 3 of its standard errors.
TEST(MultiDumbbellParticles, StressVarianceFallsAsOneOverTheDumbbellNumber) {
  std::vector<double> variance;
  for (std::size_t nd : {1, 4, 16}) {
    FluidParticleParameters p = small_system(2, 40);
    p.sound_speed_squared = 25.0;
    p.dumbbells = nd;
    p.dt = 0.5 * time_step_limits(p).limit();
    auto f = FluidParticles::create(p);
    double sum = 0.0, squares = 0.0, count = 0.0;
    for (double t : {2.0, 4.0, 6.0}) {
      while (f->time() < t - 1e-9) f->step();
      for (std::size_t i = 0; i < f->particles(); ++i) {
        const double tau = f->particle_polymer_stress(i)(0, 1) / p.polymer_stress_scale;
        sum += tau;
        squares += tau * tau;
        count += 1.0;
      }
    }
    const double mean = sum / count, var = squares / count - mean * mean;
    EXPECT_NEAR(mean, 0.0, 4.0 * std::sqrt(var / count)) << "N_d = " << nd;  // same mean
    variance.push_back(var);
  }
  EXPECT_NEAR(variance[0], 1.0, 0.15);
  EXPECT_NEAR(variance[0] / variance[1], 4.0, 0.15 * 4.0);
  EXPECT_NEAR(variance[0] / variance[2], 16.0, 0.15 * 16.0);
}

// The seed paper's own parameters (Sec. VII B; MODEL.md section 5: 2500 particles, r_c = 0.08,
// C5 = 1386, eta_s = 0.01, C3 = 4.142e-3) at shear rate 1.25, dt = 2.5e-4 (converged: see
// scenes/sph-shear.toml). Sheared, these particles move with an rms peculiar velocity of
// about 0.2 gdot L0 and the shear rate of Eq. 28 scatters from particle to particle by more
// than gdot itself, which is what raises <Q^2> and psi1 in the paper's sweep (README.md).
// Advected by the imposed shear instead (DumbbellGradient::imposed), the same dumbbells in the
// same moving particles follow Hookean theory: this pins the excess on the scatter of Eq. 28
// and clears relaxation, noise and the advection step. Window 3-9 lambda_H in 6 blocks;
// tolerance 4 block-averaged standard errors.
TEST(PaperParameters, DumbbellsFollowHookeanTheoryUnderTheImposedShear) {
  FluidParticleParameters p;
  p.dimension = 2;
  p.particles_per_side = 50;
  p.cutoff = 0.08;
  p.sound_speed_squared = 1386.0;
  p.viscous = stated_viscous_coefficients(2, 0.01, 0.0);
  p.polymer_stress_scale = 4.142e-3;
  p.shear_rate = 1.25;
  p.dt = 2.5e-4;
  p.dumbbell_gradient = DumbbellGradient::imposed;
  auto f = FluidParticles::create(p);
  std::vector<double> eta_p, q2_ratio, peculiar;
  while (f->time() < 9.0 - 1e-9) {
    f->step();
    if (f->time() > 3.0 && f->steps_taken() % 40 == 0) {
      const auto m = f->moments();
      eta_p.push_back(p.polymer_stress_scale * m.conformation(0, 1) / p.shear_rate);
      q2_ratio.push_back(m.conformation.trace() / 2.0);
      peculiar.push_back(std::sqrt(2.0 * m.peculiar_kinetic_energy));
    }
  }
  const auto [eta, eta_se] = block_mean(eta_p, 6);
  const auto [ratio, ratio_se] = block_mean(q2_ratio, 6);
  const auto [speed, speed_se] = block_mean(peculiar, 6);
  EXPECT_NEAR(eta, p.polymer_stress_scale, 4 * eta_se);
  EXPECT_NEAR(ratio, ref::hookean_q2_ratio_shear(2, p.shear_rate), 4 * ratio_se);
  EXPECT_GT(speed, 0.1 * p.shear_rate);  // the particles do move as described above
  std::printf("imposed gradient at the paper's parameters: eta_p = %.5g +- %.2g (exact %.5g), q2_ratio = %.5g "
              "+- %.2g (exact %.5g), rms peculiar velocity %.3g +- %.1g\n",
              eta, eta_se, p.polymer_stress_scale, ratio, ratio_se, ref::hookean_q2_ratio_shear(2, p.shear_rate),
              speed, speed_se);
}
