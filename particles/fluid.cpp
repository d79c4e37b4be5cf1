#include "particles/fluid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "particles/adiabatic.h"
#include "particles/in_range.h"
#include "particles/kernel.h"
#include "particles/neighbours.h"
#include "particles/refusal.h"
#include "particles/thermal_noise.h"
#include "polymer/ensemble.h"
#include "polymer/noise.h"

namespace qflow::particles {

// ---- Viscous coefficients (MODEL.md section 9) -----------------------------------------------

ViscousCoefficients stated_viscous_coefficients(int dimension, double eta, double zeta_b) {
  const double d = dimension;
  return {(d + 2.0) * eta / d - zeta_b, (d + 2.0) * (zeta_b + (d - 2.0) * eta / d)};
}

ViscousCoefficients paper_viscous_coefficients(double eta) { return {5.0 * eta / 3.0, 5.0 * eta / 3.0}; }

double shear_viscosity(int dimension, ViscousCoefficients c) {
  return 0.5 * (c.a + c.b / (dimension + 2.0));
}

double bulk_viscosity(int dimension, ViscousCoefficients c) {
  return c.b / (dimension + 2.0) - shear_viscosity(dimension, c) * (1.0 - 2.0 / dimension);
}

// ---- Parameters, limits, validation ----------------------------------------------------------

std::size_t FluidParticleParameters::particles() const {
  std::size_t m = 1;
  for (int a = 0; a < dimension; ++a) m *= particles_per_side;
  return m;
}

std::size_t FluidParticleParameters::fluid_particles() const {
  return Walls(walls, particles_per_side, dimension, 1.0).fluid_count();
}

double FluidParticleParameters::list_radius() const {
  return std::min((1.0 + skin) * cutoff, 1.0 / 3.0);
}

double TimeStepLimits::limit() const { return std::min({sound, viscous, flow, relaxation, conduction, diffusion}); }

std::string TimeStepLimits::binding() const {
  const double l = limit();
  if (l == sound) return "sound speed";
  if (l == viscous) return "viscous diffusion";
  if (l == flow) return "Q advection by the shear rate";
  if (l == conduction) return "heat conduction";
  if (l == diffusion) return "polymer diffusion";
  return "dumbbell relaxation";
}

TimeStepLimits time_step_limits(const FluidParticleParameters& p) {
  const double sound_speed = std::sqrt(p.sound_speed_squared);
  const double rate = std::abs(p.shear_rate);
  TimeStepLimits limits;
  limits.sound = 0.25 * p.cutoff / (sound_speed + rate * p.cutoff);
  const double viscosity = p.viscous.a + p.viscous.b;
  limits.viscous = viscosity > 0.0 ? p.cutoff * p.cutoff / (32.0 * viscosity) : INFINITY;
  limits.flow = rate > 0.0 ? 0.1 / rate : INFINITY;
  limits.relaxation = p.dumbbells > 0 ? 0.1 : INFINITY;
  if (p.thermal.energy == EnergyEquation::ideal_gas) {
    const double gamma = p.thermal.heat_capacity_ratio;
    const double adiabatic_sound_speed = std::sqrt(gamma * p.sound_speed_squared);
    limits.sound = 0.25 * p.cutoff / (adiabatic_sound_speed + rate * p.cutoff);
    const double heat_capacity = p.sound_speed_squared / (gamma - 1.0);  // c_v, rho0 = 1
    const double chi = p.thermal.conductivity / heat_capacity;
    limits.conduction = chi > 0.0 ? p.cutoff * p.cutoff / (32.0 * chi) : INFINITY;
    const double diffusivity = p.thermal.polymer_diffusivity;
    limits.diffusion = diffusivity > 0.0 ? p.cutoff * p.cutoff / (32.0 * diffusivity) : INFINITY;
  }
  return limits;
}

namespace {

using detail::number;
using detail::refuse;

// The thermal model's parameters (ThermalParameters), and the isothermal system's refusal of
// them: a key of the thermal model set on an isothermal fluid would silently do nothing.
void validate_thermal(const FluidParticleParameters& p) {
  const ThermalParameters& t = p.thermal;
  if (t.energy == EnergyEquation::isothermal) {
    if (t.conductivity != 0.0 || t.polymer_diffusivity != 0.0 || t.fluctuations || t.temperature_mode != 0.0 ||
        t.dumbbell_number_mode != 0.0)
      refuse("conductivity, polymer diffusivity, thermal fluctuations and initial modes need the "
             "non-isothermal model (energy equation ideal_gas)");
    return;
  }
  if (p.density != DensityForm::summed)
    refuse("the non-isothermal model needs the summed density (Eq. 1) every step: its reversible part "
           "then conserves energy and keeps each particle's entropy (set density = summed)");
  if (p.walls.enabled()) refuse("walls are not available in the non-isothermal model (isothermal only)");
  if (!(t.heat_capacity_ratio > 1.0) || !std::isfinite(t.heat_capacity_ratio))
    refuse("heat capacity ratio gamma = c_p/c_v must be > 1, got " + number(t.heat_capacity_ratio));
  if (!(t.conductivity >= 0.0) || !std::isfinite(t.conductivity))
    refuse("conductivity kappa_T must be >= 0, got " + number(t.conductivity));
  if (!(t.polymer_diffusivity >= 0.0) || !std::isfinite(t.polymer_diffusivity))
    refuse("polymer diffusivity D_p must be >= 0, got " + number(t.polymer_diffusivity));
  if ((t.polymer_diffusivity > 0.0 || t.dumbbell_number_mode != 0.0) && p.dumbbells != 1)
    refuse("a varying dumbbell number (polymer diffusion, dumbbell-number mode) is Model B: one Q per "
           "particle (dumbbells = 1), got " + number(p.dumbbells));
  if (!(t.molecules_per_particle > 0.0) || !std::isfinite(t.molecules_per_particle))
    refuse("molecules per particle must be > 0, got " + number(t.molecules_per_particle));
  if (!(std::abs(t.temperature_mode) < 1.0) || !(std::abs(t.dumbbell_number_mode) < 1.0))
    refuse("mode amplitudes must lie in (-1, 1), got temperature " + number(t.temperature_mode) +
           ", dumbbell number " + number(t.dumbbell_number_mode));
  if (t.mode_number < 1) refuse("mode number must be >= 1, got " + number(t.mode_number));
}

}  // namespace

void validate(const FluidParticleParameters& p) {
  if (p.dimension != 2 && p.dimension != 3) refuse("dimension must be 2 or 3, got " + number(p.dimension));
  if (p.particles_per_side < 3) refuse("at least 3 particles per side are needed, got " + number(p.particles_per_side));
  if (static_cast<double>(p.particles()) * std::max<std::size_t>(p.dumbbells, 1) > 4294967295.0)
    refuse("particles x dumbbells must stay below 2^32 (the noise index)");
  if (!(p.cutoff > 0.0) || !(p.cutoff <= 1.0 / 3.0))
    refuse("cutoff r_c = " + number(p.cutoff) + " L0: must be > 0 and at most L0/3 (the nearest image "
           "and the cell stencil need r_c well below half the box)");
  const double ball = p.dimension == 2 ? M_PI * p.cutoff * p.cutoff
                                       : 4.0 / 3.0 * M_PI * p.cutoff * p.cutoff * p.cutoff;
  const double neighbours = ball * static_cast<double>(p.particles());
  if (neighbours < 20.0)
    refuse("cutoff r_c = " + number(p.cutoff) + " L0 holds " + number(neighbours) + " particles of " +
           number(p.particles()) + ": at least 20 are needed (raise the cutoff or the particle count)");
  if (!(p.skin >= 0.0) || !std::isfinite(p.skin)) refuse("skin must be >= 0, got " + number(p.skin));
  if (!(p.placement_disorder >= 0.0) || !(p.placement_disorder < 1.0))
    refuse("placement disorder must be in [0, 1) lattice spacings, got " + number(p.placement_disorder));
  if (!(p.sound_speed_squared > 0.0) || !std::isfinite(p.sound_speed_squared))
    refuse("C5 (squared sound speed) must be positive, got " + number(p.sound_speed_squared));
  if (!(p.viscous.a >= 0.0) || !(p.viscous.b >= 0.0) || !std::isfinite(p.viscous.a + p.viscous.b))
    refuse("viscous coefficients must be >= 0, got a = " + number(p.viscous.a) + ", b = " + number(p.viscous.b) +
           " (a bulk viscosity above (D+2) eta / D makes a negative)");
  if (!(p.polymer_stress_scale >= 0.0) || !std::isfinite(p.polymer_stress_scale))
    refuse("C3 (polymer stress scale) must be >= 0, got " + number(p.polymer_stress_scale));
  if (!std::isfinite(p.shear_rate)) refuse("shear rate must be finite");
  validate_walls(p.walls, p.particles_per_side, p.cutoff, p.shear_rate, p.placement_disorder);
  validate_thermal(p);
  const TimeStepLimits limits = time_step_limits(p);
  if (!(p.dt > 0.0) || p.dt > limits.limit())
    refuse("time step dt = " + number(p.dt) + " lambda_H: must be > 0 and at most " + number(limits.limit()) +
           " (limit set by the " + limits.binding() + "; sound " + number(limits.sound) + ", viscous " +
           number(limits.viscous) + ", flow " + number(limits.flow) + ", relaxation " +
           number(limits.relaxation) + ", conduction " + number(limits.conduction) + ", diffusion " +
           number(limits.diffusion) + ")");
}

namespace {

// Index of the symmetric-tensor component (a, b) in packed storage (xx, xy, [xz,] yy, [yz,] zz).
template <int D>
constexpr int packed(int a, int b) {
  if (a > b) std::swap(a, b);
  if constexpr (D == 2) return a == 0 ? b : 2;
  else return a == 0 ? b : (a == 1 ? 2 + b : 5);
}

template <int D>
constexpr int packed_size = D * (D + 1) / 2;

// ---- The pair terms, one physical term each; r = r_i - r_j, v = v_i - v_j (nearest image) ----

// Continuity, MODEL.md section 5: the contribution of j to d rho_i / dt is
// -rho_i (m / rho_j) F_ij (v_ij . r_ij).
template <int D>
inline double continuity_term(double f, double rho_i_over_rho_j_mass, const double* r, const double* v) {
  double rv = 0.0;
  for (int a = 0; a < D; ++a) rv += r[a] * v[a];
  return -rho_i_over_rho_j_mass * f * rv;
}

// Reversible force of Eq. 43 with the isothermal Pi of MODEL.md section 5:
// [Pi_i/d_i^2 + Pi_j/d_j^2] . omega_ij, s = Pi_i/d_i^2 + Pi_j/d_j^2 packed.
template <int D>
inline void pressure_force(double f, const double* s, const double* r, double* out) {
  for (int a = 0; a < D; ++a) {
    double sr = 0.0;
    for (int b = 0; b < D; ++b) sr += s[packed<D>(a, b)] * r[b];
    out[a] += f * sr;
  }
}

// Viscous force, MODEL.md section 9 (Eq. 43 with 5 eta/3 generalised to a, b):
// -F_ij/(d_i d_j) [a v_ij + b e_ij (e_ij . v_ij)].
template <int D>
inline void viscous_force(double f_over_didj, ViscousCoefficients c, double r2, const double* r,
                          const double* v, double* out) {
  double rv = 0.0;
  for (int a = 0; a < D; ++a) rv += r[a] * v[a];
  // b = 0 (the stated 2D solvent without bulk viscosity) skips the division by r^2: the
  // test is loop invariant, so it costs no misprediction, and the sum is the same bits.
  const double longitudinal = c.b != 0.0 ? c.b * rv / r2 : 0.0;
  for (int a = 0; a < D; ++a) out[a] -= f_over_didj * (c.a * v[a] + longitudinal * r[a]);
}

// Velocity gradient, Eq. 28: (grad v)_ab += F_ij r_a v_b (divided by d_i once summed).
template <int D>
inline void velocity_gradient_term(double f, const double* r, const double* v, double* g) {
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) g[a * D + b] += f * r[a] * v[b];
}

// Viscous heating, Eq. 43 (the energy equation): the half of the viscous pair work that
// goes to i, (1/2) F_ij/(d_i d_j) [a v_ij^2 + b (e_ij . v_ij)^2] = -(1/2) v_ij . f_ij, with
// f_ij the viscous force of j on i.
template <int D>
inline double viscous_heating_term(const double* v, const double* viscous_force) {
  double work = 0.0;
  for (int a = 0; a < D; ++a) work += v[a] * viscous_force[a];
  return -0.5 * work;
}

// Heat conduction, Eq. 43: -2 kappa_T F_ij/(d_i d_j) (T_i - T_j).
inline double conduction_term(double f_over_didj, double conductivity, double theta_i_minus_j) {
  return -2.0 * conductivity * f_over_didj * theta_i_minus_j;
}

// Dumbbell exchange, MODEL.md section 4 (Eq. 53 with Appendix E corrected):
// -F_ij/(d_i d_j) D_p (theta_i n_i + theta_j n_j) (mu_i/(k_B T_i) - mu_j/(k_B T_j)).
inline double exchange_term(double f_over_didj, double diffusivity, double theta_n_sum, double potential_i_minus_j) {
  return -f_over_didj * diffusivity * theta_n_sum * potential_i_minus_j;
}

// Thermal fluctuations (docs/THERMAL_NOISE.md; particles/thermal_noise.h): the SDPD random
// force of pair (i, j), added to out, and the energy rate that it and the pair's random heat
// give i (the same numbers for j, the force and heat with the opposite sign), from the pair's
// normals xi (D) and eta and the amplitudes' roots (thermal_noise::pair_roots). Always inlined:
// a call would keep GCC from vectorising the pair loop's lanes.
template <int D>
[[gnu::always_inline]] inline double fluctuation_term(const thermal_noise::Amplitudes& c, bool i_first, const float* xi,
                                                      float eta, thermal_noise::PairRoots roots, const double* r,
                                                      double r2, const double* v, double* out) {
  double f[D];
  thermal_noise::random_force<D>(c, i_first, roots, r, r2, xi, f);
  for (int a = 0; a < D; ++a) out[a] += f[a];
  return thermal_noise::noise_power<D>(v, f, thermal_noise::random_heat(c, i_first, roots, eta));
}

// Which terms a fluid carries, fixed at compile time: a scene pays nothing for the terms it
// leaves off (no per-pair branch, no state). Isothermal: the seed paper's Sec. VII system.
// NonIsothermal: the GENERIC model of fluid.h (ThermalParameters), with or without the
// dumbbell-number exchange, with or without thermal fluctuations.
struct Isothermal {
  static constexpr bool thermal = false, diffusing = false, fluctuating = false;
};
template <bool Diffusing, bool Fluctuating>
struct NonIsothermal {
  static constexpr bool thermal = true, diffusing = Diffusing, fluctuating = Fluctuating;
};

// The ideal-gas solvent with dumbbells of fluid.h (ThermalParameters), per particle:
// S = m c_v ln theta + m R ln(V/V0) + eps_p N (1 - ln(N d/d0)) (Eq. 4/44, exact form);
// E = m c_v theta + eps_p N <V_d/kT0>.
struct IdealGasParticle {
  double heat_capacity = 0.0;   // m c_v
  double gas_constant = 0.0;    // m R = m C5
  double polymer_energy = 0.0;  // eps_p = C3 m
  double mean_density = 0.0;    // d0 = M

