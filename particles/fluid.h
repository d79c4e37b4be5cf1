#pragma once
// SPH fluid particles carrying dumbbells: the isothermal system of the seed paper (Sec. VII;
// MODEL.md section 5) in its reduced units (length L0 = box side, time lambda_H, mass density
// rho0 = 1; particle mass m = 1/M, so the number density d_i = rho_i / m). Per particle:
//
//   d rho_i/dt = -rho_i sum_j (m / rho_j) v_ij . omega_ij              (continuity, evolved)
//     or rho_i = m sum_j W(r_ij), self term included                   (Eq. 1, summed)
//   Pi_i       = C5 rho_i I - tau_i,  tau_i = C3 (<Q Q>_i - I)          (Eq. 64, extra stress)
//   m dv_i/dt  = sum_j [Pi_i/d_i^2 + Pi_j/d_j^2] . omega_ij
//                - sum_j F_ij/(d_i d_j) [a v_ij + b e_ij (e_ij . v_ij)]  (Eq. 43; MODEL.md s. 9)
//   (grad v)_i = (1/d_i) sum_j omega_ij (x) v_ij                        (Eq. 28)
//   dQ         = (grad v)_i^T Q dt - Q/2 dt + dW                        (dumbbell units)
//
// with omega_ij = F_ij r_ij and the Lucy kernel of kernel.h. C5 rho is the ideal-gas solvent
// pressure; the osmotic pressure C3 and the -C3 I of tau cancel in Pi. Q is kept in dumbbell
// units (sqrt(kT/H); C2 Q in L0). Each particle carries N_d dumbbells: N_d = 1 is Model B
// with a constant dumbbell number (one representative Q, Sec. VI), N_d > 1 is Model A (N_d
// explicit dumbbells, the particle's stress their average, Sec. III-V), N_d = 0 a Newtonian
// solvent. Boxes are periodic, or Lees–Edwards when the shear rate is not zero (box.h).
//
// Integrator (per step dt; one neighbour pass per step):
//   K(dt/2)  v += dt/2 a, rho += dt/2 drho/dt, Q <- exp(kappa dt/2) Q (second-order Taylor)
//   O(dt)    Q relaxation and noise over the whole step by the polymer/ stepper with
//            kappa = 0 (for Hookean springs the exact Ornstein–Uhlenbeck update
//            Q <- e^(-dt/2) Q + sqrt(1 - e^(-dt)) xi: no time-step bias), noise drawn once
//   D(dt)    r += dt v, the Lees–Edwards offset advances, particles are wrapped
//   rates    a, drho/dt and (grad v) from one pass over the neighbour list
//   K(dt/2)  as above with the new rates
// This is velocity Verlet (kick-drift-kick) for r, v, rho, second order for the reversible
// part at fixed rho; the velocity-dependent terms (viscous force, continuity, Q advection) see
// the half-step velocity, as in Groot and Warren's DPD Verlet with lambda = 1/2, which keeps
// them first order in dt at worst. Q's SDE is split symmetrically (Strang: advection dt/2,
// relaxation+noise dt, advection dt/2); its noise is additive, so Ito = Stratonovich.
//
// Determinism: forces are gathered per particle over its own list (no atomics, no scatter),
// noise is keyed by (seed, particle, dumbbell, step) (polymer/noise.h), and box averages are
// summed over fixed blocks in a fixed order: the same bits at any thread count.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "particles/box.h"
#include "particles/time_step.h"
#include "particles/viscous.h"
#include "particles/walls.h"
#include "polymer/spring.h"
#include "polymer/stepper.h"
#include "ranks/team.h"

