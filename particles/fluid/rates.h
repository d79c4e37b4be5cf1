#pragma once
// The rates' pass: Pi_i/d_i^2 and V_i of every particle (scale_stresses), then the one pass
// over the neighbour list per step that sums the pair terms of fluid/pair_terms.h into the
// rates (acceleration, continuity or the thermal model's heat and exchange, grad v). The
// pair force outside the pass (pair_geometry, pair_force: the wall pass and the diagnostics).
#include <cmath>

#include "particles/fluid/particles_of.h"
#include "particles/thermal_noise.h"

namespace qflow::particles {
namespace {

// The entries of i's row that the pass visits: the whole list for the isothermal system (entries
// beyond r_c add exact zeros), the pairs inside r_c for the thermal model (select_in_range).
// Their F_ij: from the density pass's, or (isothermal) from r^2 (0 in padding lanes, where
// r^2 = r_c^2).
template <int D, class Terms>
struct FluidParticlesOf<D, Terms>::PairRow {
  const std::uint32_t* neighbour;
  const double* gradient;  // thermal: F_ij of each entry (select_in_range)
  std::size_t count;
  double gradient_factor(std::size_t k, bool listed, const LucyKernel<D>& kernel, double r2) const {
    if constexpr (Terms::thermal) return listed ? gradient[k] : 0.0;
    return kernel.gradient_factor_branchless(std::sqrt(r2));
  }
};

template <int D, class Terms>
inline auto FluidParticlesOf<D, Terms>::pair_row(std::size_t i) const -> PairRow {
  if constexpr (Terms::thermal) {
    const std::size_t row = list_.row_offsets()[i];
    return {in_range_.data() + row, in_range_gradient_.data() + row, in_range_count_[i]};
  }
  return {list_.begin(i), nullptr, list_.size(i)};
}

// The lanes of a pair sum, added in a fixed order.
template <int D, class Terms>
inline double FluidParticlesOf<D, Terms>::lane_sum(const double (&lane)[lanes]) {
  double sum = 0.0;
  for (int l = 0; l < lanes; ++l) sum += lane[l];
  return sum;
}

// Pi_i / d_i^2 and V_i = 1/d_i of every particle, Pi_i = P(rho_i) I - C3 (<f(Q) QQ>_i - I)
// (MODEL.md section 5, P = C5 rho or the relative form of fluid.h); wall particles (walls.h)
// carry no dumbbells: Pi = P(rho) I; passive dumbbells (DumbbellStress) none of their own. The
// thermal model (fluid.h): Pi_i = (C5 + C3 N_i) rho_i theta_i I - C3 rho_i N_i <f(Q) QQ>_i
// (Eq. 16, 32, 50), and for the exchange mu_i/(k_B T_i) and theta_i n_i.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::scale_stresses() {
  const std::size_t m = owned(), fluid = owned_fluid();
  const double c3 = parameters_.dumbbell_stress == DumbbellStress::passive ? 0.0 : parameters_.polymer_stress_scale;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t nd = i < fluid ? parameters_.dumbbells : 0;
    double pi[packed_size<D>] = {};
    for (std::size_t k = 0; k < nd; ++k) {
      const double factor = spring_factor(i, k);
      for (int a = 0; a < D; ++a)
        for (int b = a; b < D; ++b) pi[packed<D>(a, b)] -= factor * q_[a][k * m + i] * q_[b][k * m + i];
    }
    double average = nd > 0 ? c3 / static_cast<double>(nd) : 0.0;
    double pressure = solvent_pressure(rho_[i]) + (nd > 0 ? c3 : 0.0);
    if constexpr (Terms::thermal) {
      const double polymer = nd > 0 ? c3 * rho_[i] * number_[i] : 0.0;  // n_i k_B T0
      average = nd > 0 ? polymer / static_cast<double>(nd) : 0.0;
      pressure = (parameters_.sound_speed_squared * rho_[i] + polymer) * temperature_[i];
    }
    for (int c = 0; c < packed_size<D>; ++c) pi[c] *= average;
    for (int a = 0; a < D; ++a) pi[packed<D>(a, a)] += pressure;
    const double d = number_density(i);
    if constexpr (Terms::artificial_stress) {
      double r[packed_size<D>];
      artificial_stress_term<D>(pi, parameters_.artificial_stress, 1.0 / (d * d), r);
      for (int c = 0; c < packed_size<D>; ++c) artificial_stress_[c][i] = r[c];
    }
    for (int c = 0; c < packed_size<D>; ++c) scaled_stress_[c][i] = pi[c] / (d * d);
    volume_[i] = 1.0 / d;
    if constexpr (Terms::thermal) scaled_pressure_[i] = pressure / (d * d);
    if constexpr (Terms::diffusing) {
      const double n = number_[i] * d;  // n_i = N_i d_i, dumbbells per volume in units of the mean per particle
      exchange_potential_[i] = std::log(n / gas_.mean_density) + spring_energy(i) / temperature_[i];  // Eq. 46
      theta_n_[i] = temperature_[i] * n;
    }
  }
}

