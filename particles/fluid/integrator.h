#pragma once
// The integrator's stages (fluid.h): the kick K (v, rho, Q advection and the thermal model's
// heat), the relaxation O of the dumbbells (polymer/ stepper, noise keyed by polymer/noise.h)
// and the drift D (Lees–Edwards wrap, box.h), with the neighbour list's skin bookkeeping and
// the adiabatic change of temperature that follows the density pass.
#include <algorithm>
#include <array>
#include <cmath>
#include <variant>

#include "particles/adiabatic.h"
#include "particles/fluid/decomposition.h"
#include "particles/fluid/particles_of.h"
#include "polymer/noise.h"

namespace qflow::particles {
namespace {

// K: v, rho (evolved) and the advection of Q by kappa = (grad v)^T over a time h,
// Q <- (I + h kappa + h^2 kappa^2 / 2) Q; (grad v)_i of Eq. 28, or the imposed shear.
// Finitely extensible springs (FENE, Cohen) are advected inside the stepper instead
// (relax_dumbbells). The advection keeps theta_i (its spring energy is the polymer stress's
// work); then the thermal model heats the solvent (and exchanges dumbbells) with the rates of
// the last pass and the kick's energy balance (kick_balance).
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::kick(double h) {
  const std::size_t m = owned(), nd = advect_in_stepper_ ? 0 : parameters_.dumbbells;
  const bool evolve_density = parameters_.density == DensityForm::evolved;
  const bool imposed = parameters_.dumbbell_gradient == DumbbellGradient::imposed;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m; ++i) {
    double springs_before = 0.0;
    if constexpr (Terms::thermal) springs_before = gas_.polymer_energy * number_[i] * spring_energy(i);
    for (int a = 0; a < D; ++a) v_[a][i] += h * accel_[a][i];
    if (evolve_density) rho_[i] += h * drho_[i];
    double kappa[D][D];
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) kappa[a][b] = imposed ? 0.0 : h * grad_[b * D + a][i];
    if (imposed) kappa[0][1] = h * box_.shear_rate;  // kappa_xy = d_y v_x = gdot
    for (std::size_t k = 0; k < nd; ++k) {
      double q[D], kq[D], kkq[D];
      for (int a = 0; a < D; ++a) q[a] = q_[a][k * m + i];
      for (int a = 0; a < D; ++a) {
        kq[a] = 0.0;
        for (int b = 0; b < D; ++b) kq[a] += kappa[a][b] * q[b];
      }
      for (int a = 0; a < D; ++a) {
        kkq[a] = 0.0;
        for (int b = 0; b < D; ++b) kkq[a] += kappa[a][b] * kq[b];
      }
      for (int a = 0; a < D; ++a) q_[a][k * m + i] = q[a] + kq[a] + 0.5 * kkq[a];
    }
    if constexpr (Terms::thermal) {
      const double springs = spring_energy(i);
      heat_solvent(i, h, kick_balance(i, h, gas_.polymer_energy * number_[i] * springs - springs_before), springs);
    }
  }
  elapsed_since_pass_ += h;
}

// The energy the rates of the last pass miss over a kick of length h, put into particle
// i's solvent so that the kick conserves sum_i (m v^2/2 + E_i) exactly: the pass saw the
// velocities v_pass, the kick moves v at the mean velocity v_pass + a (elapsed + h/2), so
// the non-conservative forces (viscous, random, and the polymer's anisotropic stress: their
// work is rate-based, not a function of the positions) do h f_nc . a (elapsed + h/2) more
// work on the kinetic energy than the heat and spring power of the pass say; and the
// springs gain `springs_gained` rather than h P_i. Each is O(h) relative to the rates it
// corrects: the local physics is unchanged to first order, and the total energy is
// conserved by construction except for the conservative (Hamiltonian) part, which velocity
// Verlet conserves to second order.
template <int D, class Terms>
inline double FluidParticlesOf<D, Terms>::kick_balance(std::size_t i, double h, double springs_gained) const {
  double extra_work = 0.0;
  for (int a = 0; a < D; ++a) extra_work += nonconservative_force_[a][i] * accel_[a][i];
  extra_work *= h * (elapsed_since_pass_ + 0.5 * h);
  return h * spring_power_[i] - springs_gained - extra_work;
}