namespace qflow::particles {

enum class DensityForm { evolved, summed };

// The solvent's equation of state in the isothermal model: the seed paper's ideal gas
// P = C5 rho (Eq. 64), or the same compressibility about a background pressure,
// P = C5 (rho - rho0) + p_b with p_b = background_pressure C5 rho0 (1: the ideal gas's value
// at rho0; 0: no background, P = 0 at rho0; negative: a fluid under tension, where the
// particles pair up unless the artificial stress holds them apart, README.md "The tensile
// instability"). A constant p_b drives no flow of the continuum,
// but on disordered particles the SPH gradient of a constant is not zero (its zeroth-order
// error): a force of order p_b that the shear keeps alive (README.md, "A quiet fluid"). The
// relative form needs the summed density (Eq. 1), a function of the positions: its restoring
// force is then the gradient of the summed density, which velocity Verlet steps
// symplectically (stable up to the sound-speed limit of time_step.h), and a clump of
// particles is a density excess that pushes them apart. With the evolved density the
// restoring force comes from the continuity density alone, which the kicks step as forward
// Euler (growth 1 + (omega dt)^2 / 2 a step), and nothing resists clumping: refused
// (validate). The thermal model's pressure is thermodynamics (fluid/ideal_gas.h), not a
// choice: it takes the ideal gas only.
enum class PressureForm { ideal_gas, relative };

// The velocity gradient that advects Q: each particle's own (grad v)_i of Eq. 28 (the seed
// paper's model, MODEL.md section 5), or the imposed gdot of the box, the same for every
// particle (a diagnostic: it separates what the scatter of Eq. 28 does to the dumbbells).
enum class DumbbellGradient { local, imposed };

// Whether the dumbbells' stress acts on the particles: coupled, through Pi_i of Eq. 43 (the seed
// paper's model), or passive (a diagnostic: the fluid moves as the Newtonian solvent, the
// dumbbells are advected by its Eq. 28 gradient and act on nothing; the observables still
// report the stress they carry). It separates the dumbbells' response to the solvent's
// gradients from their feedback on them (README.md, "A quiet fluid": the runaway at gdot = 10).
// Isothermal model only.
enum class DumbbellStress { coupled, passive };

// How the noise of the dumbbells is keyed across particles (polymer/noise.h): every dumbbell
// of every particle its own increments (independent: a Lagrangian CONNFFESSIT, the seed
// paper's model), or dumbbell k of every particle the same increments dW_k and the same
// initial Q_k (shared: N_d configuration fields carried by the particles, BCF's keying;
// tutorials/step-5 tests the seed paper's closing claim with it).
// none: no noise on Q at all, and Q starts at rest (Q = 0, the noise-free equilibrium): the
// deterministic relaxation of the noise-free GENERIC model, whose entropy can only grow, and
// the uniform Q that the dumbbell exchange needs (MODEL.md section 4: a Q that differs from
// particle to particle drives exchange through V_d(Q)/T; the shared keying does not prevent
// it, since each particle's own (grad v)_i advects its Q).
enum class DumbbellNoise { independent, shared, none };

// The energy equation. isothermal: the seed paper's Sec. VII system above (T = T0, constant
// dumbbell number). ideal_gas: the full GENERIC model of MODEL.md sections 3-4
// (ThermalParameters below): each particle carries its entropy, its temperature follows from
// an ideal-gas solvent, heat flows by conduction and viscous and polymer dissipation, and the
// dumbbell number may diffuse.
enum class EnergyEquation { isothermal, ideal_gas };

// The non-isothermal GENERIC model (MODEL.md sections 3-4), in the reduced units above with
// temperatures in T0 and entropies in rho0 v0^2 L0^D / T0. Per particle i (V_i = 1/d_i, d_i of
// Eq. 1 summed every step, theta_i = T_i / T0, N_i the dumbbell number relative to the mean,
// eps_p = C3 m the thermal energy k_B T0 of a particle's dumbbells at the mean concentration):
//
//   S_i     = m c_v ln theta_i + m R ln(V_i/V0) + eps_p N_i (1 - ln(N_i d_i / d0))      (Eq. 4/44)
//   E_i     = m c_v theta_i + eps_p N_i <V_d(Q)/kT0>_i         (solvent heat + spring energy)
//   Pi_i    = [C5 rho_i + C3 rho_i N_i] theta_i I - C3 rho_i N_i <f(Q) Q Q>_i        (Eq. 16, 32, 50)
//   mu_i/T_i = eps_p [ln(N_i d_i / d0) + <V_d(Q)/kT0>_i / theta_i]   per unit of N  (Eq. 46)
//
// with R = C5 the gas constant (P_s = C5 rho theta: theta = 1 is the isothermal EOS),
// c_v = R/(gamma - 1), V0 = 1/d0, d0 = M. The state is theta_i and N_i, with V_i from the
// positions (Eq. 1); S_i and E_i follow. The reversible part moves along S_i = const (the
// drift changes theta by the exact adiabatic law of the ideal gas, the Q advection keeps
// theta: its work goes to the springs), as with the entropy variable of smoothed dissipative
// particle dynamics (Espanol and Revenga 2003), so the discrete entropy changes only through
// the dissipative terms. S is the exact form whose first-order expansion in V_d is Eq. 4.
// The terms (each a small function in fluid/pair_terms.h, named after its equation):
//   dS_i  = [viscous heating + heat conduction]_i / theta_i dt    (Eq. 43, MODEL.md section 3)
//   dQ    = Q . (grad v)_i dt - f(Q)/2 dt + sqrt(theta_i) dW      (Eq. 43 in dumbbell units)
//           with E_i held fixed through the relaxation and noise of Q (dE/dQ = 0)
//   dN_i  = -sum_j F_ij/(d_i d_j) D_p (theta_i n_i + theta_j n_j)(mu_i/T_i - mu_j/T_j) dt
//           with E_i held fixed                                   (MODEL.md section 4)
// n_i = N_i d_i. Energy sum_i (m v_i^2/2 + E_i), momentum and sum_i N_i are conserved
// (tests/particles/test_thermal.cpp). With fluctuations on, each pair adds a random force
// s_ij sqrt(2 k_B T_ij gamma_ij / dt) A^(1/2) . xi (A = a I + b e e, gamma_ij = F_ij V_i V_j,
// T_ij the harmonic mean), half of its work to each partner's heat, and a random heat flux
// s_ij sqrt(4 k_B kappa_T gamma_ij T_i T_j / dt) eta; the friction carries the O(k_B/C) Ito
// factor (docs/THERMAL_NOISE.md; particles/thermal_noise.h).
struct ThermalParameters {
  EnergyEquation energy = EnergyEquation::isothermal;
  double heat_capacity_ratio = 5.0 / 3.0;  // gamma = c_p / c_v of the ideal-gas solvent
  double conductivity = 0.0;               // kappa_T, in rho0 v0^3 L0 / T0
  // Model B (dumbbells = 1): N_i evolves by the exchange of MODEL.md section 4 with
  // D_p = k_B T0 / zeta, the diffusivity at T0, in L0^2 / lambda_H (0: N_i stays 1).
  double polymer_diffusivity = 0.0;
  // SDPD thermal noise of momentum and entropy (Espanol and Revenga, Phys. Rev. E 67,
  // 026705, 2003), fluctuation-dissipation through GENERIC; off as in the seed paper. Its
  // size: k_B = C5 m / molecules_per_particle (velocity variance k_B T / m = C5 theta / N_mol).
  bool fluctuations = false;
  double molecules_per_particle = 1.3e10;  // the seed paper's N_s / M
  // Initial sinusoidal modes along x, wavenumber k = 2 pi mode_number / L0:
  // theta_i = 1 + A_T cos(k x_i) at uniform pressure (rho_i theta_i uniform: the entropy
  // mode), and N_i = 1 + A_N cos(k x_i).
  double temperature_mode = 0.0;     // A_T
  double dumbbell_number_mode = 0.0; // A_N
  int mode_number = 1;
};

struct FluidParticleParameters {
  int dimension = 2;
  std::size_t particles_per_side = 50;  // M = n^D particles start on a lattice
  double placement_disorder = 0.1;      // uniform jitter of the lattice sites, in spacings
  double cutoff = 0.08;                 // r_c, in L0
  // List radius (1 + skin) r_c, reduced to fit L0/3. With the vectorised pair loop and the
  // branchless cell scan, bench_sph (2D, Wi = 1) measured flat in the skin by single runs:
  // 0.05, 0.075, 0.1, 0.15 gave 2.0-2.2e6 particle-steps per CPU-second at M = 2500 (list
  // rebuilt every 3.8, 5.7, 7.3, 11 steps). The interleaved bursts of `bench_sph thermal`
  // resolve more: 0.075 gives 2.77-2.86e6 and 0.06 2.76-2.80e6 against 2.64-2.66e6 at 0.1
  // (two runs each); the thermal model gains 1-3% at 0.075. The default stays 0.1: another
  // skin reorders the list, and with it the published runs' sums (the tutorials' numbers). In 3D the bench (39,304 particles,
  // still in the burst of the jittered lattice's start) rebuilds every step at 0.1 and every
  // 2.9 at 0.25: 5.2e5 against 5.7e5.
  double skin = 0.1;
  DensityForm density = DensityForm::evolved;
  DumbbellGradient dumbbell_gradient = DumbbellGradient::local;
  DumbbellStress dumbbell_stress = DumbbellStress::coupled;
  DumbbellNoise dumbbell_noise = DumbbellNoise::independent;
  double sound_speed_squared = 1386.0;  // C5: solvent pressure P_s = C5 rho
  PressureForm pressure = PressureForm::ideal_gas;
  double background_pressure = 1.0;     // p_b / (C5 rho0) of the relative form, -1 to 1 (< 0: tension)
  // epsilon of Monaghan's artificial stress (pair_terms.h: artificial_stress_term), 0: off, no
  // cost (a term set of its own, fluid/terms.h). Isothermal model only.
  double artificial_stress = 0.0;
  ViscousCoefficients viscous = stated_viscous_coefficients(2, 0.01, 0.0);
  double polymer_stress_scale = 4.142e-3;  // C3 = n0 kT0 / (rho0 v0^2)
  // The dumbbells' spring (polymer/spring.h). FENE, Cohen: Q is advected inside the semi-implicit
  // stepper with the particle's own kappa (a linear advection half-step could carry |Q|
  // past Q0); Hookean: the kick-relax-kick split below.
  polymer::Spring spring = polymer::Spring::hookean();
  ThermalParameters thermal;            // isothermal by default: the seed paper's runs
  std::size_t dumbbells = 1;            // per particle: 0 Newtonian, 1 Model B, > 1 Model A
  polymer::Integrator integrator = polymer::Integrator::exact_linear;  // Q relaxation + noise
  double shear_rate = 0.0;              // gdot: Lees–Edwards box with v_x = gdot (y - L0/2)
  double dt = 5e-4;                     // lambda_H
  std::uint32_t seed = 1;
  // Solid walls inside the periodic box (particles/walls.h; thickness 0: none). With walls the
  // lattice's rows within w of y = 0 and y = L0 are wall particles, stored after the fluid ones.
  WallParameters walls;

