// The solvent alone (no dumbbells): the Newtonian viscosity under Lees–Edwards shear, the
// decay of a shear wave and the attenuation of a standing sound wave, against the shear and
// bulk viscosities the viscous coefficients a, b were set from (MODEL.md section 9). The
// fluids are viscous-dominated (particles_support.h): at the seed paper's pressure and
// viscosity the stress of the particle structure outweighs the viscous one under shear.
#include <gtest/gtest.h>

#include <cmath>

#include "particles_support.h"

using namespace qflow::particles;
using namespace qflow::particles::testing;

namespace {

// The steady shear stress -P_yx under Lees–Edwards shear at rate 1, block-averaged over
// the last two thirds of a run of 2 lambda_H (the profile sets up in 1/(nu k^2) =
// 0.025), and the largest deviation of the y-binned profile from the linear one.
void expect_newtonian_viscosity(FluidParticleParameters p) {
  const int dimension = p.dimension;
  p.shear_rate = 1.0;
  p.dt = 0.5 * time_step_limits(p).limit();
  auto f = FluidParticles::create(p);
  const double eta = shear_viscosity(dimension, p.viscous);
  std::vector<double> samples;
  const int steps = static_cast<int>(std::ceil(2.0 / p.dt));
  for (int n = 1; n <= steps; ++n) {
    f->step();
    if (n > steps / 3 && n % 5 == 0) samples.push_back(-f->pressure_tensor()(1, 0));
  }
  const auto [stress, se] = block_mean(samples, 10);
  EXPECT_LT(se, 0.01 * eta * p.shear_rate);  // resolves a 3% difference
  EXPECT_NEAR(stress / (eta * p.shear_rate), 1.0, 0.03) << "D = " << dimension << ", SE " << se;
  const std::size_t bins = 8;
  const auto profile = f->velocity_profile(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    const double linear = p.shear_rate * ((b + 0.5) / bins - 0.5);
    EXPECT_NEAR(profile[b], linear, 0.03 * p.shear_rate) << "bin " << b;
  }
}

// Mode amplitude (2/M) sum_i g(x_i) u_i.
template <class G>
double mode(const FluidParticles& f, int component, int along, G shape) {
  double sum = 0.0;
  for (std::size_t i = 0; i < f.particles(); ++i) sum += shape(f.position(i, along)) * f.velocity(i, component);
  return 2.0 * sum / static_cast<double>(f.particles());
}

}  // namespace

TEST(NewtonianFluid, LeesEdwardsShearGivesTheStatedViscosity2D) {
  expect_newtonian_viscosity(viscous_system(2, 20));
}

// In 3D, 10^3 particles with about 50 neighbours leave r_c at 2.3 lattice spacings, too few
// for sum_j F_ij r_ij r_ij / d_j = I to hold to 3%: r_c = 0.3 L0 gives about 110, and a softer
// solvent (C5 = 4, Mach 0.25) keeps the structural stress below the viscous one.
TEST(NewtonianFluid, LeesEdwardsShearGivesTheStatedViscosity3D) {
  FluidParticleParameters p = viscous_system(3, 10);
  p.cutoff = 0.3;
  p.sound_speed_squared = 4.0;
  expect_newtonian_viscosity(p);
}

// v_x = A sin(k y) in a periodic box decays as exp(-nu k^2 t), nu = eta / rho0, k = 2 pi.
TEST(NewtonianFluid, ShearWaveDecaysAtTheViscousRate) {
  FluidParticleParameters p = viscous_system(2, 40);  // k r_c = 0.63
  auto f = FluidParticles::create(p);
  const double k = 2.0 * M_PI, amplitude = 0.05;
  auto shape = [k](double y) { return std::sin(k * y); };
  for (std::size_t i = 0; i < f->particles(); ++i) f->set_velocity(i, 0, amplitude * shape(f->position(i, 1)));
  f->refresh();
  const double rate = shear_viscosity(2, p.viscous) * k * k;
  const double start = mode(*f, 0, 1, shape);
  const int steps = static_cast<int>(std::round(1.0 / (rate * p.dt)));  // one e-fold
  for (int n = 0; n < steps; ++n) f->step();
  const double measured = -std::log(mode(*f, 0, 1, shape) / start) / f->time();
  EXPECT_NEAR(measured / rate, 1.0, 0.03) << "measured " << measured << ", expected " << rate;
}

// A standing sound wave v_x = A sin(k x): its energy V^2 + c^2 R^2 (velocity and density
// modes) decays at 2 Gamma, Gamma = k^2 [2 (1 - 1/D) eta + zeta_b] / (2 rho0); the rate is
// fitted by least squares to ln E over three periods (Gamma / omega = 0.25). A bulk viscosity
// equal to the shear one makes b (the e_ij e_ij term) carry most of the attenuation. The
// particles start on the exact lattice: the jitter's own pressure waves would otherwise
// exchange energy with the mode (measured: 7% less attenuation with a jitter of 0.1).
TEST(NewtonianFluid, SoundWaveIsAttenuatedByTheShearAndBulkViscosity) {
  FluidParticleParameters p = viscous_system(2, 40, 0.2, 0.2);  // k r_c = 0.63
  p.placement_disorder = 0.0;
  auto f = FluidParticles::create(p);
  const double k = 2.0 * M_PI, amplitude = 0.05;
  for (std::size_t i = 0; i < f->particles(); ++i) f->set_velocity(i, 0, amplitude * std::sin(k * f->position(i, 0)));
  f->refresh();
  const double eta = shear_viscosity(2, p.viscous), zeta = bulk_viscosity(2, p.viscous);
  const double gamma = 0.5 * k * k * (2.0 * (1.0 - 0.5) * eta + zeta);
  const double period = 2.0 * M_PI / (k * std::sqrt(p.sound_speed_squared));
  std::vector<double> t, log_energy;
  while (f->time() < 3.0 * period) {
    f->step();
    double velocity_mode = mode(*f, 0, 0, [k](double x) { return std::sin(k * x); });
    double density_mode = 0.0;
    for (std::size_t i = 0; i < f->particles(); ++i)
      density_mode += std::cos(k * f->position(i, 0)) * (f->density(i) - 1.0);
    density_mode *= 2.0 / static_cast<double>(f->particles());
    t.push_back(f->time());
    log_energy.push_back(std::log(velocity_mode * velocity_mode + p.sound_speed_squared * density_mode * density_mode));
  }
  double mt = 0, me = 0;
  for (std::size_t n = 0; n < t.size(); ++n) {
    mt += t[n] / t.size();
    me += log_energy[n] / t.size();
  }
  double num = 0, den = 0;
  for (std::size_t n = 0; n < t.size(); ++n) {
    num += (t[n] - mt) * (log_energy[n] - me);
    den += (t[n] - mt) * (t[n] - mt);
  }
  const double measured = -0.5 * num / den;
  EXPECT_NEAR(measured / gamma, 1.0, 0.05) << "measured " << measured << ", expected " << gamma;
}
