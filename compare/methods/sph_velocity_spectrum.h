#pragma once
// The kinetic-energy spectrum of the SPH fluid's peculiar velocity v' = v - gdot (y - L0/2) e_x
// in a Lees–Edwards box (README.md, "The mechanism: the spectrum of the particles' own motion").
//
// The particles' momentum is binned to a regular grid of n cells per side by cloud-in-cell
// (linear weights in each direction) rather than to the nearest grid point: the binned field is
// then continuous in the particles' positions, so a particle crossing a cell face does not
// make the field, its modes and their time correlation jump, and the assignment's window
// (sinc^2 per direction against NGP's sinc) folds less of the particle-scale noise back onto the
// grid's wavenumbers. The cells are 2 lattice spacings wide (n = M^(1/D) / 2, at least 4):
// each cell node collects about 2^D particles, and the grid's Nyquist wavenumber pi n / L0 is
// the kernel's scale 2 pi / r_c at r_c = 4 spacings, the finest the SPH velocity resolves.
//
// The grid is the sheared frame xi = x - s y (mod L0), s L0 the Lees–Edwards offset taken in
// [-L0/2, L0/2): an image of a particle sits at (x + s L0, y + L0) with the same v', so v' is
// periodic in (xi, y) and the FFT (FFTW) sees no seam. Mode (m_xi, m_y, m_z) is the lab
// wavevector k = 2 pi / L0 (m_xi, m_y - s m_xi, m_z); the modes with m_xi = 0, v'(y, z), are
// the same in both frames.
#include <array>
#include <cstddef>
#include <vector>

#include "particles/fluid.h"

namespace qflow::compare {

// One observation of the spectrum, in the reduced units of MODEL.md section 5 (v0 = L0 / lambda_H).
struct PeculiarSpectrum {
  // Shell n = 0 .. n_cells / 2: (1/2) sum of |u_k|^2 over the modes with round(|k| L0 / 2 pi) = n,
  // where u_k is the grid field's Fourier amplitude (u_c = sum_k u_k e^(i k.x_c)): kinetic
  // energy per unit mass [v0^2]. Shell 1 holds the box's largest modes.
  std::vector<double> shell_energy;
  // (1/2) <|u_c|^2> over the cells [v0^2]: by Parseval the sum over every mode, of which the
  // shells hold all but the grid's corners (|k| beyond the Nyquist sphere).
  double binned_energy = 0.0;
  // The box's largest shear wave, the x velocity's mode along y: u_x(y) = a cos(2 pi y / L0) +
  // b sin(2 pi y / L0) + ..., {a, b} [v0]. It is the profile's deviation from the imposed
  // gdot (y - L0/2) at the box's scale, and the same mode in the sheared and the lab frame.
  std::array<double, 2> shear_wave{};
};

// The grid's cells per side for M particles in D dimensions: M^(1/D) / 2, at least 4.
std::size_t spectrum_cells_per_side(std::size_t particles, int dimension);

// The binning and the FFT of one fluid's v': a plan made once (FFTW's planner is not
// thread-safe: it is locked) and executed on arrays of each call's own.
class PeculiarVelocitySpectrum {
 public:
  PeculiarVelocitySpectrum(int dimension, std::size_t cells_per_side);
  ~PeculiarVelocitySpectrum();
  PeculiarVelocitySpectrum(const PeculiarVelocitySpectrum&) = delete;
  PeculiarVelocitySpectrum& operator=(const PeculiarVelocitySpectrum&) = delete;

  std::size_t cells_per_side() const { return cells_; }
  std::size_t shells() const { return cells_ / 2 + 1; }  // n = 0 .. cells / 2

  // The spectrum of the fluid particles' v' now.
  PeculiarSpectrum operator()(const particles::FluidParticles& fluid) const;

 private:
  int dimension_;
  std::size_t cells_;
  void* plan_;  // fftw_plan, kept out of this header
};

}  // namespace qflow::compare
