// The relative pressure P = C5 (rho - rho0) + p_b of particles/fluid.h (PressureForm): at
// p_b = C5 rho0 it is the seed paper's ideal gas, it conserves momentum to round-off like the
// ideal gas, it is refused where it is unstable or not a choice, and it quiets the sheared
// solvent of the seed paper's parameters (README.md, "A quiet fluid").
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "particles_support.h"

using namespace qflow::particles;
using namespace qflow::particles::testing;

namespace {

// The largest |x_i - y_i| of positions and velocities of two fluids of the same particles.
double largest_difference(const FluidParticles& x, const FluidParticles& y) {
  double largest = 0.0;
  for (std::size_t i = 0; i < x.particles(); ++i)
    for (int a = 0; a < x.parameters().dimension; ++a) {
      largest = std::max(largest, std::abs(x.position(i, a) - y.position(i, a)));
      largest = std::max(largest, std::abs(x.velocity(i, a) - y.velocity(i, a)));
    }
  return largest;
}

}  // namespace

// C5 (rho - rho0) + C5 rho0 is C5 rho up to the rounding of one subtraction: 400 sheared steps
// of both forms with the summed density stay within 1e-9 of each other (the particles move by
// 1e-2 and their velocities by 1 over the run: a wrong pressure would show at that scale).
TEST(RelativePressure, FullBackgroundIsTheIdealGas) {
  FluidParticleParameters p = small_system(2, 30);
  p.shear_rate = 1.0;
  p.density = DensityForm::summed;
  auto ideal = FluidParticles::create(p);
  auto full = FluidParticles::create(with_relative_pressure(p, 1.0));
  auto none = FluidParticles::create(with_relative_pressure(p, 0.0));
  for (int n = 0; n < 400; ++n) {
    ideal->step();
    full->step();
    none->step();
  }
  EXPECT_LT(largest_difference(*ideal, *full), 1e-9);
  EXPECT_GT(largest_difference(*ideal, *none), 1e-4);  // without the background the motion differs
}

// Newton's third law holds pair by pair for every pressure: the total momentum stays put to
// round-off, at rest in x and y, under Lees–Edwards shear in y (x changes by gdot L at each
// boundary crossing).
TEST(RelativePressure, ConservesMomentumToRoundOff) {
  for (double rate : {0.0, 2.0}) {
    FluidParticleParameters p = with_relative_pressure(small_system(2, 16), 0.0);
    p.shear_rate = rate;
    p.dumbbells = 1;
    p.polymer_stress_scale = 0.05;
    auto f = FluidParticles::create(p);
    const Eigen::Vector3d start = f->moments().momentum;
    for (int n = 0; n < 1000; ++n) f->step();
    const Eigen::Vector3d end = f->moments().momentum;
    EXPECT_GT(f->moments().peculiar_kinetic_energy, 0.0);
    EXPECT_LT(std::abs(end[1] - start[1]), 1e-13) << "rate " << rate;
    if (rate == 0.0) {
      EXPECT_LT(std::abs(end[0] - start[0]), 1e-13);
    }
  }
}

// Where the relative form is unstable (evolved density) or not a choice (the thermal model),
// and a background outside [-1, 1] of C5 rho0: refused with the reason.
TEST(RelativePressure, IsRefusedWhereItDoesNotApply) {
  const auto message = refusal_of;
  FluidParticleParameters evolved = with_relative_pressure(small_system(2, 16), 0.0);
  evolved.density = DensityForm::evolved;
  EXPECT_NE(message(evolved).find("summed density"), std::string::npos) << message(evolved);
  FluidParticleParameters thermal = with_relative_pressure(small_system(2, 16), 0.0);
  thermal.thermal.energy = EnergyEquation::ideal_gas;
  EXPECT_NE(message(thermal).find("isothermal"), std::string::npos) << message(thermal);
  for (double background : {-1.5, 1.5}) {
    const std::string text = message(with_relative_pressure(small_system(2, 16), background));
    EXPECT_NE(text.find("background pressure must be in [-1, 1]"), std::string::npos) << text;
  }
  EXPECT_EQ(message(with_relative_pressure(small_system(2, 16), 0.01)), "");
  EXPECT_EQ(message(with_relative_pressure(small_system(2, 16), -0.05)), "");
}

// The sheared Newtonian solvent at the seed paper's parameters (2500 particles, r_c = 0.08,
// C5 = 1386, eta_s = 0.01, gdot = 1.25) for one lambda_H at dt = 5e-4: the ideal gas keeps the
// particles moving at v'_rms = 0.22 v0 (0.18 gdot L0), the relative form with 1% of the
// background at 0.03 v0, without a background at 0.006 (README.md, "A quiet fluid"). Checked
// with margins of more than a factor 2 on the measured ratios (0.14, 0.03): v' of the relative
// form below 0.3 and 0.1 of the ideal gas's, and falling with the background.
TEST(RelativePressure, QuietsTheShearedSolvent) {
  const FluidParticleParameters p = seed_paper_solvent(1.25, 5e-4);
  const double ideal = late_peculiar_velocity_rms(p, 2000, 20);
  const double percent = late_peculiar_velocity_rms(with_relative_pressure(p, 0.01), 2000, 20);
  const double none = late_peculiar_velocity_rms(with_relative_pressure(p, 0.0), 2000, 20);
  EXPECT_GT(ideal, 0.1);
  EXPECT_LT(percent, 0.3 * ideal) << "ideal gas " << ideal;
  EXPECT_LT(none, 0.1 * ideal) << "ideal gas " << ideal;
  EXPECT_LT(none, percent);
}
