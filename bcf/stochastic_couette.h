#pragma once
// Start-up Couette flow driven by dumbbells on the grid (BCF or CONNFFESSIT, dumbbell_grid.h),
// coupled to the momentum equation by the fixed-step scheme of continuum/couette.h, in R
// independent realisations: realisation r uses dumbbell (field) indices [r N, (r + 1) N) of
// the one noise stream, so realisations are independent and a run with R realisations
// contains the run with R - 1. Several realisations are shared out among the threads; a
// single one is threaded over its cells and noise blocks.
//
// Over the ranks of a team (ranks/team.h; DESIGN.md "One run over ranks") the unit of work is
// one cell of one realisation: the R x J cells, realisation-major, are shared among the ranks
// in contiguous shares, and each rank holds, advances and averages the dumbbells of its cells
// only. A cell's averages are computed whole on one rank, by the code and in the order of a
// single process, so they do not depend on how many ranks there are; after every polymer
// advance every cell's averages (and overstretched count) are gathered on every rank, and the
// momentum step of every realisation, deterministic and O(J), runs replicated on every rank.
// So every rank holds the same velocities, and they are the single-process bits at any rank
// count. Cells rather than fields or dumbbell blocks are the chunks because a cell's sum over
// its dumbbells is then never split (a run of 1000 fields has a single block of 1024) and what
// crosses the network per step, R J (2 D^2 + 2) doubles, does not grow with N; with several
// realisations a rank's cells are mostly whole realisations.
#include <cstddef>
#include <memory>
#include <vector>

#include "bcf/dumbbell_grid.h"
#include "continuum/couette.h"
#include "ranks/team.h"

namespace qflow::bcf {

class StochasticCouette {
 public:
  // polymer.cells, first_dumbbell, index_range and held_cells are set here from couette,
  // realisations and the team.
  StochasticCouette(const continuum::CouetteParameters& couette, DumbbellGridParameters polymer,
                    std::size_t realisations, const ranks::Team& team = ranks::Team::alone());

  // On a team of several ranks step(), restore() and dumbbells() are collectives: every rank
  // makes them, in the same order.
  void step();
  double time() const { return flows_.front()->time(); }
  std::size_t realisations() const { return flows_.size(); }
  const continuum::FixedStepCouette& flow(std::size_t r) const { return *flows_[r]; }
  // The first polymer failure of any realisation (extension limit Q0, non-finite values), or nullptr.
  const char* failure() const;

  // One realisation's stored state (checkpoints): its dumbbells (all cells in turn, as
  // DumbbellGrid::restore takes them), u^n and u^{n-1}.
  struct RealisationState {
    std::vector<double> dumbbells, velocity, previous_velocity;
  };
  // Every realisation's dumbbells, as in RealisationState, on the team's leader; the other
  // ranks get empty rows.
  std::vector<std::vector<double>> dumbbells() const;
  // Continues every realisation from its stored state after n steps: the dumbbells (each rank
  // takes its cells), then the flows (FixedStepCouette::restore, which reads the stresses back
  // from the restored dumbbells).
  void restore(const std::vector<RealisationState>& states, std::size_t steps);

 private:
  // This rank's cells, [first, last) in the realisation-major order of every cell.
  std::pair<std::size_t, std::size_t> held_items() const;
  // Every cell's averages from the rank that holds it, on every rank.
  void share_cell_averages();

  ranks::Team team_;
  std::size_t cells_;
  std::vector<std::unique_ptr<DumbbellGrid>> polymers_;
  std::vector<std::unique_ptr<continuum::FixedStepCouette>> flows_;
};

}  // namespace qflow::bcf
