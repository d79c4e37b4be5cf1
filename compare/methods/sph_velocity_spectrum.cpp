#include "compare/methods/sph_velocity_spectrum.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace qflow::compare {
namespace {

// FFTW's planner (plan making and destroying) is not thread-safe (its manual, "Thread
// safety"); the new-array execute functions are, on arrays of fftw_malloc's alignment.
std::mutex& planner_lock() {
  static std::mutex lock;
  return lock;
}

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};

// The slope s of the sheared frame xi = x - s y: the Lees–Edwards offset over L, in [-1/2, 1/2)
// (particles/box.h: the image above a particle is at x + offset).
double sheared_frame_slope(const particles::Box& box) {
  const double s = box.offset / box.length;
  return s >= 0.5 ? s - 1.0 : s;
}

// v'_a = v_a - gdot (y - L0/2) delta_ax: the velocity less the imposed streaming flow.
double peculiar_velocity(const particles::FluidParticles& fluid, std::size_t i, int a) {
  const double v = fluid.velocity(i, a);
  if (a != 0) return v;
  return v - fluid.parameters().shear_rate * (fluid.position(i, 1) - 0.5 * fluid.box().length);
}

// The signed frequency of index j of a full (not halved) FFT axis of n points.
long signed_frequency(std::size_t j, std::size_t n) {
  return j <= n / 2 ? static_cast<long>(j) : static_cast<long>(j) - static_cast<long>(n);
}

// The momentum density of the particles' v' on the grid, per component, cloud in cell:
// particle i at sheared-frame cell coordinates g = (xi, y, z) n / L0 gives node floor(g) + e the
// weight prod_d (e_d ? f_d : 1 - f_d), f = g - floor(g), of m v'_i / h^D (h = L0 / n); with the
// total mass rho0 L0^D = 1 this is the velocity field u_c in v0 (a uniform v' gives u_c = v').
std::vector<std::vector<double>> cloud_in_cell_momentum(const particles::FluidParticles& fluid, int dimension,
                                                        std::size_t n) {
  const std::size_t nodes = static_cast<std::size_t>(std::pow(n, dimension));
  std::vector<std::vector<double>> field(dimension, std::vector<double>(nodes, 0.0));
  const particles::Box& box = fluid.box();
  const double slope = sheared_frame_slope(box), cells_per_length = static_cast<double>(n) / box.length;
  const std::size_t m = fluid.fluid_particles();
  const double mass_over_cell = 1.0 / static_cast<double>(m) * static_cast<double>(nodes);
  for (std::size_t i = 0; i < m; ++i) {
    double position[3] = {fluid.position(i, 0) - slope * fluid.position(i, 1), fluid.position(i, 1),
                          dimension == 3 ? fluid.position(i, 2) : 0.0};
    std::size_t base[3];
    double fraction[3], value[3];
    for (int d = 0; d < dimension; ++d) {
      const double g = position[d] * cells_per_length;
      const double cell = std::floor(g);
      fraction[d] = g - cell;
      const long wrapped = static_cast<long>(cell) % static_cast<long>(n);
      base[d] = static_cast<std::size_t>(wrapped < 0 ? wrapped + static_cast<long>(n) : wrapped);
      value[d] = mass_over_cell * peculiar_velocity(fluid, i, d);
    }
    for (int corner = 0; corner < (1 << dimension); ++corner) {
      double weight = 1.0;
      std::size_t index = 0;
      for (int d = 0; d < dimension; ++d) {
        const bool upper = (corner >> d) & 1;
        weight *= upper ? fraction[d] : 1.0 - fraction[d];
        index = index * n + (base[d] + (upper ? 1 : 0)) % n;
      }
      for (int a = 0; a < dimension; ++a) field[a][index] += weight * value[a];
    }
  }
  return field;
}

// |k| L0 / 2 pi of sheared-frame mode (m_xi, m_y, m_z): the lab wavevector (m_xi, m_y - s m_xi, m_z).
double lab_wavenumber(long m_xi, long m_y, long m_z, double slope) {
  const double ky = static_cast<double>(m_y) - slope * static_cast<double>(m_xi);
  return std::sqrt(static_cast<double>(m_xi * m_xi) + ky * ky + static_cast<double>(m_z * m_z));
}

}  // namespace