  std::size_t particles() const;        // every particle, fluid and wall: n^D
  std::size_t fluid_particles() const;  // those of the fluid (all of them without walls)
  double list_radius() const;           // (1 + skin) r_c, at most L0/3
};

// Throws std::invalid_argument, naming the parameter, for anything the model cannot run:
// D not 2 or 3, fewer than 3 particles per side, r_c above L0/3, fewer than 20 expected
// neighbours inside r_c, negative coefficients, a time step above the stability limit
// (time_step.h: time_step_refusal). particles/parameters.cpp.
void validate(const FluidParticleParameters& p);

// The bytes that the fluid of parameters p will hold (its state_bytes, with the expected
// neighbour list), from the one table of its per-particle arrays (particles/fluid/state.h):
// what compare/ checks against the machine's memory before it builds a fluid.
std::size_t estimated_state_bytes(const FluidParticleParameters& p);

// Box averages over the fluid particles at one time (entries beyond D are zero).
struct FluidMoments {
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();      // sum_i m v_i (lab frame)
  double kinetic_energy = 0.0;                             // sum_i m v_i^2 / 2 (lab frame)
  double peculiar_kinetic_energy = 0.0;  // sum_i m v'_i^2 / 2, v' = v - gdot (y - L0/2) e_x
  Eigen::Matrix3d conformation = Eigen::Matrix3d::Zero();  // <Q Q> over particles and dumbbells
  Eigen::Matrix3d extra_stress = Eigen::Matrix3d::Zero();  // <tau_i> of particle_polymer_stress
                                                           // (FENE, Cohen, thermal: not C3 (<QQ> - I))
  double mean_density = 0.0;                               // <rho_i>
  Eigen::Matrix3d velocity_gradient = Eigen::Matrix3d::Zero();  // <(grad v)_i> of Eq. 28, from
                                                           // the last rates (half-step velocities)
  double shear_gradient_spread = 0.0;  // particle-to-particle standard deviation of (grad v)_yx
  double transverse_gradient_spread = 0.0;  // the same of (grad v)_xy = d_x v_y, 0 in the imposed shear
  // The thermal model (ThermalParameters; isothermal: S = 0, E_i = 0, theta = 1, N_i = 1):
  double entropy = 0.0;             // sum_i S_i
  double internal_energy = 0.0;     // sum_i E_i (solvent heat and spring energy)
  double total_energy = 0.0;        // kinetic_energy + internal_energy
  double dumbbell_number = 0.0;     // sum_i N_i
  double mean_temperature = 1.0;    // <theta_i>
  double temperature_variance = 0.0;  // <theta_i^2> - <theta_i>^2 over particles
  double temperature_mode = 0.0;    // (2/M) sum_i (theta_i - <theta>) cos(k x_i), k = 2 pi mode_number
  double dumbbell_number_mode = 0.0;  // (2/M) sum_i (N_i - <N>) cos(k x_i)
  double temperature_mode_cosines = 0.0;  // sum_i cos(k x_i) (not 0 when the particles are not uniform)
  bool finite = true;
};

// Everything a run needs to continue bit for bit (a checkpoint): the state (r, v, rho, Q),
// the rates of the last neighbour pass (the next kick uses them) and what that pass left for
// the box averages, the neighbour list with its skin bookkeeping, the Lees–Edwards offset,
// and the step counter that keys the noise. Arrays by name, each of one length.
struct FluidCheckpoint {
  std::map<std::string, std::vector<double>> arrays;
  std::uint64_t steps = 0, list_builds = 0;
  double offset = 0.0, time_since_build = 0.0, list_radius = 0.0;
};

class FluidParticles {
 public:
  static constexpr std::size_t block_size = 1024;  // fixed blocks of the box averages