  double mixing_entropy(double volume, double number) const {
    return number > 0.0 ? polymer_energy * number * (1.0 - std::log(number / (volume * mean_density))) : 0.0;
  }
  double entropy(double theta, double volume, double number) const {
    return heat_capacity * std::log(theta) + gas_constant * std::log(volume * mean_density) +
           mixing_entropy(volume, number);
  }
};

template <int D, class Terms>
class FluidParticlesOf final : public FluidParticles {
 public:
  explicit FluidParticlesOf(const FluidParticleParameters& p)
      : FluidParticles(p), kernel_(p.cutoff), mass_(1.0 / static_cast<double>(p.particles())),
        stepper_(polymer::make_stepper<D>(p.integrator, polymer::Tensor<D>::Zero(), p.spring, p.dt)),
        advect_in_stepper_(p.spring.law != polymer::SpringLaw::hookean) {
    box_.length = 1.0;
    box_.shear_rate = p.shear_rate;
    walls_ = Walls(p.walls, p.particles_per_side, D, box_.length);
    const std::size_t m = p.particles();
    for (int a = 0; a < D; ++a) {
      r_[a].resize(m);
      v_[a].resize(m);
      accel_[a].assign(m, 0.0);
      displacement_[a].assign(m, 0.0);
      q_[a].resize(m * p.dumbbells);
    }
    rho_.resize(m);
    drho_.assign(m, 0.0);
    if constexpr (Terms::thermal) {
      const double gamma = p.thermal.heat_capacity_ratio;
      gas_.heat_capacity = mass_ * p.sound_speed_squared / (gamma - 1.0);
      gas_.gas_constant = mass_ * p.sound_speed_squared;
      gas_.polymer_energy = p.dumbbells > 0 ? p.polymer_stress_scale * mass_ : 0.0;
      gas_.mean_density = static_cast<double>(m);
      temperature_.assign(m, 1.0);
      heat_.assign(m, 0.0);
      released_.assign(m, 0.0);
      scaled_pressure_.assign(m, 0.0);
      spring_power_.assign(m, 0.0);
      for (auto& f : nonconservative_force_) f.assign(m, 0.0);
      number_.assign(m, 1.0);
      if constexpr (Terms::diffusing) {
        number_rate_.assign(m, 0.0);
        exchange_potential_.assign(m, 0.0);
        theta_n_.assign(m, 0.0);
      }
      if constexpr (Terms::fluctuating) {  // k_B = C5 m / molecules_per_particle (fluid.h)
        const double boltzmann = gas_.gas_constant / p.thermal.molecules_per_particle;
        noise_ = thermal_noise::amplitudes(boltzmann, gas_.heat_capacity, p.thermal.conductivity, p.viscous.a,
                                           p.viscous.b, p.dt, p.seed);
      }
    }
    volume_.assign(m, 0.0);
    for (auto& g : grad_) g.assign(m, 0.0);
    for (auto& s : scaled_stress_) s.assign(m, 0.0);
    place_on_lattice();
    draw_equilibrium_dumbbells();
    rebuild_list();
    sum_density(particles());
    if constexpr (Terms::thermal) set_initial_thermal_state();
    evaluate_rates();
  }