std::size_t spectrum_cells_per_side(std::size_t particles, int dimension) {
  const double per_side = std::round(std::pow(static_cast<double>(particles), 1.0 / dimension));
  return std::max<std::size_t>(4, static_cast<std::size_t>(per_side) / 2);
}

PeculiarVelocitySpectrum::PeculiarVelocitySpectrum(int dimension, std::size_t cells_per_side)
    : dimension_(dimension), cells_(cells_per_side) {
  if (dimension != 2 && dimension != 3) throw std::invalid_argument("peculiar velocity spectrum: dimension 2 or 3");
  const int n[3] = {static_cast<int>(cells_), static_cast<int>(cells_), static_cast<int>(cells_)};
  const std::size_t nodes = static_cast<std::size_t>(std::pow(cells_, dimension_));
  std::unique_ptr<double, FftwFree> real(fftw_alloc_real(nodes));
  std::unique_ptr<fftw_complex, FftwFree> modes(fftw_alloc_complex(nodes / cells_ * (cells_ / 2 + 1)));
  const std::lock_guard<std::mutex> lock(planner_lock());
  plan_ = fftw_plan_dft_r2c(dimension_, n, real.get(), modes.get(), FFTW_ESTIMATE);
}

PeculiarVelocitySpectrum::~PeculiarVelocitySpectrum() {
  const std::lock_guard<std::mutex> lock(planner_lock());
  fftw_destroy_plan(static_cast<fftw_plan>(plan_));
}

// Per velocity component: the cloud-in-cell field, its FFT (u_k = F_k / N_c), and each mode's
// (1/2) |u_k|^2 into its shell of lab |k|; the halved last axis counts its modes 1..(n-1)/2
// twice, for their conjugates. The shear wave is u_x's mode (0, 1): a = 2 Re u_k, b = -2 Im u_k.
PeculiarSpectrum PeculiarVelocitySpectrum::operator()(const particles::FluidParticles& fluid) const {
  const std::size_t n = cells_, half = n / 2 + 1;
  const std::size_t nodes = static_cast<std::size_t>(std::pow(n, dimension_)), rows = nodes / n;
  const double slope = sheared_frame_slope(fluid.box());
  PeculiarSpectrum spectrum;
  spectrum.shell_energy.assign(shells(), 0.0);
  std::unique_ptr<double, FftwFree> real(fftw_alloc_real(nodes));
  std::unique_ptr<fftw_complex, FftwFree> modes(fftw_alloc_complex(rows * half));
  const std::vector<std::vector<double>> fields = cloud_in_cell_momentum(fluid, dimension_, n);
  for (int a = 0; a < dimension_; ++a) {
    const std::vector<double>& field = fields[a];
    double squares = 0.0;
    for (std::size_t c = 0; c < nodes; ++c) squares += field[c] * field[c];
    spectrum.binned_energy += 0.5 * squares / static_cast<double>(nodes);
    std::copy(field.begin(), field.end(), real.get());
    fftw_execute_dft_r2c(static_cast<fftw_plan>(plan_), real.get(), modes.get());
    for (std::size_t row = 0; row < rows; ++row) {
      // The full axes: (xi, y) in 3D, xi alone in 2D; the halved last axis is y (2D) or z (3D).
      const long m_xi = signed_frequency(dimension_ == 3 ? row / n : row, n);
      const long m_mid = dimension_ == 3 ? signed_frequency(row % n, n) : 0;
      for (std::size_t j = 0; j < half; ++j) {
        const std::complex<double> u(modes.get()[row * half + j][0] / static_cast<double>(nodes),
                                     modes.get()[row * half + j][1] / static_cast<double>(nodes));
        const long m_last = static_cast<long>(j);
        const double k = dimension_ == 3 ? lab_wavenumber(m_xi, m_mid, m_last, slope)
                                         : lab_wavenumber(m_xi, m_last, 0, slope);
        const double conjugates = (j == 0 || 2 * j == n) ? 1.0 : 2.0;
        const auto shell = static_cast<std::size_t>(std::lround(k));
        if (shell < spectrum.shell_energy.size()) spectrum.shell_energy[shell] += 0.5 * conjugates * std::norm(u);
        const bool shear_wave = a == 0 && m_xi == 0 && (dimension_ == 3 ? m_mid == 1 && m_last == 0 : m_last == 1);
        if (shear_wave) spectrum.shear_wave = {2.0 * u.real(), -2.0 * u.imag()};
      }
    }
  }
  return spectrum;
}

}  // namespace qflow::compare
