#pragma once
// Start-up Couette flow driven by dumbbells on the grid (BCF or CONNFFESSIT, dumbbell_grid.h),
// coupled to the momentum equation by the fixed-step scheme of continuum/couette.h, in R
// independent realisations: realisation r uses dumbbell (field) indices [r N, (r + 1) N) of
// the one noise stream, so realisations are independent and a run with R realisations
// contains the run with R - 1. Several realisations are shared out among the threads; a
// single one is threaded over its cells and noise blocks.
#include <cstddef>
#include <memory>
#include <vector>

#include "bcf/dumbbell_grid.h"
#include "continuum/couette.h"

namespace qflow::bcf {

class StochasticCouette {
 public:
  // polymer.cells, first_dumbbell and index_range are set here from couette and realisations.
  StochasticCouette(const continuum::CouetteParameters& couette, DumbbellGridParameters polymer,
                    std::size_t realisations);

  void step();
  double time() const { return flows_.front()->time(); }
  std::size_t realisations() const { return flows_.size(); }
  const continuum::FixedStepCouette& flow(std::size_t r) const { return *flows_[r]; }
  const DumbbellGrid& polymer(std::size_t r) const { return *polymers_[r]; }
  // The first polymer failure of any realisation (extension limit Q0, non-finite values), or nullptr.
  const char* failure() const;
  // Continues realisation r from a stored state (checkpoints): its dumbbells (all cells in
  // turn, DumbbellGrid::restore), then its flow, u^n and u^{n-1} after n steps
  // (FixedStepCouette::restore, which reads the stresses back from the restored dumbbells).
  void restore(std::size_t r, const std::vector<double>& dumbbells, const std::vector<double>& velocity,
               const std::vector<double>& previous_velocity, std::size_t steps);

 private:
  std::vector<std::unique_ptr<DumbbellGrid>> polymers_;
  std::vector<std::unique_ptr<continuum::FixedStepCouette>> flows_;
};

}  // namespace qflow::bcf