  void step() override {
    kick(0.5 * parameters_.dt);
    relax_dumbbells();
    drift(parameters_.dt);
    if (list_expired()) rebuild_list();
    if (parameters_.density == DensityForm::summed) sum_density(fluid_particles(), Terms::thermal);
    ++steps_taken_;  // the pass of step n + 1 keys its thermal noise by n + 1 (the first, by 0)
    evaluate_rates();
    kick(0.5 * parameters_.dt);
  }

  void refresh() override {
    rebuild_list();
    if constexpr (Terms::thermal) sum_density(fluid_particles());  // the same density; selects the pairs in r_c
    evaluate_rates();
  }

  // Over the fluid particles (the first `fluid`; walls.h); m is the stride of the Q arrays.
  FluidMoments moments() const override {
    const std::size_t m = particles(), fluid = fluid_particles(), nd = parameters_.dumbbells;
    const std::size_t blocks = (fluid + block_size - 1) / block_size;
    std::vector<FluidMoments> partial(blocks);
#pragma omp parallel for schedule(static)
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      FluidMoments sum;
      sum.finite = true;
      sum.mean_temperature = 0.0;
      for (std::size_t i = blk * block_size; i < std::min(fluid, (blk + 1) * block_size); ++i) {
        double v2 = 0.0;
        for (int a = 0; a < D; ++a) {
          sum.momentum[a] += mass_ * v_[a][i];
          v2 += v_[a][i] * v_[a][i];
        }
        sum.kinetic_energy += 0.5 * mass_ * v2;
        const double peculiar_x = v_[0][i] - streaming_velocity(r_[1][i]);
        sum.peculiar_kinetic_energy += 0.5 * mass_ * (v2 - v_[0][i] * v_[0][i] + peculiar_x * peculiar_x);
        sum.shear_gradient_spread += grad_[D][i] * grad_[D][i];  // sum of squares of d_y v_x here
        sum.mean_density += rho_[i];
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) sum.velocity_gradient(a, b) += grad_[a * D + b][i];
        for (std::size_t k = 0; k < nd; ++k)
          for (int a = 0; a < D; ++a)
            for (int b = 0; b < D; ++b) sum.conformation(a, b) += q_[a][k * m + i] * q_[b][k * m + i];
        sum.extra_stress += particle_polymer_stress(i);
        if constexpr (Terms::thermal) {  // sums here: the temperature's first and second moments
          const double wave = std::cos(mode_wavenumber() * r_[0][i]);
          sum.entropy += entropy(i);
          sum.internal_energy += internal_energy(i);
          sum.dumbbell_number += number_[i];
          sum.mean_temperature += temperature_[i];
          sum.temperature_variance += temperature_[i] * temperature_[i];
          sum.temperature_mode += temperature_[i] * wave;
          sum.dumbbell_number_mode += number_[i] * wave;
          sum.temperature_mode_cosines += wave;
        }
      }
      partial[blk] = sum;
    }
    FluidMoments total;
    total.mean_temperature = 0.0;
    for (const auto& p : partial) {  // fixed order: the same bits at any thread count
      total.extra_stress += p.extra_stress;
      total.entropy += p.entropy;
      total.internal_energy += p.internal_energy;
      total.dumbbell_number += p.dumbbell_number;
      total.mean_temperature += p.mean_temperature;
      total.temperature_variance += p.temperature_variance;
      total.temperature_mode += p.temperature_mode;
      total.dumbbell_number_mode += p.dumbbell_number_mode;
      total.temperature_mode_cosines += p.temperature_mode_cosines;
      total.momentum += p.momentum;
      total.kinetic_energy += p.kinetic_energy;
      total.peculiar_kinetic_energy += p.peculiar_kinetic_energy;
      total.shear_gradient_spread += p.shear_gradient_spread;
      total.conformation += p.conformation;
      total.mean_density += p.mean_density;
      total.velocity_gradient += p.velocity_gradient;
    }
    total.mean_density /= static_cast<double>(fluid);
    total.extra_stress /= static_cast<double>(fluid);
    total.total_energy = total.kinetic_energy + total.internal_energy;
    if constexpr (Terms::thermal) {
      const double count = static_cast<double>(fluid);
      total.mean_temperature /= count;
      total.temperature_variance =
          std::max(0.0, total.temperature_variance / count - total.mean_temperature * total.mean_temperature);
      // (2/M) sum_i (theta_i - <theta>) cos(k x_i): the mean subtracted, since the particles of
      // an entropy mode are not uniform in x (sum_i cos(k x_i) is not 0).
      const double cosines = total.temperature_mode_cosines;
      total.temperature_mode = 2.0 / count * (total.temperature_mode - total.mean_temperature * cosines);
      total.dumbbell_number_mode = 2.0 / count * (total.dumbbell_number_mode - total.dumbbell_number / count * cosines);
    } else {
      total.mean_temperature = 1.0;
      total.dumbbell_number = static_cast<double>(fluid);
    }
    total.velocity_gradient /= static_cast<double>(fluid);
    const double mean_shear = total.velocity_gradient(1, 0);
    total.shear_gradient_spread =
        std::sqrt(std::max(0.0, total.shear_gradient_spread / static_cast<double>(fluid) - mean_shear * mean_shear));
    if (nd > 0) total.conformation /= static_cast<double>(fluid * nd);
    total.finite = total.momentum.allFinite() && std::isfinite(total.kinetic_energy) &&
                   total.conformation.allFinite() && std::isfinite(total.mean_density) &&
                   std::isfinite(total.entropy) && std::isfinite(total.internal_energy);
    return total;
  }

  Eigen::Matrix3d pressure_tensor() const override {
    const std::size_t m = particles();
    const std::size_t blocks = (m + block_size - 1) / block_size;
    std::vector<Eigen::Matrix3d> partial(blocks, Eigen::Matrix3d::Zero());
#pragma omp parallel for schedule(static)
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
      for (std::size_t i = blk * block_size; i < std::min(m, (blk + 1) * block_size); ++i) {
        double peculiar[D];
        for (int a = 0; a < D; ++a) peculiar[a] = v_[a][i];
        peculiar[0] -= streaming_velocity(r_[1][i]);
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) sum(a, b) += mass_ * peculiar[a] * peculiar[b];
        const std::uint32_t* list = list_.begin(i);
        for (std::size_t k = 0; k < list_.size(i); ++k) {
          double r[D], v[D], f[D] = {};
          double r2;
          const double w = pair_geometry(i, list[k], r, v, r2);
          if (w == 0.0) continue;
          pair_force(i, list[k], w, r2, r, v, f);
          for (int a = 0; a < D; ++a)
            for (int b = 0; b < D; ++b) sum(a, b) += 0.5 * r[a] * f[b];
        }
      }
      partial[blk] = sum;
    }
    Eigen::Matrix3d total = Eigen::Matrix3d::Zero();
    for (const auto& p : partial) total += p;
    return total;  // V = L0^D = 1
  }

  // Isothermal: tau_i = C3 (<f(Q) Q Q>_i - I); thermal: C3 rho_i N_i (<f(Q) Q Q>_i - theta_i I)
  // (Pi_i = P_s I - tau_i; fluid.h).
  Eigen::Matrix3d particle_polymer_stress(std::size_t i) const override {
    Eigen::Matrix3d tau = Eigen::Matrix3d::Zero();
    const std::size_t m = particles(), nd = parameters_.dumbbells;
    if (nd == 0 || i >= fluid_particles()) return tau;  // wall particles carry no polymer (walls.h)
    for (std::size_t k = 0; k < nd; ++k) {
      const double factor = spring_factor(i, k);
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) tau(a, b) += factor * q_[a][k * m + i] * q_[b][k * m + i];
    }
    tau /= static_cast<double>(nd);
    double scale = parameters_.polymer_stress_scale, kT = 1.0;
    if constexpr (Terms::thermal) {
      scale *= rho_[i] * number_[i];
      kT = temperature_[i];
    }
    for (int a = 0; a < D; ++a) tau(a, a) -= kT;
    return scale * tau;
  }

  std::vector<Eigen::Vector3d> polymer_forces() const override {
    const std::size_t m = particles(), fluid = fluid_particles();
    std::vector<Eigen::Matrix3d> tau(m);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < m; ++i) tau[i] = particle_polymer_stress(i);
    std::vector<Eigen::Vector3d> force(fluid, Eigen::Vector3d::Zero());
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < fluid; ++i) {
      const std::uint32_t* list = list_.begin(i);
      for (std::size_t k = 0; k < list_.size(i); ++k) {
        const std::uint32_t j = list[k];
        double r[D], v[D], r2;
        const double f = pair_geometry(i, j, r, v, r2);
        // A wall particle carries its fluid partner's extra stress (particles/walls.h).
        const Eigen::Matrix3d s = tau[i] * (volume_[i] * volume_[i]) + (j < fluid ? tau[j] : tau[i]) * (volume_[j] * volume_[j]);
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) force[i][a] -= s(a, b) * f * r[b];
      }
    }
    return force;
  }

  std::vector<double> velocity_profile(std::size_t bins) const override {
    std::vector<double> sum(bins, 0.0), count(bins, 0.0);
    for (std::size_t i = 0; i < fluid_particles(); ++i) {
      const std::size_t bin = std::min(bins - 1, static_cast<std::size_t>(r_[1][i] * bins));
      sum[bin] += v_[0][i];
      count[bin] += 1.0;
    }
    for (std::size_t b = 0; b < bins; ++b) sum[b] = count[b] > 0 ? sum[b] / count[b] : NAN;
    return sum;
  }

  double position(std::size_t i, int a) const override { return r_[a][i]; }
  double velocity(std::size_t i, int a) const override { return v_[a][i]; }
  double density(std::size_t i) const override { return rho_[i]; }
  double temperature(std::size_t i) const override {
    if constexpr (Terms::thermal) return temperature_[i];
    return 1.0;
  }
  double entropy(std::size_t i) const override {
    if constexpr (Terms::thermal) return gas_.entropy(temperature_[i], particle_volume(i), number_[i]);
    return 0.0;
  }
  // E_i = m c_v theta_i + eps_p N_i <V_d/kT0>_i (fluid.h).
  double internal_energy(std::size_t i) const override {
    if constexpr (Terms::thermal) return gas_.heat_capacity * temperature_[i] + gas_.polymer_energy * number_[i] * spring_energy(i);
    return 0.0;
  }
  double dumbbell_number(std::size_t i) const override {
    if constexpr (Terms::thermal) return number_[i];
    return 1.0;
  }
  void set_elongation(std::size_t i, std::size_t k, int a, double value) override { q_[a][k * particles() + i] = value; }
  double elongation(std::size_t i, std::size_t k, int a) const override { return q_[a][k * particles() + i]; }
  void set_velocity(std::size_t i, int a, double value) override { v_[a][i] = value; }
  void set_density(std::size_t i, double value) override { rho_[i] = value; }
  double force(std::size_t i, int a) const override { return mass_ * accel_[a][i]; }
  double wall_force(int wall, int a) const override { return walls_.wall_force(wall, a); }

  FluidCheckpoint checkpoint() const override {
    FluidCheckpoint c;
    for (const auto& [name, array] : named_arrays(this)) c.arrays[name] = *array;
    const auto& offsets = list_.row_offsets();
    const auto& indices = list_.row_indices();
    c.arrays["list_offsets"].assign(offsets.begin(), offsets.end());  // below 2^53: exact in double
    c.arrays["list_indices"].assign(indices.begin(), indices.end());
    c.steps = steps_taken_;
    c.list_builds = list_builds_;
    c.offset = box_.offset;
    c.time_since_build = time_since_build_;
    c.list_radius = list_.radius();
    return c;
  }

  void restore(const FluidCheckpoint& c) override {
    auto array = [&](const std::string& name, std::size_t length) -> const std::vector<double>& {
      const auto found = c.arrays.find(name);
      if (found == c.arrays.end()) throw std::invalid_argument("checkpoint: no array '" + name + "'");
      if (length > 0 && found->second.size() != length) {
        throw std::invalid_argument("checkpoint: array '" + name + "' has " + std::to_string(found->second.size()) +
                                    " values, the fluid needs " + std::to_string(length));
      }
      return found->second;
    };
    for (const auto& [name, target] : named_arrays(this)) *target = array(name, target->size());
    const auto& offsets = array("list_offsets", particles() + 1);
    const auto& indices = array("list_indices", 0);
    list_.restore(c.list_radius, std::vector<std::size_t>(offsets.begin(), offsets.end()),
                  std::vector<std::uint32_t>(indices.begin(), indices.end()));
    size_pair_arrays();
    steps_taken_ = c.steps;
    list_builds_ = c.list_builds;
    box_.offset = c.offset;
    time_since_build_ = c.time_since_build;
    elapsed_since_pass_ = 0.5 * parameters_.dt;  // between steps: the half kick after the pass is done
  }

  std::size_t neighbour_pairs() const override { return list_.pairs(); }
  std::uint64_t list_builds() const override { return list_builds_; }
  const Box& box() const override { return box_; }

  std::size_t state_bytes() const override {
    std::size_t doubles = rho_.capacity() + drho_.capacity() + volume_.capacity() +
                          temperature_.capacity() + heat_.capacity() + number_.capacity() +
                          number_rate_.capacity() + exchange_potential_.capacity() + theta_n_.capacity();
    for (int a = 0; a < D; ++a)
      doubles += r_[a].capacity() + v_[a].capacity() + accel_[a].capacity() + displacement_[a].capacity() +
                 q_[a].capacity();
    for (const auto& g : grad_) doubles += g.capacity();
    for (const auto& s : scaled_stress_) doubles += s.capacity();
    doubles += in_range_gradient_.capacity();
    const std::size_t words = in_range_.capacity() + in_range_count_.capacity();
    return doubles * sizeof(double) + words * sizeof(std::uint32_t) + list_.bytes();
  }

 private:
  // The imposed streaming velocity gdot (y - L0/2) of the Lees–Edwards box.
  double streaming_velocity(double y) const { return box_.shear_rate * (y - 0.5 * box_.length); }

  // Every per-particle array of the state and of the last pass, by name (checkpoints).
  // Self is FluidParticlesOf or its const: one table for writing and for reading back.
  template <class Self>
  static auto named_arrays(Self* self) {
    using Array = std::conditional_t<std::is_const_v<Self>, const std::vector<double>, std::vector<double>>;
    std::vector<std::pair<std::string, Array*>> named;
    const char* axis[] = {"x", "y", "z"};
    for (int a = 0; a < D; ++a) {
      named.emplace_back(std::string("position_") + axis[a], &self->r_[a]);
      named.emplace_back(std::string("velocity_") + axis[a], &self->v_[a]);
      named.emplace_back(std::string("acceleration_") + axis[a], &self->accel_[a]);
      named.emplace_back(std::string("displacement_") + axis[a], &self->displacement_[a]);
      named.emplace_back(std::string("q_") + axis[a], &self->q_[a]);
    }
    named.emplace_back("density", &self->rho_);
    named.emplace_back("density_rate", &self->drho_);
    named.emplace_back("volume", &self->volume_);
    named.emplace_back("wall_force", &self->walls_.forces());
    if constexpr (Terms::thermal) {
      named.emplace_back("temperature", &self->temperature_);
      named.emplace_back("heating_rate", &self->heat_);
      named.emplace_back("dumbbell_number", &self->number_);
      named.emplace_back("scaled_pressure", &self->scaled_pressure_);
      named.emplace_back("spring_power", &self->spring_power_);
      for (int a = 0; a < D; ++a)
        named.emplace_back(std::string("nonconservative_force_") + axis[a], &self->nonconservative_force_[a]);
      if constexpr (Terms::diffusing) named.emplace_back("dumbbell_number_rate", &self->number_rate_);
    }
    for (int c = 0; c < D * D; ++c) named.emplace_back("velocity_gradient_" + std::to_string(c), &self->grad_[c]);
    for (int c = 0; c < packed_size<D>; ++c)
      named.emplace_back("scaled_stress_" + std::to_string(c), &self->scaled_stress_[c]);
    return named;
  }

  // ---- Initial state ----

  void place_on_lattice() {
    const std::size_t n = parameters_.particles_per_side, m = particles();
    const double spacing = box_.length / static_cast<double>(n);
    const polymer::noise::Key key{parameters_.seed, polymer::noise::Stream::particle_placement};
    for (std::size_t i = 0; i < m; ++i) {
      // Walls (walls.h): fluid slots first; wall particles on the exact lattice at their speed.
      const std::array<std::size_t, 3> lattice = walls_.lattice_site(i);
      const int wall = walls_.wall_of(i);
      const double disorder = wall < 0 ? parameters_.placement_disorder : 0.0;
      for (int a = 0; a < D; ++a) {
        const double site = (static_cast<double>(lattice[a]) + 0.5) * spacing;
        const double jitter = polymer::noise::uniform_open01(key, static_cast<std::uint32_t>(i), 0, 0, a) - 0.5;
        r_[a][i] = site + disorder * spacing * jitter;
      }
      if constexpr (Terms::thermal) r_[0][i] += entropy_mode_displacement(r_[0][i]);
      for (int a = 0; a < D; ++a) v_[a][i] = 0.0;
      v_[0][i] = wall < 0 ? streaming_velocity(r_[1][i]) : walls_.speed(wall);
    }
  }

  // ---- The thermal model's state (fluid.h, ThermalParameters) ----

  double mode_wavenumber() const { return 2.0 * M_PI * parameters_.thermal.mode_number / box_.length; }

  // The temperature mode theta = 1 + A cos(k x) starts at uniform pressure (the entropy mode,
  // no sound): rho proportional to 1/theta = 1 - A cos(k x) + O(A^2), from a lattice site X
  // moved to x = X + (A/k) sin(k X) (density 1/(1 + A cos(k X))).
  double entropy_mode_displacement(double x) const {
    const double k = mode_wavenumber();
    return parameters_.thermal.temperature_mode / k * std::sin(k * x);
  }

  // theta_i and N_i of the initial modes (S_i and E_i follow from them at the summed density).
  void set_initial_thermal_state() {
    const ThermalParameters& t = parameters_.thermal;
    const double k = mode_wavenumber();
    for (std::size_t i = 0; i < particles(); ++i) {
      const double wave = std::cos(k * r_[0][i]);
      temperature_[i] = 1.0 + t.temperature_mode * wave;
      number_[i] = 1.0 + t.dumbbell_number_mode * wave;
    }
  }

  double particle_volume(std::size_t i) const { return 1.0 / number_density(i); }  // V_i = 1/d_i

  // After the drift, with the new summed density: theta_i at fixed S_i and N_i, the
  // reversible, adiabatic part. At fixed S and N, m c_v ln theta + (m R + eps_p N) ln V is
  // constant (fluid.h), so theta <- theta (d_new / d_old)^((m R + eps_p N) / (m c_v)) exactly.
  void expand_adiabatically(std::size_t i, double density_ratio) {
    if constexpr (Terms::thermal) {
      const double exponent = (gas_.gas_constant + gas_.polymer_energy * number_[i]) / gas_.heat_capacity;
      temperature_[i] *= power_near_one(density_ratio, exponent);
    }
  }

  // f(Q)/Q of dumbbell k of particle i (polymer/spring.h; 1 for Hookean springs).
  double spring_factor(std::size_t i, std::size_t k) const {
    const std::size_t m = particles();
    double q2 = 0.0;
    for (int a = 0; a < D; ++a) q2 += q_[a][k * m + i] * q_[a][k * m + i];
    return parameters_.spring.force_factor(q2);
  }

  // <V_d(Q)/kT0> over the dumbbells of particle i (polymer/spring.h).
  double spring_energy(std::size_t i) const {
    const std::size_t m = particles(), nd = parameters_.dumbbells;
    double sum = 0.0;
    for (std::size_t k = 0; k < nd; ++k) {
      double q2 = 0.0;
      for (int a = 0; a < D; ++a) q2 += q_[a][k * m + i] * q_[a][k * m + i];
      sum += parameters_.spring.potential(q2);
    }
    return nd > 0 ? sum / static_cast<double>(nd) : 0.0;
  }

  // The solvent's heat over a time h at fixed volume: viscous heating and conduction of the
  // last pass, dS_i = heat_i / theta_i dt applied as the energy h heat_i (Eq. 43), and the
  // kick's energy balance (kick_balance); with the
  // exchange of dumbbells, h dN_i/dt at fixed E_i (MODEL.md section 4): the solvent pays the
  // spring energy of the dumbbells that arrive (springs: spring_energy(i) as it stands).
  void heat_solvent(std::size_t i, double h, double balance, [[maybe_unused]] double springs) {
    double energy = h * heat_[i] + balance;
    if constexpr (Terms::diffusing) {
      const double arrived = h * number_rate_[i];
      energy -= gas_.polymer_energy * arrived * springs;
      number_[i] += arrived;
    }
    temperature_[i] += energy / gas_.heat_capacity;
  }

  // The velocity-gradient tensor kappa = (grad v)^T that advects the Q of particle i over the
  // last pass (Eq. 28), or the imposed shear (DumbbellGradient::imposed).
  polymer::Tensor<D> advecting_gradient(std::size_t i) const {
    polymer::Tensor<D> kappa = polymer::Tensor<D>::Zero();
    if (parameters_.dumbbell_gradient == DumbbellGradient::imposed) {
      kappa(0, 1) = box_.shear_rate;
      return kappa;
    }
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) kappa(a, b) = grad_[b * D + a][i];
    return kappa;
  }

  // The power eps_p N_i <f(Q) Q . kappa Q> the flow puts into the springs of particle i: the
  // reversible work that the stepper's advection (FENE) adds to E_i.
  double spring_power(std::size_t i) const {
    const std::size_t m = particles(), nd = parameters_.dumbbells;
    const polymer::Tensor<D> kappa = advecting_gradient(i);
    double sum = 0.0;
    for (std::size_t k = 0; k < nd; ++k) {
      double q[D], kq = 0.0;
      for (int a = 0; a < D; ++a) q[a] = q_[a][k * m + i];
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) kq += q[a] * kappa(a, b) * q[b];
      sum += spring_factor(i, k) * kq;
    }
    return nd > 0 ? gas_.polymer_energy * number_[i] * sum / static_cast<double>(nd) : 0.0;
  }

  void draw_equilibrium_dumbbells() {
    const std::size_t m = particles(), total = m * parameters_.dumbbells;
    if (parameters_.dumbbell_noise == DumbbellNoise::none) {  // at rest (fluid.h)
      for (auto& q : q_) std::fill(q.begin(), q.end(), 0.0);
      return;
    }
#pragma omp parallel for schedule(static)
    for (std::size_t index = 0; index < total; ++index) {  // index = dumbbell * M + particle
      double q[D];
      // Shared noise: field k starts from one Q_k at every particle, keyed by k alone.
      const std::size_t key = parameters_.dumbbell_noise == DumbbellNoise::shared ? index / m : index;
      polymer::equilibrium_configuration(D, parameters_.spring, parameters_.seed,
                                         static_cast<std::uint32_t>(key), q);
      for (int a = 0; a < D; ++a) q_[a][index] = q[a];
    }
  }

  // ---- Neighbour list and its skin ----

  void rebuild_list() {
    list_.build(r_, box_, parameters_.list_radius());
    size_pair_arrays();
    for (int a = 0; a < D; ++a) std::fill(displacement_[a].begin(), displacement_[a].end(), 0.0);
    time_since_build_ = 0.0;
    ++list_builds_;
  }

  // The thermal model's rows of the pairs inside r_c that the density pass selects
  // (select_in_range), sized for the list as it stands; grown with an eighth to spare when a
  // list outgrows them (resize alone would double the capacity for one entry more).
  void size_pair_arrays() {
    if constexpr (Terms::thermal) {
      const std::size_t entries = list_.pairs();
      if (entries > in_range_.capacity()) {
        in_range_.reserve(entries + entries / 8);
        in_range_gradient_.reserve(entries + entries / 8);
      }
      in_range_.resize(entries);
      in_range_gradient_.resize(entries);
      in_range_count_.assign(particles(), 0);
    }
  }

  // The list stays valid while no pair can have come from beyond the list radius to within
  // r_c: each particle moved by its displacement relative to the streaming flow (tracked in
  // displacement_; its largest length found by the last drift), plus the shear of the
  // streaming flow across a pair, |gdot| radius t.
  bool list_expired() const {
    const double radius = list_.radius();
    const double shear = std::abs(box_.shear_rate) * radius * time_since_build_;
    return 2.0 * std::sqrt(largest_displacement2_) + shear >= radius - parameters_.cutoff;
  }

  // ---- Integrator stages ----

  // K: v, rho (evolved) and the advection of Q by kappa = (grad v)^T over a time h,
  // Q <- (I + h kappa + h^2 kappa^2 / 2) Q; (grad v)_i of Eq. 28, or the imposed shear. FENE
  // springs are advected inside the stepper instead (relax_dumbbells). The advection keeps
  // theta_i (its spring energy is the polymer stress's work); then the thermal model heats
  // the solvent (and exchanges dumbbells) with the rates of the last pass and the kick's
  // energy balance (kick_balance).
  void kick(double h) {
    const std::size_t m = particles(), nd = advect_in_stepper_ ? 0 : parameters_.dumbbells;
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
  double kick_balance(std::size_t i, double h, double springs_gained) const {
    double extra_work = 0.0;
    for (int a = 0; a < D; ++a) extra_work += nonconservative_force_[a][i] * accel_[a][i];
    extra_work *= h * (elapsed_since_pass_ + 0.5 * h);
    return h * spring_power_[i] - springs_gained - extra_work;
  }

  // O: relaxation and noise of every dumbbell over the whole step (polymer/ stepper with
  // kappa = 0; FENE: with the particle's own kappa, the advection inside the semi-implicit
  // step). Noise keyed (seed, dumbbell_increment, particle, dumbbell, step), of variance
  // theta_i dt in the thermal model. There E_i is held fixed: the spring energy the relaxation
  // and the noise release goes to the solvent (dE/dQ = 0), and the advection's work is added.
  void relax_dumbbells() {
    const std::size_t m = particles(), nd = parameters_.dumbbells;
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
      std::array<std::vector<double>, D> xi;
      std::array<double*, D> rows;
      for (int a = 0; a < D; ++a) {
        xi[a].resize(block_size);
        rows[a] = xi[a].data();
      }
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
  // the shared kappa = 0 stepper (Hookean), or per particle with its own kappa (FENE).
  void advance_dumbbells(polymer::DumbbellBlock<D> block, double* const* rows, std::size_t first) const {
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

  // The standard normals of dumbbell k at particles [first, first + count) for this step:
  // keyed (particle, dumbbell), or, with shared noise, (field k) alone and the same at every
  // particle (polymer/noise.h: particle_dumbbell, configuration_field).
  void draw_increments(polymer::noise::Key key, std::size_t k, std::size_t first, std::size_t count,
                       double* const* rows) const {
    if (parameters_.dumbbell_noise == DumbbellNoise::none) {
      for (int a = 0; a < D; ++a) std::fill(rows[a], rows[a] + count, 0.0);
      return;
    }
    if (parameters_.dumbbell_noise == DumbbellNoise::independent) {
      const auto draw = polymer::noise::particle_dumbbell(static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(k));
      polymer::noise::standard_normals(key, draw.index, draw.sub_index, steps_taken_, count, D, rows);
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
  void drift(double h) {
    box_.advance(h);
    time_since_build_ += h;
    const std::size_t m = particles();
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
    largest_displacement2_ = largest2;
  }

  // ---- Pair loops ----

  // Nearest-image separation r = r_i - r_j and velocity difference v = v_i - v_j; returns
  // F(r_ij) (0 beyond r_c).
  double pair_geometry(std::size_t i, std::size_t j, double* r, double* v, double& r2) const {
    for (int a = 0; a < D; ++a) {
      r[a] = r_[a][i] - r_[a][j];
      v[a] = v_[a][i] - v_[a][j];
    }
    box_.nearest_image<D>(r, v[0]);
    r2 = 0.0;
    for (int a = 0; a < D; ++a) r2 += r[a] * r[a];
    return r2 < kernel_.cutoff * kernel_.cutoff ? kernel_.gradient_factor(std::sqrt(r2)) : 0.0;
  }

  // The force of j on i: reversible (pressure and polymer, s = Pi_i/d_i^2 + Pi_j/d_j^2) and
  // viscous (1/(d_i d_j) = V_i V_j). Symmetric in i and j bit for bit.
  void pair_force(std::size_t i, std::size_t j, double f, double r2, const double* r, const double* v,
                  double* out) const {
    double s[packed_size<D>];
    for (int c = 0; c < packed_size<D>; ++c) s[c] = scaled_stress_[c][i] + scaled_stress_[c][j];
    pressure_force<D>(f, s, r, out);
    viscous_force<D>(f * (volume_[i] * volume_[j]), parameters_.viscous, r2, r, v, out);
  }

  double number_density(std::size_t i) const { return rho_[i] / mass_; }

  // Eq. 1: rho_i = m sum_j W(r_ij), self term included, for the first `m` particles (the
  // fluid; every particle once at the start, which sets the walls' rest density); the thermal
  // model's temperatures follow the change of density (expand_adiabatically). Each row is
  // summed in density_lanes lanes as in evaluate_rates (row_density): 8 for the thermal model,
  // whose every step sums it (vectorised); 1, the sequential order, for the isothermal system,
  // whose published runs (the tutorials' numbers) start from it. The thermal model's pass also
  // keeps each entry's F_ij and selects those inside r_c for evaluate_rates (select_in_range):
  // about 48 of a particle's 58 entries.
  void sum_density(std::size_t m, bool adiabatic = false) {
    const Box box = box_;  // locals: no reloads through `this` in the vectorised lanes
    const LucyKernel<D> kernel = kernel_;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < m; ++i) {
      double* gradient = Terms::thermal ? in_range_gradient_.data() + list_.row_offsets()[i] : nullptr;
      const double density = mass_ * row_density(i, box, kernel, gradient);
      if constexpr (Terms::thermal) in_range_count_[i] = select_in_range(i);
      if (adiabatic) expand_adiabatically(i, density / rho_[i]);
      rho_[i] = density;
    }
  }

  // sum_j W(r_ij) over i's row with the self term, in density_lanes lanes added in a fixed
  // order (entry k in lane k mod density_lanes); for the thermal model each entry's F_ij to
  // `gradient`. The row's full blocks of lanes first, then the rest with padding lanes
  // (measured: the thermal step 8% faster than one loop with padding lanes throughout,
  // bench/bench_sph.cpp).
  double row_density(std::size_t i, const Box box, const LucyKernel<D> kernel, double* gradient) const {
    const double* r_of[D];  // a local array: GCC vectorises the loads through it
    double position[D];
    for (int a = 0; a < D; ++a) {
      r_of[a] = r_[a].data();
      position[a] = r_of[a][i];
    }
    double lane[density_lanes] = {};
    lane[0] = kernel.value(0.0);
    const std::uint32_t* list = list_.begin(i);
    const std::size_t count = list_.size(i);
    std::size_t first = 0;
    for (; first + density_lanes <= count; first += density_lanes)
      add_density_lanes<true>(i, position, r_of, list, first, count, box, kernel, lane, gradient);
    if (first < count) add_density_lanes<false>(i, position, r_of, list, first, count, box, kernel, lane, gradient);
    double sum = 0.0;
    for (int l = 0; l < density_lanes; ++l) sum += lane[l];
    return sum;
  }

  // Entries [first, first + density_lanes) of i's row into the lanes of row_density. Full:
  // all of them listed; else the lanes past `count` take j = i at r^2 = r_c^2 (W = F = 0).
  template <bool Full>
  [[gnu::always_inline]] static void add_density_lanes(std::size_t i, const double* position, const double* const* r_of,
                                                       const std::uint32_t* list, std::size_t first, std::size_t count,
                                                       const Box& box, const LucyKernel<D>& kernel, double* lane,
                                                       [[maybe_unused]] double* gradient) {
    [[maybe_unused]] double lane_f[density_lanes];
    for (int l = 0; l < density_lanes; ++l) {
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
      std::copy_n(lane_f, Full ? density_lanes : count - first, gradient + first);
  }

  // The entries of i's list with F_ij > 0 (inside r_c; the others add exact zeros), with their
  // F_ij, which the density pass has written in i's row of in_range_gradient_: compacted in
  // place, in the list's order, to i's in-range row (in_range.h); returns their number.
  // The pass takes F_ij from here, the same bits as from r again, without the square root
  // (measured: about 5% of the thermal step, bench/bench_sph.cpp). F_ij is a function of r^2,
  // exactly symmetric (box.h), so i selects (i, j) exactly when j selects (j, i).
  std::uint32_t select_in_range(std::size_t i) {
    const std::size_t row = list_.row_offsets()[i];
    return static_cast<std::uint32_t>(
        keep_inside(list_.begin(i), in_range_gradient_.data() + row, list_.size(i), in_range_.data() + row));
  }

  // Pi_i / d_i^2 and V_i = 1/d_i of every particle, Pi_i = C5 rho_i I - C3 (<f(Q) QQ>_i - I)
  // (MODEL.md section 5); wall particles (walls.h) carry no dumbbells: Pi = C5 rho I. The
  // thermal model (fluid.h): Pi_i = (C5 + C3 N_i) rho_i theta_i I - C3 rho_i N_i <f(Q) QQ>_i
  // (Eq. 16, 32, 50), and for the exchange mu_i/(k_B T_i) and theta_i n_i.
  void scale_stresses() {
    const std::size_t m = particles(), fluid = fluid_particles();
    const double c3 = parameters_.polymer_stress_scale;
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
      double pressure = parameters_.sound_speed_squared * rho_[i] + (nd > 0 ? c3 : 0.0);
      if constexpr (Terms::thermal) {
        const double polymer = nd > 0 ? c3 * rho_[i] * number_[i] : 0.0;  // n_i k_B T0
        average = nd > 0 ? polymer / static_cast<double>(nd) : 0.0;
        pressure = (parameters_.sound_speed_squared * rho_[i] + polymer) * temperature_[i];
      }
      for (int c = 0; c < packed_size<D>; ++c) pi[c] *= average;
      for (int a = 0; a < D; ++a) pi[packed<D>(a, a)] += pressure;
      const double d = number_density(i);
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
  static constexpr int lanes = 8;
  static constexpr int density_lanes = Terms::thermal ? lanes : 1;  // sum_density

  void evaluate_rates() {
    scale_stresses();
    const std::size_t m = fluid_particles();  // wall particles (walls.h) have no rates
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
    const double* volume_of = volume_.data();
    const double conductivity = parameters_.thermal.conductivity, diffusivity = parameters_.thermal.polymer_diffusivity;
    const double* theta_of = temperature_.data();
    const double* pressure_of = scaled_pressure_.data();
    const double* theta_n_of = theta_n_.data();
    const double* potential_of = exchange_potential_.data();
    const thermal_noise::Amplitudes noise = noise_;
    const std::uint64_t step = steps_taken_;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < m; ++i) {
      double position[D], velocity[D], own_stress[packed_size<D>];
      for (int a = 0; a < D; ++a) {
        position[a] = r_of[a][i];
        velocity[a] = v_of[a][i];
      }
      for (int c = 0; c < packed_size<D>; ++c) own_stress[c] = stress_of[c][i];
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
        if constexpr (Terms::fluctuating)
          thermal_noise::draw_lane_normals<D, lanes>(normals, noise.seed, static_cast<std::uint32_t>(i), list, first, count, step);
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
              heat[l] += fluctuation_term<D>(noise, i < j, xi, normals.heat[l], roots, r, r2, v, out);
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
    if (walls_.enabled()) add_wall_terms();
    elapsed_since_pass_ = 0.0;
  }

  // The entries of i's row that the pass visits: the whole list for the isothermal system (entries
  // beyond r_c add exact zeros), the pairs inside r_c for the thermal model (select_in_range).
  // Their F_ij: from the density pass's, or (isothermal) from r^2 (0 in padding lanes, where
  // r^2 = r_c^2).
  struct PairRow {
    const std::uint32_t* neighbour;
    const double* gradient;  // thermal: F_ij of each entry (select_in_range)
    std::size_t count;
    double gradient_factor(std::size_t k, bool listed, const LucyKernel<D>& kernel, double r2) const {
      if constexpr (Terms::thermal) return listed ? gradient[k] : 0.0;
      return kernel.gradient_factor_branchless(std::sqrt(r2));
    }
  };
  PairRow pair_row(std::size_t i) const {
    if constexpr (Terms::thermal) {
      const std::size_t row = list_.row_offsets()[i];
      return {in_range_.data() + row, in_range_gradient_.data() + row, in_range_count_[i]};
    }
    return {list_.begin(i), nullptr, list_.size(i)};
  }

  // The lanes of a pair sum, added in a fixed order.
  static double lane_sum(const double (&lane)[lanes]) {
    double sum = 0.0;
    for (int l = 0; l < lanes; ++l) sum += lane[l];
    return sum;
  }

  // The wall pass (walls.h): for a fluid particle i and a wall particle j within r_c, with
  // x = beta_ij - 1 (Morris, Fox and Zhu 1997), the extrapolated part x (v_i - U) of v_ij in the
  // viscous force (Eq. 43) and in the gradient of Eq. 28, and the wall particle's share
  // -tau_i/d_j^2 of the reversible force (the mirrored extra stress); `force` returns the whole
  // force of j on i (the neighbour pass's and these), summed into the wall force.
  void add_wall_terms() {
    const double c5 = parameters_.sound_speed_squared;
    walls_.apply<D>(list_, r_[1], parameters_.cutoff, [&](std::size_t i, std::size_t j, int, double excess, double* force) {
      double r[D], v[D], r2;
      const double f = pair_geometry(i, j, r, v, r2);
      if (f == 0.0) return;
      pair_force(i, j, f, r2, r, v, force);
      double extrapolated[D], mirrored[packed_size<D>], extra[3] = {0.0, 0.0, 0.0}, g[D * D] = {};
      for (int a = 0; a < D; ++a) extrapolated[a] = excess * v[a];
      // -tau_i V_i^2 = Pi_i/d_i^2 - C5 rho_i V_i^2 I, carried by j at its volume: times (V_j/V_i)^2.
      const double ratio = (volume_[j] / volume_[i]) * (volume_[j] / volume_[i]);
      for (int c = 0; c < packed_size<D>; ++c) mirrored[c] = scaled_stress_[c][i];
      for (int a = 0; a < D; ++a) mirrored[packed<D>(a, a)] -= c5 * rho_[i] * volume_[i] * volume_[i];
      for (int c = 0; c < packed_size<D>; ++c) mirrored[c] *= ratio;
      pressure_force<D>(f, mirrored, r, extra);
      viscous_force<D>(f * (volume_[i] * volume_[j]), parameters_.viscous, r2, r, extrapolated, extra);
      velocity_gradient_term<D>(f, r, extrapolated, g);
      for (int a = 0; a < D; ++a) {
        accel_[a][i] += extra[a] / mass_;
        force[a] += extra[a];
      }
      for (int c = 0; c < D * D; ++c) grad_[c][i] += g[c] * volume_[i];
    });
  }

  LucyKernel<D> kernel_;
  double mass_;
  IdealGasParticle gas_;  // the thermal model's equation of state (unused when isothermal)
  thermal_noise::Amplitudes noise_;  // the thermal fluctuations' constants (unused without them)
  Box box_;
  Walls walls_{WallParameters{}, 1, D, 1.0};  // set in the constructor
  polymer::Stepper<D> stepper_;
  bool advect_in_stepper_;  // FENE: Q advected inside the stepper, not in the kicks
  NeighbourList<D> list_;
  double time_since_build_ = 0.0;
  double largest_displacement2_ = 0.0;  // max_i |displacement_i|^2 after the last drift
  double elapsed_since_pass_ = 0.0;     // time kicked with the rates of the last pass
  std::uint64_t list_builds_ = 0;

  Positions<D> r_, v_, accel_, displacement_;
  std::array<std::vector<double>, D> q_;          // q_[a][dumbbell * M + particle]
  std::vector<double> rho_, drho_, volume_;  // volume_ = 1/d_i = m/rho_i
  std::array<std::vector<double>, D * D> grad_;   // (grad v)_ab of Eq. 28, row-major
  std::array<std::vector<double>, packed_size<D>> scaled_stress_;  // Pi_i / d_i^2, packed
  // The thermal model (empty when isothermal; the exchange arrays only with diffusion):
  std::vector<double> temperature_;            // theta_i: with V_i and N_i, the state (S_i follows)
  std::vector<double> heat_;                   // viscous heating + conduction of the last pass
  std::vector<double> released_;               // spring energy before the relaxation (scratch)
  std::vector<double> scaled_pressure_;        // P_i / d_i^2, the isotropic (conservative) part of Pi_i
  std::vector<double> spring_power_;           // eps_p N_i <f(Q) Q . kappa Q> of the last pass
  Positions<D> nonconservative_force_;         // viscous, random and anisotropic polymer force of the last pass
  std::vector<double> number_;                 // N_i
  std::vector<double> number_rate_, exchange_potential_, theta_n_;  // dN_i/dt, mu_i/(k_B T_i), theta_i n_i
  // The thermal model's pairs inside r_c, in the list's rows (size_pair_arrays; empty when isothermal):
  std::vector<std::uint32_t> in_range_, in_range_count_;  // j of the entries inside r_c; their number
  std::vector<double> in_range_gradient_;                 // F_ij of each of them
};

}  // namespace

namespace {

template <int D, bool Fluctuating>
std::unique_ptr<FluidParticles> create_thermal(const FluidParticleParameters& p) {
  if (p.thermal.polymer_diffusivity > 0.0) return std::make_unique<FluidParticlesOf<D, NonIsothermal<true, Fluctuating>>>(p);
  return std::make_unique<FluidParticlesOf<D, NonIsothermal<false, Fluctuating>>>(p);
}

template <int D>
std::unique_ptr<FluidParticles> create_of(const FluidParticleParameters& p) {
  if (p.thermal.energy == EnergyEquation::isothermal) return std::make_unique<FluidParticlesOf<D, Isothermal>>(p);
  if (p.thermal.fluctuations) return create_thermal<D, true>(p);
  return create_thermal<D, false>(p);
}

}  // namespace

std::unique_ptr<FluidParticles> FluidParticles::create(const FluidParticleParameters& p) {
  validate(p);
  if (p.dimension == 2) return create_of<2>(p);
  return create_of<3>(p);
}

}  // namespace qflow::particles