// The solvent's heat over a time h at fixed volume: viscous heating and conduction of the
// last pass, dS_i = heat_i / theta_i dt applied as the energy h heat_i (Eq. 43), and the
// kick's energy balance (kick_balance); with the
// exchange of dumbbells, h dN_i/dt at fixed E_i (MODEL.md section 4): the solvent pays the
// spring energy of the dumbbells that arrive (springs: spring_energy(i) as it stands).
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::heat_solvent(std::size_t i, double h, double balance, [[maybe_unused]] double springs) {
  double energy = h * heat_[i] + balance;
  if constexpr (Terms::diffusing) {
    const double arrived = h * number_rate_[i];
    energy -= gas_.polymer_energy * arrived * springs;
    number_[i] += arrived;
  }
  temperature_[i] += energy / gas_.heat_capacity;
}

// After the drift, with the new summed density: theta_i at fixed S_i and N_i, the
// reversible, adiabatic part. At fixed S and N, m c_v ln theta + (m R + eps_p N) ln V is
// constant (fluid.h), so theta <- theta (d_new / d_old)^((m R + eps_p N) / (m c_v)) exactly.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::expand_adiabatically(std::size_t i, double density_ratio) {
  if constexpr (Terms::thermal) {
    const double exponent = (gas_.gas_constant + gas_.polymer_energy * number_[i]) / gas_.heat_capacity;
    temperature_[i] *= power_near_one(density_ratio, exponent);
  }
}

// O: relaxation and noise of every dumbbell over the whole step (polymer/ stepper with
// kappa = 0; FENE, Cohen: with the particle's own kappa, the advection inside the semi-implicit
// step). Noise keyed (seed, dumbbell_increment, particle, dumbbell, step), of variance
// theta_i dt in the thermal model. There E_i is held fixed: the spring energy the relaxation
// and the noise release goes to the solvent (dE/dQ = 0), and the advection's work is added.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::relax_dumbbells() {
  const std::size_t m = owned(), nd = parameters_.dumbbells;
  if (nd == 0) return;
  if constexpr (Terms::thermal) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < m; ++i)
      released_[i] = gas_.polymer_energy * number_[i] * spring_energy(i) +
                     (advect_in_stepper_ ? parameters_.dt * spring_power_[i] : 0.0);
  }
  const std::size_t blocks_per_dumbbell = (m + block_size - 1) / block_size;
  const polymer::noise::Key key{parameters_.seed, polymer::noise::Stream::dumbbell_increment};
#pragma omp parallel
  {
    polymer::NoiseRows<D> noise(block_size);
    std::array<double*, D>& rows = noise.rows;
#pragma omp for schedule(static)
    for (std::size_t task = 0; task < nd * blocks_per_dumbbell; ++task) {
      const std::size_t k = task / blocks_per_dumbbell;
      const std::size_t first = (task % blocks_per_dumbbell) * block_size;
      polymer::DumbbellBlock<D> block;
      block.count = std::min(block_size, m - first);
      for (int a = 0; a < D; ++a) block.q[a] = q_[a].data() + k * m + first;
      draw_increments(key, k, first, block.count, rows.data());
      if constexpr (Terms::thermal)
        for (std::size_t l = 0; l < block.count; ++l)
          for (int a = 0; a < D; ++a) rows[a][l] *= std::sqrt(temperature_[first + l]);
      advance_dumbbells(block, rows.data(), first);
    }
  }
  if constexpr (Terms::thermal) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < m; ++i) {
      const double released = released_[i] - gas_.polymer_energy * number_[i] * spring_energy(i);
      temperature_[i] += released / gas_.heat_capacity;
    }
  }
}

// One stepper call for a block of particles [first, first + count) of one dumbbell index:
// the shared kappa = 0 stepper (Hookean), or per particle with its own kappa (FENE, Cohen).
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::advance_dumbbells(polymer::DumbbellBlock<D> block, double* const* rows, std::size_t first) const {
  if (!advect_in_stepper_) {
    std::visit([&](const auto& stepper) { stepper.advance(block, rows); }, stepper_);
    return;
  }
  for (std::size_t l = 0; l < block.count; ++l) {
    polymer::DumbbellBlock<D> one;
    one.count = 1;
    const double* xi[D];
    for (int a = 0; a < D; ++a) {
      one.q[a] = block.q[a] + l;
      xi[a] = rows[a] + l;
    }
    const auto stepper = polymer::make_stepper<D>(parameters_.integrator, advecting_gradient(first + l),
                                                  parameters_.spring, parameters_.dt);
    std::visit([&](const auto& s) { s.advance(one, xi); }, stepper);
  }
}