  virtual ~FluidParticles() = default;
  // Validates the parameters and builds the initial state: lattice with jitter, v_x =
  // gdot (y - L0/2), Q from equilibrium, rho summed (Eq. 1), and the rates of the first kick.
  // Over a team of several ranks (collective) the fluid is decomposed into bricks, one per rank
  // (fluid/decomposed_fluid.h), and takes the same steps in the same bits as on one process;
  // std::invalid_argument when the ranks cannot cut the box into bricks a cell thick
  // (particles/bricks.h).
  static std::unique_ptr<FluidParticles> create(const FluidParticleParameters& p,
                                                const ranks::Team& team = ranks::Team::alone());

  virtual void step() = 0;
  // Recomputes the rates after the state was changed through set_velocity / set_density.
  virtual void refresh() = 0;

  virtual FluidMoments moments() const = 0;
  // Box pressure tensor (1/V)[sum_i m v'_i v'_i + 1/2 sum_ij r_ij (x) f_ij] from the peculiar
  // velocities v' = v - gdot (y - L0/2) e_x and every pair force (pressure, polymer, viscous),
  // the Irving–Kirkwood virial: P_ab = flux of b-momentum in direction a. The viscous pair
  // force is not central, so P is not symmetric; the shear stress that carries x-momentum
  // across planes of constant y is -P_yx = -P(1, 0). A box property: with walls (walls.h) the
  // stress on the fluid is wall_force per wall length instead.
  virtual Eigen::Matrix3d pressure_tensor() const = 0;
  // The extra stress C3 (<QQ>_i - I) of one particle (its dumbbells' average); 0 for a wall
  // particle.
  virtual Eigen::Matrix3d particle_polymer_stress(std::size_t i) const = 0;
  // The polymer part of the pair force on each fluid particle, the discrete stress divergence
  // f_i = -sum_j (tau_i/d_i^2 + tau_j/d_j^2) . omega_ij of Eq. 43 (entries beyond D are zero),
  // from the current Q and the volumes of the last pass; a wall particle carries its fluid
  // partner's tau (walls.h). A diagnostic (tutorials/step-5): the step computes it inside the
  // total force.
  virtual std::vector<Eigen::Vector3d> polymer_forces() const = 0;
  // Mean v_x of the fluid particles in `bins` equal slabs of y.
  virtual std::vector<double> velocity_profile(std::size_t bins) const = 0;