// The rates of a step: each particle's Pi/d^2 and V (scale_stresses), over ranks the ghosts'
// (fluid/decomposition.h), the pair pass (sum_pairs), and the wall pass.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::evaluate_rates() {
  scale_stresses();
  exchange_ghosts(GhostFields::stresses);  // over ranks: the ghosts' Pi_j/d_j^2, V_j, ... (fluid/decomposition.h)
  // The SDPD pair noise is keyed by the pair's global ids: over ranks through ids_ (Keyed), on
  // one process the local indices are the ids and the pass is the one it always was.
  if (Terms::fluctuating && decomposed()) sum_pairs<true>();
  else sum_pairs<false>();
  if (walls_.enabled()) add_wall_terms();
  elapsed_since_pass_ = 0.0;
}

// The one pass over the neighbour list per step: acceleration, continuity and grad v,
// gathered per particle (no scatter, no atomics). The list of i is taken `lanes` entries at
// a time, entry k summed into lane k mod lanes, and the lanes are added in a fixed order at
// the end: a fixed summation order, the same bits at any thread count and vector width. The
// loop over the lanes is what GCC vectorises (-march=native here: two 4-wide AVX-512VL
// vectors, the j data loaded lane by lane; checked with -fopt-info-vec; the roofline in
// bench/bench_sph.cpp). Lanes past the end of the list take
// j = i at r^2 = r_c^2 (r = v = 0, F = 0): exact zeros. In the isothermal system entries
// beyond r_c contribute exact zeros too (F = 0) instead of a branch; the thermal model visits
// only the entries inside r_c, with the F_ij its density pass kept (pair_row).
// One piece on purpose (about 115 lines, above the conventions' 80): the lanes' sums (force,
// gradient, drho, heat, exchange, isotropic), the pointers hoisted out of `this` and the lane
// body share one scope, which is what lets GCC keep the sums in vector registers and vectorise
// the lane loop; a generic lambda for the lanes measured 6-7% slower on the isothermal and
// noisy passes (bench/bench_sph.cpp). A new pair term is its evaluator in fluid/pair_terms.h
// and its state row in fluid/state.h, and here its line in the lane body with its lane sum.
template <int D, class Terms>
template <bool Keyed>
inline void FluidParticlesOf<D, Terms>::sum_pairs() {
  const std::size_t m = owned_fluid();  // wall particles (walls.h) have no rates
  const ViscousCoefficients viscous = parameters_.viscous;
  const Box box = box_;  // locals: no reloads through `this` in the vectorised loop
  const LucyKernel<D> kernel = kernel_;
  const double cutoff2 = kernel.cutoff * kernel.cutoff;
  const double *r_of[D], *v_of[D], *stress_of[packed_size<D>];
  for (int a = 0; a < D; ++a) {
    r_of[a] = r_[a].data();
    v_of[a] = v_[a].data();
  }
  for (int c = 0; c < packed_size<D>; ++c) stress_of[c] = scaled_stress_[c].data();
  [[maybe_unused]] const double* artificial_of[packed_size<D>];
  if constexpr (Terms::artificial_stress)
    for (int c = 0; c < packed_size<D>; ++c) artificial_of[c] = artificial_stress_[c].data();
  const double inverse_spacing_kernel = inverse_spacing_kernel_;
  const double* volume_of = volume_.data();
  const double conductivity = parameters_.thermal.conductivity, diffusivity = parameters_.thermal.polymer_diffusivity;
  const double* theta_of = temperature_.data();
  const double* pressure_of = scaled_pressure_.data();
  const double* theta_n_of = theta_n_.data();
  const double* potential_of = exchange_potential_.data();
  const thermal_noise::Amplitudes noise = noise_;
  [[maybe_unused]] const std::uint32_t* ids_of = ids_.data();  // the pairs' noise keys (Keyed)
  const std::uint64_t step = steps_taken_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m; ++i) {
    double position[D], velocity[D], own_stress[packed_size<D>];
    for (int a = 0; a < D; ++a) {
      position[a] = r_of[a][i];
      velocity[a] = v_of[a][i];
    }
    for (int c = 0; c < packed_size<D>; ++c) own_stress[c] = stress_of[c][i];
    [[maybe_unused]] double own_artificial[packed_size<D>];
    if constexpr (Terms::artificial_stress)
      for (int c = 0; c < packed_size<D>; ++c) own_artificial[c] = artificial_of[c][i];
    const double own_volume = volume_of[i], own_density = rho_[i];
    double own_theta = 0.0, own_theta_n = 0.0, own_potential = 0.0;
    if constexpr (Terms::thermal) own_theta = theta_of[i];
    if constexpr (Terms::diffusing) {
      own_theta_n = theta_n_of[i];
      own_potential = potential_of[i];
    }
    double force[D][lanes] = {}, gradient[D * D][lanes] = {}, drho[lanes] = {}, heat[lanes] = {},
           exchange[lanes] = {}, isotropic[D][lanes] = {};
    double own_pressure = 0.0;
    if constexpr (Terms::thermal) own_pressure = pressure_of[i];
    const PairRow pairs = pair_row(i);
    const std::uint32_t* list = pairs.neighbour;
    const std::size_t count = pairs.count;
    for (std::size_t first = 0; first < count; first += lanes) {
      [[maybe_unused]] thermal_noise::LaneNormals<D, lanes> normals;  // the pairs' noise, drawn first
      if constexpr (Terms::fluctuating && Keyed) {
        std::uint32_t keys[lanes];
        for (int l = 0; l < lanes; ++l) keys[l] = ids_of[first + l < count ? list[first + l] : i];
        thermal_noise::draw_lane_normals<D, lanes>(normals, noise.seed, ids_of[i], keys, 0, count - first, step);
      } else if constexpr (Terms::fluctuating) {
        thermal_noise::draw_lane_normals<D, lanes>(normals, noise.seed, static_cast<std::uint32_t>(i), list, first, count, step);
      }
      for (int l = 0; l < lanes; ++l) {
        const bool listed = first + l < count;
        const std::uint32_t j = listed ? list[first + l] : static_cast<std::uint32_t>(i);
        double r[D], v[D], s[packed_size<D>], out[D] = {}, g[D * D] = {};
        for (int a = 0; a < D; ++a) {
          r[a] = position[a] - r_of[a][j];
          v[a] = velocity[a] - v_of[a][j];
        }
        box.nearest_image<D>(r, v[0]);
        double r2 = 0.0;
        for (int a = 0; a < D; ++a) r2 += r[a] * r[a];
        r2 = listed ? r2 : cutoff2;
        const double f = pairs.gradient_factor(first + l, listed, kernel, r2);
        for (int c = 0; c < packed_size<D>; ++c) s[c] = own_stress[c] + stress_of[c][j];
        if constexpr (Terms::artificial_stress) {
          const double weight = artificial_stress_weight(kernel.value_branchless(std::sqrt(r2)) * inverse_spacing_kernel);
          for (int c = 0; c < packed_size<D>; ++c) s[c] += weight * (own_artificial[c] + artificial_of[c][j]);
        }
        pressure_force<D>(f, s, r, out);
        const double f_over_didj = f * (own_volume * volume_of[j]);
        if constexpr (Terms::thermal) {  // summed density: no continuity term
          const double pressure_pair = f * (own_pressure + pressure_of[j]);  // the conservative part of Pi
          for (int a = 0; a < D; ++a) isotropic[a][l] += pressure_pair * r[a];
          double friction[D] = {}, friction_coefficient = f_over_didj;
          [[maybe_unused]] thermal_noise::PairTemperatures pair_theta{};
          if constexpr (Terms::fluctuating) {  // only here: the square root is not free
            pair_theta = thermal_noise::pair_temperatures(own_theta, theta_of[j]);
            friction_coefficient *= thermal_noise::friction_factor(noise, pair_theta);
          }
          viscous_force<D>(friction_coefficient, viscous, r2, r, v, friction);
          for (int a = 0; a < D; ++a) out[a] += friction[a];
          heat[l] += viscous_heating_term<D>(v, friction) + conduction_term(f_over_didj, conductivity, own_theta - theta_of[j]);
          if constexpr (Terms::fluctuating) {
            const thermal_noise::PairRoots roots = thermal_noise::pair_roots(f_over_didj, pair_theta);
            float xi[D];
            for (int a = 0; a < D; ++a) xi[a] = normals.force[a][l];
            const bool i_first = Keyed ? ids_of[i] < ids_of[j] : i < j;
            heat[l] += fluctuation_term<D>(noise, i_first, xi, normals.heat[l], roots, r, r2, v, out);
          }
          if constexpr (Terms::diffusing)
            exchange[l] += exchange_term(f_over_didj, diffusivity, own_theta_n + theta_n_of[j], own_potential - potential_of[j]);
        } else {
          viscous_force<D>(f_over_didj, viscous, r2, r, v, out);
          drho[l] += continuity_term<D>(f, own_density * volume_of[j], r, v);  // rho_i m / rho_j
        }
        velocity_gradient_term<D>(f, r, v, g);
        for (int a = 0; a < D; ++a) force[a][l] += out[a];
        for (int c = 0; c < D * D; ++c) gradient[c][l] += g[c];
      }
    }
    for (int a = 0; a < D; ++a) accel_[a][i] = lane_sum(force[a]) / mass_;
    drho_[i] = lane_sum(drho);
    for (int c = 0; c < D * D; ++c) grad_[c][i] = lane_sum(gradient[c]) * own_volume;
    if constexpr (Terms::thermal) {
      spring_power_[i] = spring_power(i);  // from the gradient just summed
      heat_[i] = lane_sum(heat);
      for (int a = 0; a < D; ++a) nonconservative_force_[a][i] = lane_sum(force[a]) - lane_sum(isotropic[a]);
    }
    if constexpr (Terms::diffusing) number_rate_[i] = lane_sum(exchange);
  }
}

