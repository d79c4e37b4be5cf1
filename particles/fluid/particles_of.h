#pragma once
// FluidParticlesOf<D, Terms>: the fluid of fluid.h in D dimensions with the term set Terms
// (fluid/terms.h). This header declares it, with its state and its one-line accessors; each
// concept's members are defined in a header of their own:
//   fluid/state.h          the per-particle arrays as one table: sizing, checkpoints, memory
//   fluid/initial_state.h  lattice, dumbbells at equilibrium, the thermal model's modes
//   fluid/dumbbells.h      each particle's springs: f(Q)/Q, <V_d>, the flow's power, kappa
//   fluid/integrator.h     kick, relax, drift, and the neighbour list's skin
//   fluid/density.h        the density pass (Eq. 1) and the pairs inside r_c
//   fluid/rates.h          the rates' pass, the one pair loop of a step
//   fluid/wall_terms.h     the wall pass (walls.h)
//   fluid/diagnostics.h    box averages (FluidMoments), pressure tensor, polymer forces
//   fluid/decomposition.h  one brick of the fluid over MPI ranks: migration, ghosts, gathers
// fluid.cpp alone includes them and composes the step: one translation unit, as when this
// was one file, so the compiler sees every pass with the per-particle helpers it inlines, and
// the class keeps internal linkage (the unnamed namespace).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "particles/box.h"
#include "particles/bricks.h"
#include "particles/fluid.h"
#include "particles/fluid/ideal_gas.h"
#include "particles/fluid/pair_terms.h"
#include "particles/fluid/terms.h"
#include "particles/kernel.h"
#include "particles/neighbours.h"
#include "particles/thermal_noise.h"
#include "particles/walls.h"
#include "polymer/stepper.h"
#include "ranks/team.h"

namespace qflow::particles {

namespace {

template <int D, class Terms>
class FluidParticlesOf final : public FluidParticles {
 public:
  explicit FluidParticlesOf(const FluidParticleParameters& p);  // fluid.cpp
  // One brick of the fluid decomposed over the ranks of `team` (fluid/decomposition.h): empty
  // until distribute() hands it its particles.
  FluidParticlesOf(const FluidParticleParameters& p, const ranks::Team& team);  // fluid.cpp
  // The bytes of the arrays and lists that a fluid of parameters p holds (fluid/state.h).
  static std::size_t estimated_bytes(const FluidParticleParameters& p);

  void step() override;     // fluid.cpp
  void refresh() override;  // fluid.cpp

  FluidMoments moments() const override;                                   // fluid/diagnostics.h
  Eigen::Matrix3d pressure_tensor() const override;                        // fluid/diagnostics.h
  Eigen::Matrix3d particle_pressure(std::size_t i) const;                  // fluid/diagnostics.h
  Eigen::Matrix3d particle_polymer_stress(std::size_t i) const override;   // fluid/diagnostics.h
  std::vector<Eigen::Vector3d> polymer_forces() const override;            // fluid/diagnostics.h
  Eigen::Vector3d particle_polymer_force(std::size_t i, const std::vector<Eigen::Matrix3d>& tau) const;
  std::vector<double> velocity_profile(std::size_t bins) const override;   // fluid/diagnostics.h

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
  void set_elongation(std::size_t i, std::size_t k, int a, double value) override { q_[a][k * owned() + i] = value; }
  double elongation(std::size_t i, std::size_t k, int a) const override { return q_[a][k * owned() + i]; }
  void set_velocity(std::size_t i, int a, double value) override { v_[a][i] = value; }
  void set_density(std::size_t i, double value) override { rho_[i] = value; }
  double force(std::size_t i, int a) const override { return mass_ * accel_[a][i]; }
  double wall_force(int wall, int a) const override { return walls_.wall_force(wall, a); }

  FluidCheckpoint checkpoint() const override;           // fluid/state.h
  void restore(const FluidCheckpoint& c) override;       // fluid/state.h
  // The particles' arrays of a checkpoint, and with_list its rows (fluid/state.h): a leader's
  // whole fluid (fluid/decomposed_fluid.h) takes the bricks' state without the rows for the box
  // averages and particle values, which need none.
  void restore_state(const FluidCheckpoint& c, bool with_list);
  std::size_t state_bytes() const override;              // fluid/state.h

  std::size_t neighbour_pairs() const override { return list_.pairs(); }
  std::uint64_t list_builds() const override { return list_builds_; }
  const Box& box() const override { return box_; }

