#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "compare/method.h"
#include "ranks/team.h"

namespace qflow::compare {

// The grid methods of start-up Couette flow (flow.type = "startup-couette", keys under
// [couette]; continuum/couette.h):
//   continuum    Oldroyd-B (Hookean) or FENE-P (FENE) conformation tensor, ARKODE
//   bcf          Brownian configuration fields, polymer.dumbbells fields
//   connffessit  polymer.dumbbells independent dumbbells per grid cell
// bcf and connffessit split the cells of their realisations over the team's ranks
// (bcf/stochastic_couette.h).
std::unique_ptr<Method> make_continuum_method(const Scene& scene);
std::unique_ptr<Method> make_bcf_method(const Scene& scene, const ranks::Team& team);
std::unique_ptr<Method> make_connffessit_method(const Scene& scene, const ranks::Team& team);

// One way of producing the flow: R realisations, each with its own state (a grid, or the
// particles of the sph method), sampled at the J + 1 nodes of the grid of couette.cells.
class CouetteEngine {
 public:
  virtual ~CouetteEngine() = default;
  virtual void step() = 0;
  virtual std::size_t realisations() const = 0;
  virtual std::vector<double> velocity(std::size_t r) const = 0;             // J + 1 nodes
  virtual std::vector<double> first_normal_stress(std::size_t r) const = 0;  // J cells
  virtual double mid_gap_velocity(std::size_t r) const = 0;
  virtual double wall_shear_stress(std::size_t r) const = 0;
  virtual std::optional<std::string> failure() const = 0;
  // Everything the engine needs to continue exactly from its step (checkpoints).
  virtual void write_checkpoint(const hdf5::Group& group) const = 0;
  virtual void restore_checkpoint(const hdf5::Group& group) = 0;
};

// The start-up Couette observables, references and records of the grid methods over any
// engine (the sph method's walls use it): u_mid, wall_shear_stress[, u_mid_std], the exact
// Oldroyd-B curves, the run observables, profiles and checkpoints. `stochastic`: the engine's
// realisations are independent samples (u_mid_std and the jackknife errors).
std::unique_ptr<Method> make_couette_method(const Scene& scene, std::unique_ptr<CouetteEngine> engine, bool stochastic);

}  // namespace qflow::compare