  virtual double position(std::size_t i, int a) const = 0;
  virtual double velocity(std::size_t i, int a) const = 0;
  virtual double density(std::size_t i) const = 0;
  virtual double temperature(std::size_t i) const = 0;      // theta_i = T_i / T0 (1: isothermal)
  virtual double entropy(std::size_t i) const = 0;          // S_i (0: isothermal)
  virtual double internal_energy(std::size_t i) const = 0;  // E_i (0: isothermal)
  virtual double dumbbell_number(std::size_t i) const = 0;  // N_i relative to the mean (1: constant)
  virtual double elongation(std::size_t i, std::size_t dumbbell, int a) const = 0;  // Q, dumbbell units
  virtual void set_velocity(std::size_t i, int a, double value) = 0;
  virtual void set_density(std::size_t i, double value) = 0;
  // Sets Q of one dumbbell (dumbbell units); the thermal model keeps theta_i and N_i (so E_i
  // and S_i change with the spring energy). Call refresh() after the last change.
  virtual void set_elongation(std::size_t i, std::size_t dumbbell, int a, double value) = 0;
  // The total pair force on particle i (m times its acceleration from the last rates).
  virtual double force(std::size_t i, int a) const = 0;
  // The force on the fluid from a wall (Walls::bottom or Walls::top) at the last pass, component
  // a (0 without walls): the sum of the fluid-wall pair forces (particles/walls.h).
  virtual double wall_force(int wall, int a) const = 0;