// Nearest-image separation r = r_i - r_j and velocity difference v = v_i - v_j; returns
// F(r_ij) (0 beyond r_c).
template <int D, class Terms>
inline double FluidParticlesOf<D, Terms>::pair_geometry(std::size_t i, std::size_t j, double* r, double* v, double& r2) const {
  for (int a = 0; a < D; ++a) {
    r[a] = r_[a][i] - r_[a][j];
    v[a] = v_[a][i] - v_[a][j];
  }
  box_.nearest_image<D>(r, v[0]);
  r2 = 0.0;
  for (int a = 0; a < D; ++a) r2 += r[a] * r[a];
  return r2 < kernel_.cutoff * kernel_.cutoff ? kernel_.gradient_factor(std::sqrt(r2)) : 0.0;
}

// The force of j on i: reversible (pressure and polymer, s = Pi_i/d_i^2 + Pi_j/d_j^2, and the
// artificial stress where the term set has it) and viscous (1/(d_i d_j) = V_i V_j). Symmetric
// in i and j bit for bit.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::pair_force(std::size_t i, std::size_t j, double f, double r2, const double* r, const double* v,
                                                   double* out) const {
  double s[packed_size<D>];
  for (int c = 0; c < packed_size<D>; ++c) s[c] = scaled_stress_[c][i] + scaled_stress_[c][j];
  if constexpr (Terms::artificial_stress) {
    const double weight = artificial_stress_weight(kernel_.value(std::sqrt(r2)) * inverse_spacing_kernel_);
    for (int c = 0; c < packed_size<D>; ++c) s[c] += weight * (artificial_stress_[c][i] + artificial_stress_[c][j]);
  }
  pressure_force<D>(f, s, r, out);
  viscous_force<D>(f * (volume_[i] * volume_[j]), parameters_.viscous, r2, r, v, out);
}

}  // namespace
}  // namespace qflow::particles
