#pragma once
// The density pass (Eq. 1): rho_i = m sum_j W(r_ij) over the neighbour list, and for the
// thermal model the entries inside r_c with their F_ij, which the rates' pass visits.
#include <algorithm>
#include <cmath>

#include "particles/fluid/particles_of.h"
#include "particles/in_range.h"

namespace qflow::particles {
namespace {

// The thermal model's rows of the pairs inside r_c that the density pass selects
// (select_in_range), sized for the list as it stands; grown with an eighth to spare when a
// list outgrows them (resize alone would double the capacity for one entry more).
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::size_pair_arrays() {
  if constexpr (Terms::thermal) {
    const std::size_t entries = list_.pairs();
    if (entries > in_range_.capacity()) {
      in_range_.reserve(entries + entries / 8);
      in_range_gradient_.reserve(entries + entries / 8);
    }
    in_range_.resize(entries);
    in_range_gradient_.resize(entries);
  }
}

// Eq. 1: rho_i = m sum_j W(r_ij), self term included, for the first `m` particles (the
// fluid; every particle once at the start, which sets the walls' rest density); the thermal
// model's temperatures follow the change of density (expand_adiabatically). Each row is
// summed in Lanes lanes as in the pair pass (row_density): 8 (vectorised) for every sum but
// the isothermal system's first, which is sequential (initial_density_lanes): its published
// runs (the tutorials' numbers) start from it. The thermal model's pass also
// keeps each entry's F_ij and selects those inside r_c for the pair pass (select_in_range):
// about 48 of a particle's 58 entries.
template <int D, class Terms>
template <int Lanes>
inline void FluidParticlesOf<D, Terms>::sum_density(std::size_t m, bool adiabatic) {
  const Box box = box_;  // locals: no reloads through `this` in the vectorised lanes
  const LucyKernel<D> kernel = kernel_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m; ++i) {
    double* gradient = Terms::thermal ? in_range_gradient_.data() + list_.row_offsets()[i] : nullptr;
    const double density = mass_ * row_density<Lanes>(i, box, kernel, gradient);
    if constexpr (Terms::thermal) in_range_count_[i] = select_in_range(i);
    if (adiabatic) expand_adiabatically(i, density / rho_[i]);
    rho_[i] = density;
  }
}

// sum_j W(r_ij) over i's row with the self term, in Lanes lanes added in a fixed order
// (entry k in lane k mod Lanes); for the thermal model each entry's F_ij to
// `gradient`. The row's full blocks of lanes first, then the rest with padding lanes
// (measured: the thermal step 8% faster than one loop with padding lanes throughout,
// bench/bench_sph.cpp).
template <int D, class Terms>
template <int Lanes>
inline double FluidParticlesOf<D, Terms>::row_density(std::size_t i, const Box box, const LucyKernel<D> kernel, double* gradient) const {
  const double* r_of[D];  // a local array: GCC vectorises the loads through it
  double position[D];
  for (int a = 0; a < D; ++a) {
    r_of[a] = r_[a].data();
    position[a] = r_of[a][i];
  }
  double lane[Lanes] = {};
  lane[0] = kernel.value(0.0);
  const std::uint32_t* list = list_.begin(i);
  const std::size_t count = list_.size(i);
  std::size_t first = 0;
  for (; first + Lanes <= count; first += Lanes)
    add_density_lanes<Lanes, true>(i, position, r_of, list, first, count, box, kernel, lane, gradient);
  if (first < count) add_density_lanes<Lanes, false>(i, position, r_of, list, first, count, box, kernel, lane, gradient);
  double sum = 0.0;
  for (int l = 0; l < Lanes; ++l) sum += lane[l];
  return sum;
}

// Entries [first, first + Lanes) of i's row into the lanes of row_density. Full:
// all of them listed; else the lanes past `count` take j = i at r^2 = r_c^2 (W = F = 0).
template <int D, class Terms>
template <int Lanes, bool Full>
inline void FluidParticlesOf<D, Terms>::add_density_lanes(std::size_t i, const double* position, const double* const* r_of,
                                                          const std::uint32_t* list, std::size_t first, std::size_t count,
                                                          const Box& box, const LucyKernel<D>& kernel, double* lane,
                                                          [[maybe_unused]] double* gradient) {
  [[maybe_unused]] double lane_f[Lanes];
  for (int l = 0; l < Lanes; ++l) {
    const bool listed = Full || first + l < count;
    const std::uint32_t j = listed ? list[first + l] : static_cast<std::uint32_t>(i);
    double r[D], unused_velocity = 0.0;
    for (int a = 0; a < D; ++a) r[a] = position[a] - r_of[a][j];
    box.nearest_image<D>(r, unused_velocity);
    double r2 = 0.0;
    for (int a = 0; a < D; ++a) r2 += r[a] * r[a];
    r2 = listed ? r2 : kernel.cutoff * kernel.cutoff;
    const double distance = std::sqrt(r2);
    lane[l] += kernel.value_branchless(distance);
    if constexpr (Terms::thermal) lane_f[l] = kernel.gradient_factor_branchless(distance);
  }
  if constexpr (Terms::thermal)  // F_ij of the listed entries, for select_in_range
    std::copy_n(lane_f, Full ? Lanes : count - first, gradient + first);
}

// The entries of i's list with F_ij > 0 (inside r_c; the others add exact zeros), with their
// F_ij, which the density pass has written in i's row of in_range_gradient_: compacted in
// place, in the list's order, to i's in-range row (in_range.h); returns their number.
// The pass takes F_ij from here, the same bits as from r again, without the square root
// (measured: about 5% of the thermal step, bench/bench_sph.cpp). F_ij is a function of r^2,
// exactly symmetric (box.h), so i selects (i, j) exactly when j selects (j, i).
template <int D, class Terms>
inline std::uint32_t FluidParticlesOf<D, Terms>::select_in_range(std::size_t i) {
  const std::size_t row = list_.row_offsets()[i];
  return static_cast<std::uint32_t>(
      keep_inside(list_.begin(i), in_range_gradient_.data() + row, list_.size(i), in_range_.data() + row));
}

}  // namespace
}  // namespace qflow::particles