  // ---- Over MPI ranks (fluid/decomposition.h) ----
  // Collective. Hands every brick its particles, their rows and ghosts from the whole state
  // `whole` (a checkpoint of the fluid on one process), which the leader alone passes;
  // `kicked` the time kicked since its last pass (0 after construction, dt/2 between steps).
  void distribute(const FluidCheckpoint* whole, double kicked);
  // Collective. The whole state on the leader, as the fluid on one process would checkpoint it
  // (the other ranks get an empty one); without rows, the particles' arrays alone.
  FluidCheckpoint gather(bool rows) const;
  // Collective. Each own particle's id and its part of the pressure tensor (9 values), and each
  // own fluid particle's id and polymer force (3): the box's sums of them are the leader's.
  std::vector<double> pressure_parts();
  std::vector<double> polymer_force_parts();
  // The local slot of the owned particle of global id `id`, or SIZE_MAX if another rank owns it.
  std::size_t owned_slot(std::size_t id) const;
  Halo halo() const override;  // fluid/decomposition.h

 private:
  // The imposed streaming velocity gdot (y - L0/2) of the Lees–Edwards box.
  double streaming_velocity(double y) const { return box_.shear_rate * (y - 0.5 * box_.length); }
  double number_density(std::size_t i) const { return rho_[i] / mass_; }
  double particle_volume(std::size_t i) const { return 1.0 / number_density(i); }  // V_i = 1/d_i
  // The isothermal solvent's pressure at density rho (PressureForm, fluid.h; rho0 = 1).
  double solvent_pressure(double rho) const {
    const double c5 = parameters_.sound_speed_squared;
    if (parameters_.pressure == PressureForm::ideal_gas) return c5 * rho;
    return c5 * (rho - 1.0) + parameters_.background_pressure * c5;
  }

  // The particles this process computes: all of them on one process, the brick's own over
  // ranks (fluid/decomposition.h: the local arrays hold them first, in id order, fluid before
  // wall, then the ghosts, in id order).
  std::size_t owned() const { return owned_; }
  std::size_t owned_fluid() const { return owned_fluid_; }
  bool decomposed() const { return team_.size() > 1; }
  // The global id of local particle i (its index on one process): noise keys, wall membership.
  std::uint32_t id(std::size_t i) const { return ids_.empty() ? static_cast<std::uint32_t>(i) : ids_[i]; }
  const std::uint32_t* ids() const { return ids_.empty() ? nullptr : ids_.data(); }

  void set_constants();  // fluid.cpp

  // ---- The state table (fluid/state.h) ----
  template <class Visit>
  static void for_each_array(Visit&& visit);
  void size_arrays();

  // ---- Initial state (fluid/initial_state.h) ----
  void place_on_lattice();
  double mode_wavenumber() const;
  double entropy_mode_displacement(double x) const;
  void set_initial_thermal_state();
  void draw_equilibrium_dumbbells();

  // ---- Each particle's springs (fluid/dumbbells.h) ----
  double spring_factor(std::size_t i, std::size_t k) const;
  double spring_energy(std::size_t i) const;
  polymer::Tensor<D> advecting_gradient(std::size_t i) const;
  double spring_power(std::size_t i) const;

  // ---- Integrator stages and the list's skin (fluid/integrator.h) ----
  void kick(double h);
  double kick_balance(std::size_t i, double h, double springs_gained) const;
  void heat_solvent(std::size_t i, double h, double balance, double springs);
  void expand_adiabatically(std::size_t i, double density_ratio);
  void relax_dumbbells();
  void advance_dumbbells(polymer::DumbbellBlock<D> block, double* const* rows, std::size_t first) const;
  void draw_increments(polymer::noise::Key key, std::size_t k, std::size_t first, std::size_t count,
                       double* const* rows) const;
  void drift(double h);
  void rebuild_list();
  bool list_expired() const;

  // ---- The density pass (fluid/density.h) ----
  static constexpr int lanes = 8;  // of the pair sums (fluid/rates.h)
  // The start's sum in the isothermal system is sequential (one lane): its published runs
  // (the tutorials' numbers) start from those bits. Every other sum takes the 8 lanes.
  static constexpr int initial_density_lanes = Terms::thermal ? lanes : 1;
  void size_pair_arrays();
  template <int Lanes>
  void sum_density(std::size_t m, bool adiabatic = false);
  template <int Lanes>
  double row_density(std::size_t i, const Box box, const LucyKernel<D> kernel, double* gradient) const;
  template <int Lanes, bool Full>
  [[gnu::always_inline]] static void add_density_lanes(std::size_t i, const double* position, const double* const* r_of,
                                                       const std::uint32_t* list, std::size_t first, std::size_t count,
                                                       const Box& box, const LucyKernel<D>& kernel, double* lane,
                                                       [[maybe_unused]] double* gradient);
  std::uint32_t select_in_range(std::size_t i);

