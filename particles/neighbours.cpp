#include "particles/neighbours.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace qflow::particles {

namespace {

template <int D>
double squared_distance(const Positions<D>& r, const Box& box, std::size_t i, std::size_t j) {
  double dr[D];
  for (int a = 0; a < D; ++a) dr[a] = r[a][i] - r[a][j];
  double unused_dvx = 0.0;
  box.nearest_image<D>(dr, unused_dvx);
  double r2 = 0.0;
  for (int a = 0; a < D; ++a) r2 += dr[a] * dr[a];
  return r2;
}

int wrap_cell(int c, int cells) { return ((c % cells) + cells) % cells; }

}  // namespace

template <int D>
int NeighbourList<D>::cells_per_side(const Box& box, double radius) {
  const double cells = std::floor(box.length / radius);
  if (!(cells >= 3.0)) {
    throw std::invalid_argument("neighbour list radius " + std::to_string(radius) +
                                " leaves fewer than 3 cells across the box of side " +
                                std::to_string(box.length) + " (the radius must be at most L/3)");
  }
  return static_cast<int>(std::min(cells, 1024.0));
}

// The stencil of i, by rows of cells in y (and z in 3D), each row's cells in x: for each run of
// cells seen through the same image (the integers k_x, k_y, k_z of box.h's nearest image; a
// row splits in two where it wraps around x), every member j of those cells, cell by cell and
// by index within a cell: one contiguous range of cell_members_ (cells are numbered x
// fastest). r_i - r_j is formed as nearest_image forms it (y image, offset, x image, z image:
// the same bits), from the positions in cell order, and appended without a branch.
template <int D>
std::size_t NeighbourList<D>::scan(std::size_t i, const Positions<D>& r, const Positions<D>& in_cells,
                                   const Box& box, std::uint32_t* out) const {
  const double radius2 = radius_ * radius_, length = box.length;
  const int n = cells_;
  const std::uint32_t own = cell_of_[i];
  const int cy = static_cast<int>((own / n) % n);
  const int cz = D == 3 ? static_cast<int>(own / (n * n)) : 0;
  const auto self = static_cast<std::uint32_t>(i);
  double position[D];
  for (int a = 0; a < D; ++a) position[a] = r[a][i];
  std::size_t found = 0;
  auto visit_run = [&](int x_first, int x_last, int y, int z, double ky, double kx, double kz) {
    const std::size_t row = static_cast<std::size_t>(n) * (static_cast<std::size_t>(y) + static_cast<std::size_t>(n) * z);
    for (std::uint32_t k = cell_start_[row + x_first]; k < cell_start_[row + x_last + 1]; ++k) {
      double dr[D];
      for (int a = 0; a < D; ++a) dr[a] = position[a] - in_cells[a][k];
      dr[1] -= ky * length;
      dr[0] -= ky * box.offset;
      dr[0] -= length * kx;
      if constexpr (D == 3) dr[2] -= length * kz;
      double r2 = 0.0;
      for (int a = 0; a < D; ++a) r2 += dr[a] * dr[a];
      const std::uint32_t j = cell_members_[k];
      out[found] = j;
      found += static_cast<std::size_t>(r2 < radius2 && j != self);
    }
  };
  for (int dy = -1; dy <= 1; ++dy) {
    int y = cy + dy;
    // A row across the y boundary is a Lees–Edwards image: the cells to search are those
    // around x_i shifted by the offset (image below: +offset, image above: -offset).
    double shift = 0.0, ky = 0.0;
    if (y < 0) {
      y += n;
      shift = box.offset;
      ky = -1.0;
    } else if (y >= n) {
      y -= n;
      shift = -box.offset;
      ky = 1.0;
    }
    const double centre = position[0] + shift;
    const int first = static_cast<int>(std::floor((centre - radius_) / cell_size_));
    const int last = static_cast<int>(std::floor((centre + radius_) / cell_size_));
    for (int dz = D == 3 ? -1 : 0; dz <= (D == 3 ? 1 : 0); ++dz) {
      const int z = wrap_cell(cz + dz, n);
      const double kz = static_cast<double>((cz + dz - z) / n);
      for (int cx = first; cx <= last;) {
        const int x = wrap_cell(cx, n);
        const int run = std::min(last - cx, n - 1 - x);  // more cells before the row wraps
        visit_run(x, x + run, y, z, ky, static_cast<double>((cx - x) / n), kz);  // cx seen as x: k_x
        cx += run + 1;
      }
    }
  }
  return found;
}

