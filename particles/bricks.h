#pragma once
// The bricks of a fluid decomposed over MPI ranks (fluid/decomposition.h): the neighbour
// list's grid of n cells per side (neighbours.h: cells at least a list radius wide) cut into
// P_x x P_y (x P_z) bricks of whole cells, one per rank, P_x P_y P_z = R. Each rank owns the
// particles in the cells of its brick at the last list rebuild, and holds as ghosts the
// particles of every cell that a scan from its brick can visit (its halo). A brick is at least
// one cell thick: the ghost width, r_c + skin, is at most a cell, so ghosts come from the
// bricks next to it (across the Lees–Edwards boundary, from the bricks the offset lines up).
#include <array>
#include <cstddef>
#include <vector>

namespace qflow::particles {

class Bricks {
 public:
  // The layout of `ranks` bricks over a grid of `cells` per side in `dimension` D: of the ways
  // to write R = P_x P_y (P_z) with every P_a <= n, the one with the least halo (the smallest
  // sum of P_a for a cube), ties to more cuts along x, then y (no cut across the sheared y
  // boundary where another will do). Throws std::invalid_argument naming R, n and what is
  // allowed when no layout leaves every brick a cell thick.
  Bricks(int dimension, int cells, int ranks);

  int ranks() const { return ranks_; }
  int cells() const { return cells_; }  // per side
  const std::array<int, 3>& per_axis() const { return per_axis_; }  // P_x, P_y, P_z (1 beyond D)

  // The rank whose brick holds cell (cx, cy, cz) (each in [0, n)).
  int rank_of(const std::array<int, 3>& cell) const;

  // The ranks other than `self` that need cell c as a ghost (sorted, no repeats): the owners of
  // every cell b whose scan may visit c (neighbours.h: the 3^D stencil, and across the y
  // boundary the cells around x shifted by the Lees–Edwards offset, by a cell to spare on each
  // side against round-off). offset_cells is the box's offset over the cell size (0 without
  // shear); sheared: whether the box is Lees–Edwards.
  std::vector<int> ghost_destinations(const std::array<int, 3>& c, bool sheared, double offset_cells,
                                      double radius_cells, int self) const;

 private:
  int dimension_, cells_, ranks_;
  std::array<int, 3> per_axis_ = {1, 1, 1};
  std::array<std::vector<int>, 3> brick_of_cell_;  // along each axis: the brick index of each cell
};

}  // namespace qflow::particles
