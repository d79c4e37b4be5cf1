#pragma once
// Neighbour lists through cell lists that see the Lees–Edwards images (box.h). The list of
// particle i holds every j != i whose nearest image lies closer than the list radius
// (r_c plus a skin), in a fixed order (cells scanned in a fixed order, particles in a cell by
// index), stored compressed (CSR). Built in parallel, with the same result at any thread
// count. A brute-force search over all pairs is kept for the tests.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "particles/box.h"

namespace qflow::particles {

template <int D>
using Positions = std::array<std::vector<double>, D>;  // structure of arrays: r[a][i]

template <int D>
class NeighbourList {
 public:
  // Cells per side for a list radius: floor(L / radius), at least 3 (std::invalid_argument
  // otherwise: a radius above L/3 leaves too few cells for the 3^D stencil).
  static int cells_per_side(const Box& box, double radius);

  // The rows of the first `rows` particles (all of them by default: a fluid on one process);
  // every particle in r is sorted into the cells and may appear in those rows. Over MPI ranks
  // (fluid/decomposition.h) the first `rows` are a brick's own particles and the rest its
  // ghosts, each group in the order of the particles' global ids, so that a cell lists its
  // members in id order as on one process.
  void build(const Positions<D>& r, const Box& box, double radius, std::size_t rows = SIZE_MAX);

  // The cell (along x, y, z) that holds position x in the grid of `cells` cells of side
  // cell_size per axis: the one rule the list and the bricks of a decomposed fluid share.
  static std::array<int, D> cell_coordinates(const double* x, int cells, double cell_size) {
    std::array<int, D> c;
    for (int a = 0; a < D; ++a) c[a] = std::max(0, std::min(cells - 1, static_cast<int>(x[a] / cell_size)));
    return c;
  }

  std::size_t particles() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  const std::uint32_t* begin(std::size_t i) const { return indices_.data() + offsets_[i]; }
  std::size_t size(std::size_t i) const { return offsets_[i + 1] - offsets_[i]; }
  std::size_t pairs() const { return indices_.size(); }  // every pair counted twice
  double radius() const { return radius_; }
  std::size_t bytes() const;

  // The compressed rows as they stand (for a checkpoint), and a list set from such rows: a
  // restored run sums every pair in the same order as the run it continues.
  const std::vector<std::size_t>& row_offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& row_indices() const { return indices_; }
  // Entries must be below `particles` (the rows' count by default: one process).
  void restore(double radius, std::vector<std::size_t> offsets, std::vector<std::uint32_t> indices,
               std::size_t particles = 0);

 private:
  // Writes every j != i within the radius to out, in the list's order, and returns their
  // number; in_cells holds the positions in the order of cell_members_.
  std::size_t scan(std::size_t i, const Positions<D>& r, const Positions<D>& in_cells, const Box& box,
                   std::uint32_t* out) const;

  int cells_ = 0;
  double radius_ = 0.0, cell_size_ = 0.0;
  std::vector<std::uint32_t> cell_start_, cell_members_, cell_of_;
  std::vector<std::size_t> offsets_;
  std::vector<std::uint32_t> indices_;
};

// Every j != i within the radius of each i, by testing all pairs (nearest image): the
// reference the cell lists are tested against. Lists sorted by index.
template <int D>
std::vector<std::vector<std::uint32_t>> brute_force_neighbours(const Positions<D>& r,
                                                               const Box& box, double radius);

}  // namespace qflow::particles