// The standard normals of dumbbell k at local particles [first, first + count) for this step:
// keyed (particle id, dumbbell), or, with shared noise, (field k) alone and the same at every
// particle (polymer/noise.h: particle_dumbbell, configuration_field).
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::draw_increments(polymer::noise::Key key, std::size_t k, std::size_t first, std::size_t count,
                                                        double* const* rows) const {
  if (parameters_.dumbbell_noise == DumbbellNoise::none) {
    for (int a = 0; a < D; ++a) std::fill(rows[a], rows[a] + count, 0.0);
    return;
  }
  if (parameters_.dumbbell_noise == DumbbellNoise::independent) {
    // Keyed by the particles' global ids: over ranks (fluid/decomposition.h) a block of the
    // brick's particles is drawn in runs of consecutive ids, the same normals as on one process.
    for (std::size_t run = 0, length = 0; run < count; run += length) {
      for (length = 1; run + length < count && id(first + run + length) == id(first + run) + length;) ++length;
      const auto draw = polymer::noise::particle_dumbbell(id(first + run), static_cast<std::uint32_t>(k));
      double* out[D];
      for (int a = 0; a < D; ++a) out[a] = rows[a] + run;
      polymer::noise::standard_normals(key, draw.index, draw.sub_index, steps_taken_, length, D, out);
    }
    return;
  }
  const auto draw = polymer::noise::configuration_field(static_cast<std::uint32_t>(k));
  for (int a = 0; a < D; ++a)
    std::fill(rows[a], rows[a] + count,
              polymer::noise::standard_normal(key, draw.index, draw.sub_index, steps_taken_, a));
}

// D: r += h v; the Lees–Edwards offset advances, then particles leaving through y are
// re-inserted shifted by the offset with v_x -/+ gdot L (box.h), x and z wrap periodically.
// The largest displacement since the list was built comes out of the same pass (one
// parallel region fewer per step for list_expired).
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::drift(double h) {
  box_.advance(h);
  time_since_build_ += h;
  const std::size_t m = owned();
  const double length = box_.length;
  double largest2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : largest2)
  for (std::size_t i = 0; i < m; ++i) {
    displacement_[0][i] += h * (v_[0][i] - streaming_velocity(r_[1][i]));
    for (int a = 1; a < D; ++a) displacement_[a][i] += h * v_[a][i];
    double d2 = 0.0;
    for (int a = 0; a < D; ++a) d2 += displacement_[a][i] * displacement_[a][i];
    largest2 = std::max(largest2, d2);
    for (int a = 0; a < D; ++a) r_[a][i] += h * v_[a][i];
    if (r_[1][i] >= length) {
      r_[1][i] -= length;
      r_[0][i] -= box_.offset;
      v_[0][i] -= box_.boundary_speed();
    } else if (r_[1][i] < 0.0) {
      r_[1][i] += length;
      r_[0][i] += box_.offset;
      v_[0][i] += box_.boundary_speed();
    }
    for (int a = 0; a < D; ++a) {
      r_[a][i] -= length * std::floor(r_[a][i] / length);
      if (r_[a][i] >= length) r_[a][i] -= length;
    }
  }
  if (decomposed()) {  // the same rebuild on every rank
    const Stopwatch watch(times_.halo_s);
    largest2 = team_.max(largest2);
  }
  largest_displacement2_ = largest2;
}

template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::rebuild_list() {
  if (decomposed()) {  // fluid/decomposition.h: the brick's particles now, and its ghosts
    migrate();
    push_ghosts();
  }
  list_.build(r_, box_, parameters_.list_radius(), owned());
  size_pair_arrays();
  for (int a = 0; a < D; ++a) std::fill(displacement_[a].begin(), displacement_[a].end(), 0.0);
  time_since_build_ = 0.0;
  ++list_builds_;
}

// The list stays valid while no pair can have come from beyond the list radius to within
// r_c: each particle moved by its displacement relative to the streaming flow (tracked in
// displacement_; its largest length found by the last drift), plus the shear of the
// streaming flow across a pair, |gdot| radius t.
template <int D, class Terms>
inline bool FluidParticlesOf<D, Terms>::list_expired() const {
  const double radius = list_.radius();
  const double shear = std::abs(box_.shear_rate) * radius * time_since_build_;
  return 2.0 * std::sqrt(largest_displacement2_) + shear >= radius - parameters_.cutoff;
}

}  // namespace
}  // namespace qflow::particles