  // ---- The rates' pass (fluid/rates.h) ----
  struct PairRow;
  PairRow pair_row(std::size_t i) const;
  static double lane_sum(const double (&lane)[lanes]);
  void scale_stresses();
  void evaluate_rates();
  template <bool Keyed>
  void sum_pairs();
  double pair_geometry(std::size_t i, std::size_t j, double* r, double* v, double& r2) const;
  void pair_force(std::size_t i, std::size_t j, double f, double r2, const double* r, const double* v,
                  double* out) const;

  // ---- The wall pass (fluid/wall_terms.h) ----
  void add_wall_terms();

  // ---- Over MPI ranks (fluid/decomposition.h) ----
  // r and v; what the pass reads of Pi_j, V_j, theta_j; the extra stress tau_j (polymer forces)
  enum class GhostFields { motion, stresses, polymer_stress };
  template <class Self, class Visit>  // Self: this fluid, const or not
  static void for_each_ghost_field(Self& self, GhostFields fields, Visit&& visit);
  void exchange_ghosts(GhostFields fields);
  std::size_t ghost_values(GhostFields fields) const;
  template <class Visit>
  static void for_each_carried_array(Visit&& visit);
  template <class ArrayOf, class Visit>
  void for_each_record_array(ArrayOf&& array_of, Visit&& visit) const;
  auto own_arrays() const;
  std::size_t record_width() const;
  template <class ArrayOf>
  void append_record(std::size_t i, double id, std::size_t stride, ArrayOf&& array_of, std::vector<double>& out) const;
  template <class ArrayOf>
  void fill_from_records(const std::vector<const double*>& records, std::size_t stride, ArrayOf&& array_of) const;
  void pack_record(std::size_t i, std::vector<double>& out) const;
  void set_particles(const std::vector<const double*>& records, std::size_t ghosts);
  std::array<int, 3> cell_of(std::size_t i) const;
  void migrate();
  void push_ghosts();
  std::vector<std::vector<double>> deal_out(const FluidCheckpoint& c) const;
  void pack_checkpoint_record(const FluidCheckpoint& c, std::size_t i, std::vector<double>& out) const;
  void take_share(const std::vector<double>& message);

  // Over MPI ranks (fluid/decomposition.h): the team, its bricks, the local particles' ids and
  // the halo: for each other rank, the owned particles it holds as ghosts (sent every
  // exchange) and the ghost slots it fills (received), both in id order.
  ranks::Team team_ = ranks::Team::alone();
  std::optional<Bricks> bricks_;
  std::size_t owned_ = 0, owned_fluid_ = 0;
  std::vector<std::uint32_t> ids_;  // empty on one process (id(i) = i)
  std::vector<std::pair<int, std::vector<std::uint32_t>>> halo_sends_, halo_receives_;
  bool wall_shares_current_ = false;  // a wall pass since distribute(): gather sums its shares
  Halo times_;  // the times of halo()
  std::array<std::vector<double>, 9> polymer_stress_;  // tau of every local particle (polymer_force_parts)

  LucyKernel<D> kernel_;
  double mass_;
  IdealGasParticle gas_;  // the thermal model's equation of state (unused when isothermal)
  thermal_noise::Amplitudes noise_;  // the thermal fluctuations' constants (unused without them)
  Box box_;
  Walls walls_{WallParameters{}, 1, D, 1.0};  // set in the constructor
  polymer::Stepper<D> stepper_;
  bool advect_in_stepper_;  // finitely extensible springs: Q advected inside the stepper, not in the kicks
  NeighbourList<D> list_;
  double time_since_build_ = 0.0;
  double largest_displacement2_ = 0.0;  // max_i |displacement_i|^2 after the last drift
  double elapsed_since_pass_ = 0.0;     // time kicked with the rates of the last pass
  std::uint64_t list_builds_ = 0;

  // The per-particle arrays, each a row of the state table (fluid/state.h), which sizes them,
  // names them for checkpoints and counts them for memory.
  Positions<D> r_, v_, accel_, displacement_;
  std::array<std::vector<double>, D> q_;          // q_[a][dumbbell * M + particle]
  std::vector<double> rho_, drho_, volume_;  // volume_ = 1/d_i = m/rho_i
  std::array<std::vector<double>, D * D> grad_;   // (grad v)_ab of Eq. 28, row-major
  std::array<std::vector<double>, packed_size<D>> scaled_stress_;  // Pi_i / d_i^2, packed
  // The artificial stress (empty without it): R_i of pair_terms.h, packed, and 1/W(dp) at the
  // lattice spacing dp = L0/n, the factor of the kernel ratio W(r)/W(dp).
  std::array<std::vector<double>, packed_size<D>> artificial_stress_;
  double inverse_spacing_kernel_ = 0.0;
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
}  // namespace qflow::particles
