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

template <int D>
template <class Visit>
void NeighbourList<D>::scan(std::size_t i, const Positions<D>& r, const Box& box,
                            Visit&& visit) const {
  const double radius2 = radius_ * radius_;
  const int n = cells_;
  const std::uint32_t own = cell_of_[i];
  const int cy = static_cast<int>((own / n) % n);
  const int cz = D == 3 ? static_cast<int>(own / (n * n)) : 0;
  auto visit_cell = [&](int cx, int y, int z) {
    const std::size_t cell = static_cast<std::size_t>(cx) + static_cast<std::size_t>(n) *
                             (static_cast<std::size_t>(y) + static_cast<std::size_t>(n) * z);
    for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
      const std::uint32_t j = cell_members_[k];
      if (j != i && squared_distance<D>(r, box, i, j) < radius2) visit(j);
    }
  };
  for (int dy = -1; dy <= 1; ++dy) {
    int y = cy + dy;
    // A row across the y boundary is a Lees–Edwards image: the cells to search are those
    // around x_i shifted by the offset (image below: +offset, image above: -offset).
    double shift = 0.0;
    if (y < 0) {
      y += n;
      shift = box.offset;
    } else if (y >= n) {
      y -= n;
      shift = -box.offset;
    }
    const double centre = r[0][i] + shift;
    const int first = static_cast<int>(std::floor((centre - radius_) / cell_size_));
    const int last = static_cast<int>(std::floor((centre + radius_) / cell_size_));
    for (int cx = first; cx <= last; ++cx) {
      if constexpr (D == 2) {
        visit_cell(wrap_cell(cx, n), y, 0);
      } else {
        for (int dz = -1; dz <= 1; ++dz) visit_cell(wrap_cell(cx, n), y, wrap_cell(cz + dz, n));
      }
    }
  }
}

template <int D>
void NeighbourList<D>::build(const Positions<D>& r, const Box& box, double radius) {
  const std::size_t count = r[0].size();
  radius_ = radius;
  cells_ = cells_per_side(box, radius);
  cell_size_ = box.length / cells_;
  std::size_t total_cells = 1;
  for (int a = 0; a < D; ++a) total_cells *= static_cast<std::size_t>(cells_);

  // Counting sort of the particles into cells (serial: O(M), in index order).
  cell_of_.resize(count);
  cell_start_.assign(total_cells + 1, 0);
  for (std::size_t i = 0; i < count; ++i) {
    std::size_t cell = 0;
    for (int a = D - 1; a >= 0; --a) {
      const int c = std::min(cells_ - 1, static_cast<int>(r[a][i] / cell_size_));
      cell = cell * cells_ + static_cast<std::size_t>(std::max(c, 0));
    }
    cell_of_[i] = static_cast<std::uint32_t>(cell);
    ++cell_start_[cell + 1];
  }
  for (std::size_t c = 0; c < total_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_members_.resize(count);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < count; ++i) cell_members_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // One pass over the stencil: each thread scans a contiguous block of particles into rows
  // of its own, and the blocks are joined in particle order, so the list is the same at any
  // thread count. (Counting first and filling second would scan every stencil twice.)
  offsets_.assign(count + 1, 0);
  std::vector<std::vector<std::uint32_t>> rows_of_block;
#pragma omp parallel
  {
    const std::size_t blocks = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t block = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    rows_of_block.resize(blocks);  // the barrier at its end publishes the size
    std::vector<std::uint32_t>& rows = rows_of_block[block];
    for (std::size_t i = count * block / blocks; i < count * (block + 1) / blocks; ++i) {
      scan(i, r, box, [&](std::uint32_t j) { rows.push_back(j); });
      offsets_[i + 1] = rows.size();  // within the block, made global below
    }
  }
  indices_.clear();
  for (std::size_t block = 0, first = 0; block < rows_of_block.size(); ++block) {
    const std::size_t last = count * (block + 1) / rows_of_block.size();
    for (std::size_t i = first; i < last; ++i) offsets_[i + 1] += indices_.size();
    indices_.insert(indices_.end(), rows_of_block[block].begin(), rows_of_block[block].end());
    first = last;
  }
}

template <int D>
void NeighbourList<D>::restore(double radius, std::vector<std::size_t> offsets, std::vector<std::uint32_t> indices) {
  if (offsets.empty() || offsets.front() != 0 || offsets.back() != indices.size() ||
      !std::is_sorted(offsets.begin(), offsets.end())) {
    throw std::invalid_argument("neighbour list rows: the offsets must rise from 0 to the number of entries (" +
                                std::to_string(indices.size()) + ")");
  }
  const std::size_t count = offsets.size() - 1;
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
