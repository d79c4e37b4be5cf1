#pragma once
// The fluid over the MPI ranks of a team (fluid.h: FluidParticles::create with several ranks):
// every rank steps its brick (fluid/decomposition.h), and the leader holds the whole fluid
// besides, refreshed from the bricks (gather) when anything of the state is asked for after
// a step. A box property (moments, pressure tensor, velocity profile, wall force) is the
// whole fluid's, computed on the leader as one process computes it and sent to every rank, so
// every rank sees the same numbers and takes the same decisions; a particle's values
// (position, Q, ...) and the checkpoint are the leader's alone (the other ranks get zeros and
// an empty checkpoint: only the leader writes files). The sums over rows (pressure tensor,
// polymer forces) are computed per particle in the bricks, where the rows and ghosts are, and
// only the particles' parts are gathered; the whole fluid takes no rows except for a
// checkpoint. The whole fluid starts as the fluid on
// one process does and hands the bricks their particles (distribute), so a run over R ranks
// starts, steps and ends in the bits of the run on one process.
#include <algorithm>
#include <memory>
#include <vector>

#include "particles/fluid/diagnostics.h"
#include "particles/fluid/particles_of.h"

namespace qflow::particles {
namespace {

// Every number of FluidMoments, in a fixed order (finite as 1 or 0): what the leader sends.
template <class Visit>
void for_each_moment(FluidMoments& m, Visit&& visit) {
  for (int a = 0; a < 3; ++a) visit(m.momentum[a]);
  for (double* x : {&m.kinetic_energy, &m.peculiar_kinetic_energy, &m.mean_density, &m.shear_gradient_spread,
                    &m.transverse_gradient_spread,
                    &m.entropy, &m.internal_energy, &m.total_energy, &m.dumbbell_number, &m.mean_temperature,
                    &m.temperature_variance, &m.temperature_mode, &m.dumbbell_number_mode, &m.temperature_mode_cosines})
    visit(*x);
  for (Eigen::Matrix3d* t : {&m.conformation, &m.extra_stress, &m.velocity_gradient})
    for (int k = 0; k < 9; ++k) visit((*t)(k));
}

template <class Brick>
class DecomposedFluid final : public FluidParticles {
 public:
  DecomposedFluid(const FluidParticleParameters& p, const ranks::Team& team) : FluidParticles(p), team_(team), brick_(p, team) {
    FluidCheckpoint start;
    if (team.leader()) {
      whole_ = std::make_unique<Brick>(p);
      start = whole_->checkpoint();
    }
    brick_.distribute(team.leader() ? &start : nullptr, 0.0);  // as built: no kick since the pass
    steps_taken_ = brick_.steps_taken();
  }

  void step() override {
    brick_.step();
    steps_taken_ = brick_.steps_taken();
    stale_ = true;
  }
  void refresh() override {
    brick_.refresh();
    stale_ = true;
  }

  FluidMoments moments() const override {
    sync();
    FluidMoments m;
    std::vector<double> values;
    if (whole_) {
      m = whole_->moments();
      for_each_moment(m, [&](double& x) { values.push_back(x); });
      values.push_back(m.finite ? 1.0 : 0.0);
    }
    values = team_.broadcast(values);
    std::size_t k = 0;
    for_each_moment(m, [&](double& x) { x = values[k++]; });
    m.finite = values[k] != 0.0;
    return m;
  }
  // Each particle's part from its brick (its row and ghosts there), summed on the leader in the
  // blocks of one process.
  Eigen::Matrix3d pressure_tensor() const override {
    const std::vector<double> parts = team_.gather(brick_.pressure_parts());
    std::vector<double> values(9, 0.0);
    if (team_.leader()) {
      std::vector<Eigen::Matrix3d> part(particles());
      for (std::size_t at = 0; at < parts.size(); at += 10)
        std::copy_n(parts.data() + at + 1, 9, part[static_cast<std::size_t>(parts[at])].data());
      const Eigen::Matrix3d p = blocked_sum(particles(), [&](std::size_t i) { return part[i]; });
      std::copy_n(p.data(), 9, values.data());
    }
    values = team_.broadcast(values);
    Eigen::Matrix3d p;
    std::copy_n(values.data(), 9, p.data());
    return p;
  }
  std::vector<double> velocity_profile(std::size_t bins) const override {
    sync();
    return team_.broadcast(whole_ ? whole_->velocity_profile(bins) : std::vector<double>(bins, 0.0));
  }
  double wall_force(int wall, int a) const override {
    sync();
    return wall_forces_[static_cast<std::size_t>(3 * wall + a)];
  }