template <int D>
void NeighbourList<D>::build(const Positions<D>& r, const Box& box, double radius, std::size_t rows) {
  const std::size_t count = r[0].size();
  const std::size_t listed = std::min(rows, count);
  radius_ = radius;
  cells_ = cells_per_side(box, radius);
  cell_size_ = box.length / cells_;
  std::size_t total_cells = 1;
  for (int a = 0; a < D; ++a) total_cells *= static_cast<std::size_t>(cells_);

  // Counting sort of the particles into cells (serial: O(M), in index order).
  cell_of_.resize(count);
  cell_start_.assign(total_cells + 1, 0);
  for (std::size_t i = 0; i < count; ++i) {
    double x[D];
    for (int a = 0; a < D; ++a) x[a] = r[a][i];
    const std::array<int, D> c = cell_coordinates(x, cells_, cell_size_);
    std::size_t cell = 0;
    for (int a = D - 1; a >= 0; --a) cell = cell * cells_ + static_cast<std::size_t>(c[a]);
    cell_of_[i] = static_cast<std::uint32_t>(cell);
    ++cell_start_[cell + 1];
  }
  for (std::size_t c = 0; c < total_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_members_.resize(count);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < count; ++i) cell_members_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // The positions in cell order: the members of a stencil cell are read contiguously.
  Positions<D> in_cells;
  for (int a = 0; a < D; ++a) {
    in_cells[a].resize(count);
    for (std::size_t k = 0; k < count; ++k) in_cells[a][k] = r[a][cell_members_[k]];
  }
  // A row holds at most the members of its stencil: the fullest cell times the cells in x
  // (3 while cells are at least a radius wide) times the 3^(D-1) rows in y and z.
  std::uint32_t fullest = 0;
  for (std::size_t c = 0; c < total_cells; ++c) fullest = std::max(fullest, cell_start_[c + 1] - cell_start_[c]);
  const auto cells_in_x = static_cast<std::size_t>(2.0 * radius_ / cell_size_) + 2;
  const std::size_t longest_row = static_cast<std::size_t>(fullest) * cells_in_x * (D == 2 ? 3 : 9);

  // One pass over the stencil: each thread scans a contiguous block of particles into rows
  // of its own, and the blocks are joined in particle order, so the list is the same at any
  // thread count. (Counting first and filling second would scan every stencil twice.)
  offsets_.assign(listed + 1, 0);
  std::vector<std::vector<std::uint32_t>> rows_of_block;
#pragma omp parallel
  {
    const std::size_t blocks = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t block = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    rows_of_block.resize(blocks);  // the barrier at its end publishes the size
    std::vector<std::uint32_t>& rows = rows_of_block[block];
    std::size_t used = 0;
    for (std::size_t i = listed * block / blocks; i < listed * (block + 1) / blocks; ++i) {
      if (rows.size() < used + longest_row) rows.resize(2 * (used + longest_row));
      used += scan(i, r, in_cells, box, rows.data() + used);
      offsets_[i + 1] = used;  // within the block, made global below
    }
    rows.resize(used);
  }
  indices_.clear();
  for (std::size_t block = 0, first = 0; block < rows_of_block.size(); ++block) {
    const std::size_t last = listed * (block + 1) / rows_of_block.size();
    for (std::size_t i = first; i < last; ++i) offsets_[i + 1] += indices_.size();
    indices_.insert(indices_.end(), rows_of_block[block].begin(), rows_of_block[block].end());
    first = last;
  }
}

template <int D>
void NeighbourList<D>::restore(double radius, std::vector<std::size_t> offsets, std::vector<std::uint32_t> indices,
                               std::size_t particles) {
  if (offsets.empty() || offsets.front() != 0 || offsets.back() != indices.size() ||
      !std::is_sorted(offsets.begin(), offsets.end())) {
    throw std::invalid_argument("neighbour list rows: the offsets must rise from 0 to the number of entries (" +
                                std::to_string(indices.size()) + ")");
  }
  const std::size_t count = particles > 0 ? particles : offsets.size() - 1;
  for (std::uint32_t j : indices)
    if (j >= count) throw std::invalid_argument("neighbour list rows: entry " + std::to_string(j) +
                                                " is not one of the " + std::to_string(count) + " particles");
  radius_ = radius;
  offsets_ = std::move(offsets);
  indices_ = std::move(indices);
}

template <int D>
std::size_t NeighbourList<D>::bytes() const {
  return cell_start_.capacity() * sizeof(std::uint32_t) + cell_members_.capacity() * sizeof(std::uint32_t) +
         cell_of_.capacity() * sizeof(std::uint32_t) + offsets_.capacity() * sizeof(std::size_t) +
         indices_.capacity() * sizeof(std::uint32_t);
}

template <int D>
std::vector<std::vector<std::uint32_t>> brute_force_neighbours(const Positions<D>& r,
                                                               const Box& box, double radius) {
  const std::size_t count = r[0].size();
  std::vector<std::vector<std::uint32_t>> lists(count);
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t j = 0; j < count; ++j)
      if (j != i && squared_distance<D>(r, box, i, j) < radius * radius)
        lists[i].push_back(static_cast<std::uint32_t>(j));
  return lists;
}

template class NeighbourList<2>;
template class NeighbourList<3>;
template std::vector<std::vector<std::uint32_t>> brute_force_neighbours<2>(const Positions<2>&, const Box&, double);
template std::vector<std::vector<std::uint32_t>> brute_force_neighbours<3>(const Positions<3>&, const Box&, double);

}  // namespace qflow::particles
