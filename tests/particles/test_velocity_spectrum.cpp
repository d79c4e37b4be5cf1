// The spectrum of the peculiar velocity (compare/methods/sph_velocity_spectrum.h) on fields
// whose spectrum is known: a single Fourier mode of v' set on the particles lands in its own
// shell with its amplitude, in 2D and 3D and in the sheared frame of a Lees–Edwards offset
// (where the shell is that of the lab wavevector), and Parseval holds: the binned energy is the
// sum over the modes.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "compare/methods/sph_velocity_spectrum.h"
#include "particles_support.h"

namespace qflow::compare {
namespace {

using particles::FluidParticles;

constexpr double two_pi = 2.0 * M_PI;

// The fluid's velocities set to the streaming flow plus v'_x = U cos(2 pi (m_xi xi + m_y y)),
// xi = x - s y in the frame of the box's offset s L (in [-L/2, L/2)), a mode of the sheared box.
void set_mode(FluidParticles& fluid, double amplitude, int m_xi, int m_y) {
  double s = fluid.box().offset / fluid.box().length;
  if (s >= 0.5) s -= 1.0;
  const double gdot = fluid.parameters().shear_rate;
  for (std::size_t i = 0; i < fluid.fluid_particles(); ++i) {
    const double x = fluid.position(i, 0), y = fluid.position(i, 1);
    const double phase = two_pi * (m_xi * (x - s * y) + m_y * y);
    fluid.set_velocity(i, 0, gdot * (y - 0.5) + amplitude * std::cos(phase));
    for (int a = 1; a < fluid.parameters().dimension; ++a) fluid.set_velocity(i, a, 0.0);
  }
}

double total(const std::vector<double>& shells) { return std::accumulate(shells.begin(), shells.end(), 0.0); }

TEST(VelocitySpectrum, CellsAreTwoLatticeSpacings) {
  EXPECT_EQ(spectrum_cells_per_side(2500, 2), 25u);
  EXPECT_EQ(spectrum_cells_per_side(2744, 3), 7u);
  EXPECT_EQ(spectrum_cells_per_side(8000, 3), 10u);
  EXPECT_EQ(spectrum_cells_per_side(27, 3), 4u);
}

// The largest shear wave v'_x = U cos(2 pi y) on the lattice at rest: all its energy U^2 / 4 in
// shell 1, its amplitudes (U, 0) to the cloud-in-cell's smoothing along y (a factor 1 - c (k h)^2
// with c between 1/16 and 3/32 for two lattice rows per cell, by where the rows sit against
// the nodes; h = L/25: under 0.6%), and the binned energy the sum of the shells.
TEST(VelocitySpectrum, AShearWaveOnTheLatticeIsShellOneWithItsAmplitude) {
  for (int d : {2, 3}) {
    auto p = particles::testing::small_system(d, d == 2 ? 50 : 14);
    p.placement_disorder = 0.0;
    auto fluid = FluidParticles::create(p);
    set_mode(*fluid, 0.3, 0, 1);
    const PeculiarVelocitySpectrum spectrum(d, spectrum_cells_per_side(fluid->fluid_particles(), d));
    const PeculiarSpectrum s = spectrum(*fluid);
    const double h = 1.0 / static_cast<double>(spectrum.cells_per_side());
    EXPECT_LT(s.shear_wave[0], 0.3) << d;
    EXPECT_GT(s.shear_wave[0], 0.3 * (1.0 - std::pow(two_pi * h, 2) / 8.0)) << d;
    EXPECT_NEAR(s.shear_wave[1], 0.0, 1e-12) << d;
    EXPECT_NEAR(s.shell_energy[1], 0.25 * s.shear_wave[0] * s.shear_wave[0], 1e-12) << d;
    EXPECT_NEAR(total(s.shell_energy), s.binned_energy, 1e-12) << d;
    EXPECT_NEAR(s.shell_energy[1], s.binned_energy, 1e-3 * s.binned_energy) << d;
  }
}

// A sheared box at offset s L = 0.45 L: the mode (m_xi, m_y) = (2, 2) of the sheared frame has
// the lab wavevector 2 pi (2, 2 - 0.45 x 2) = 2 pi (2, 1.1), |k| = 2.28 x 2 pi: shell 2, where
// the frame's own indices would say sqrt(8) = 2.83, shell 3. The particles sit on the jittered
// lattice (0.1 spacings): the shell holds the mode's energy U^2 / 4 to the cloud-in-cell's
// smoothing along xi and y (each amplitude factor above 1 - (k h)^2 / 8, k = 4 pi, h = L/25),
// and the grid's corners (|k| beyond the shells) the jitter's little rest.
TEST(VelocitySpectrum, TheShellIsTheLabWavevectorsInTheShearedFrame) {
  auto p = particles::testing::small_system(2, 50);
  p.shear_rate = 1.0;
  auto fluid = FluidParticles::create(p);
  particles::FluidCheckpoint c = fluid->checkpoint();
  c.offset = 0.45;
  fluid->restore(c);
  set_mode(*fluid, 0.2, 2, 2);
  const PeculiarVelocitySpectrum spectrum(2, 25);
  const PeculiarSpectrum s = spectrum(*fluid);
  EXPECT_GT(s.shell_energy[2], 0.98 * s.binned_energy);
  EXPECT_LT(s.shell_energy[3], 0.01 * s.binned_energy);
  const double smoothing = 1.0 - std::pow(4.0 * M_PI / 25.0, 2) / 8.0;
  EXPECT_LT(s.shell_energy[2], 0.25 * 0.2 * 0.2);
  EXPECT_GT(s.shell_energy[2], 0.25 * 0.2 * 0.2 * std::pow(smoothing, 4));
  EXPECT_LE(total(s.shell_energy), s.binned_energy);
  EXPECT_GT(total(s.shell_energy), (1.0 - 1e-3) * s.binned_energy);
}

// The streaming flow itself has no peculiar velocity: no energy in any shell.
TEST(VelocitySpectrum, TheImposedShearIsNotPeculiar) {
  auto p = particles::testing::small_system(2, 30);
  p.shear_rate = 2.0;
  auto fluid = FluidParticles::create(p);
  set_mode(*fluid, 0.0, 0, 0);
  const PeculiarSpectrum s = PeculiarVelocitySpectrum(2, 15)(*fluid);
  EXPECT_LT(s.binned_energy, 1e-28);
}

}  // namespace
}  // namespace qflow::compare