  virtual FluidCheckpoint checkpoint() const = 0;
  // Continues from a checkpoint of a fluid with the same parameters; throws
  // std::invalid_argument naming an array that is missing or of the wrong length.
  virtual void restore(const FluidCheckpoint& c) = 0;

  // Over ranks (fluid/decomposed_fluid.h), this rank's halo: its wall time in the exchanges of
  // every step (the ghosts' fields, with the rebuild's global decision) and in the rebuilds'
  // migration and ghost push, packing included; its ghosts, the ranks it exchanges with and
  // the values a ghost takes per step (both exchanges), as of the last rebuild. Zeros on one
  // process. What bench/bench_sph_ranks.cpp measures and scripts/model-sph-ranks.py models.
  struct Halo {
    double halo_s = 0.0, rebuild_s = 0.0;
    std::size_t ghosts = 0, ranks = 0, values_per_ghost = 0;
  };
  virtual Halo halo() const { return {}; }

  virtual std::size_t neighbour_pairs() const = 0;   // list entries (each pair twice)
  virtual std::uint64_t list_builds() const = 0;
  virtual std::size_t state_bytes() const = 0;       // every array the state and lists hold
  virtual const Box& box() const = 0;

  std::size_t particles() const { return parameters_.particles(); }
  std::size_t fluid_particles() const { return parameters_.fluid_particles(); }
  std::uint64_t steps_taken() const { return steps_taken_; }
  double time() const { return static_cast<double>(steps_taken_) * parameters_.dt; }
  const FluidParticleParameters& parameters() const { return parameters_; }

 protected:
  explicit FluidParticles(const FluidParticleParameters& p) : parameters_(p) {}
  FluidParticleParameters parameters_;
  std::uint64_t steps_taken_ = 0;
};

}  // namespace qflow::particles
