#include "particles/bricks.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ranks/team.h"

namespace qflow::particles {

namespace {

int wrap(int c, int n) { return ((c % n) + n) % n; }

}  // namespace

Bricks::Bricks(int dimension, int cells, int ranks) : dimension_(dimension), cells_(cells), ranks_(ranks) {
  if (ranks < 1) throw std::invalid_argument("a decomposed fluid needs at least one rank");
  // The least halo: the smallest P_x + P_y + P_z; ties to more cuts along x, then y.
  std::array<int, 3> best_key = {0, 0, 0};
  bool found = false;
  for (int px = 1; px <= std::min(ranks, cells); ++px) {
    if (ranks % px != 0) continue;
    const int rest = ranks / px;
    for (int py = 1; py <= std::min(rest, cells); ++py) {
      const int pz = rest / py;
      if (rest % py != 0 || pz > cells || (dimension == 2 && pz != 1)) continue;
      const std::array<int, 3> key = {px + py + pz, -px, -py};
      if (!found || key < best_key) {
        found = true;
        best_key = key;
        per_axis_ = {px, py, pz};
      }
    }
  }
  if (!found) {
    throw std::invalid_argument(
        std::to_string(ranks) + " ranks cannot cut the fluid's " + std::to_string(cells) + (dimension == 2 ? "^2" : "^3") +
        " neighbour-list cells into bricks at least one cell (the ghost width r_c + skin) thick: R must be a product of " +
        std::to_string(dimension) + " factors of at most " + std::to_string(cells) +
        " each; use fewer ranks, or more particles per side");
  }
  for (int a = 0; a < 3; ++a) {
    brick_of_cell_[a].assign(static_cast<std::size_t>(a < dimension ? cells : 1), 0);
    for (int p = 0; p < per_axis_[a]; ++p) {
      const auto [first, last] = ranks::share_of(brick_of_cell_[a].size(), p, per_axis_[a]);
      for (std::size_t c = first; c < last; ++c) brick_of_cell_[a][c] = p;
    }
  }
}

int Bricks::rank_of(const std::array<int, 3>& cell) const {
  int p[3];
  for (int a = 0; a < 3; ++a) p[a] = a < dimension_ ? brick_of_cell_[a][static_cast<std::size_t>(cell[a])] : 0;
  return p[0] + per_axis_[0] * (p[1] + per_axis_[1] * p[2]);
}

// The cells b that may scan c, row by row: b in row c_y - e scans row c_y with the step e of
// the stencil. Without a wrap in y that is the 3^D stencil about c. A scan from the top row
// (e = +1, c in the bottom row) looks at the bottom row around x_b - offset, so b lies around
// c_x + offset; from the bottom row (e = -1, c in the top row) around c_x - offset. Over a
// cell of x_b a scan covers [x_b - t - rho - 1, x_b + 1 - t + rho] in cells (t the offset, rho
// the list radius, both in cells; neighbours.h floors both ends), so b_x lies in
// [c_x + t - rho - 1, c_x + t + rho + 1], taken a cell wider on each side.
std::vector<int> Bricks::ghost_destinations(const std::array<int, 3>& c, bool sheared, double offset_cells,
                                            double radius_cells, int self) const {
  std::vector<int> ranks;
  const int n = cells_;
  const int z_steps = dimension_ == 3 ? 1 : 0;
  for (int e = -1; e <= 1; ++e) {
    const int row = c[1] - e;
    int first = c[0] - 1, last = c[0] + 1;
    if (sheared && (row < 0 || row >= n)) {
      const double centre = c[0] + (row < 0 ? offset_cells : -offset_cells);
      first = static_cast<int>(std::floor(centre - radius_cells)) - 2;
      last = static_cast<int>(std::floor(centre + radius_cells)) + 2;
    }
    last = std::min(last, first + n - 1);  // a row of the grid at most once
    for (int dz = -z_steps; dz <= z_steps; ++dz)
      for (int x = first; x <= last; ++x) {
        const int rank = rank_of({wrap(x, n), wrap(row, n), dimension_ == 3 ? wrap(c[2] + dz, n) : 0});
        if (rank != self) ranks.push_back(rank);
      }
  }
  std::sort(ranks.begin(), ranks.end());
  ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
  return ranks;
}

}  // namespace qflow::particles