  // A particle's values: the leader's (zeros elsewhere).
  Eigen::Matrix3d particle_polymer_stress(std::size_t i) const override {
    sync();
    return whole_ ? whole_->particle_polymer_stress(i) : Eigen::Matrix3d::Zero();
  }
  // Each fluid particle's from its brick, on the leader (zeros elsewhere).
  std::vector<Eigen::Vector3d> polymer_forces() const override {
    const std::vector<double> parts = team_.gather(brick_.polymer_force_parts());
    std::vector<Eigen::Vector3d> force(fluid_particles(), Eigen::Vector3d::Zero());
    for (std::size_t at = 0; at < parts.size(); at += 4)
      std::copy_n(parts.data() + at + 1, 3, force[static_cast<std::size_t>(parts[at])].data());
    return force;
  }
  double position(std::size_t i, int a) const override { return leaders(&Brick::position, i, a); }
  double velocity(std::size_t i, int a) const override { return leaders(&Brick::velocity, i, a); }
  double force(std::size_t i, int a) const override { return leaders(&Brick::force, i, a); }
  double density(std::size_t i) const override { return leaders(&Brick::density, i); }
  double temperature(std::size_t i) const override { return leaders(&Brick::temperature, i); }
  double entropy(std::size_t i) const override { return leaders(&Brick::entropy, i); }
  double internal_energy(std::size_t i) const override { return leaders(&Brick::internal_energy, i); }
  double dumbbell_number(std::size_t i) const override { return leaders(&Brick::dumbbell_number, i); }
  double elongation(std::size_t i, std::size_t k, int a) const override { return leaders(&Brick::elongation, i, k, a); }

  // Set on the rank that owns particle i; refresh() afterwards (collective) as on one process.
  void set_velocity(std::size_t i, int a, double value) override { owners(&Brick::set_velocity, i, a, value); }
  void set_density(std::size_t i, double value) override { owners(&Brick::set_density, i, value); }
  void set_elongation(std::size_t i, std::size_t k, int a, double value) override {
    owners(&Brick::set_elongation, i, k, a, value);
  }

  FluidCheckpoint checkpoint() const override { return brick_.gather(true); }
  // The leader checks the checkpoint (restore throws naming what is wrong) and deals it out.
  void restore(const FluidCheckpoint& c) override {
    if (whole_) whole_->restore(c);
    brick_.distribute(whole_ ? &c : nullptr, 0.5 * parameters_.dt);  // between steps, as restore() leaves it
    steps_taken_ = brick_.steps_taken();
    stale_ = true;
  }

  Halo halo() const override { return brick_.halo(); }
  std::size_t neighbour_pairs() const override { return team_.sum(brick_.neighbour_pairs()); }
  std::uint64_t list_builds() const override { return brick_.list_builds(); }
  // This rank's: its brick, and on the leader the whole fluid too.
  std::size_t state_bytes() const override { return brick_.state_bytes() + (whole_ ? whole_->state_bytes() : 0); }
  const Box& box() const override { return brick_.box(); }

 private:
  // The whole fluid's particles on the leader as the bricks now stand, without the rows (no box
  // property that the leader computes needs them): collective, once per change of state.
  void sync() const {
    if (!stale_) return;
    const FluidCheckpoint c = brick_.gather(false);
    std::vector<double> walls(6, 0.0);
    if (whole_) {
      whole_->restore_state(c, false);
      for (int w = 0; w < 2; ++w)
        for (int a = 0; a < 3; ++a) walls[static_cast<std::size_t>(3 * w + a)] = whole_->wall_force(w, a);
    }
    wall_forces_ = team_.broadcast(walls);
    stale_ = false;
  }
  template <class Get, class... Args>
  double leaders(Get get, Args... args) const {
    sync();
    return whole_ ? (whole_.get()->*get)(args...) : 0.0;
  }
  template <class Set, class... Args>
  void owners(Set set, std::size_t i, Args... args) {
    const std::size_t slot = brick_.owned_slot(i);
    if (slot != SIZE_MAX) (brick_.*set)(slot, args...);
    stale_ = true;
  }

  ranks::Team team_;
  mutable Brick brick_;  // the diagnostics exchange its ghosts' velocities and stresses
  mutable std::unique_ptr<Brick> whole_;  // the leader's
  mutable bool stale_ = true;
  mutable std::vector<double> wall_forces_ = std::vector<double>(6, 0.0);
};

}  // namespace
}  // namespace qflow::particles
