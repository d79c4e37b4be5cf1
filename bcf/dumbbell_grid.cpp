#include "bcf/dumbbell_grid.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "polymer/ensemble.h"
#include "polymer/noise.h"

namespace qflow::bcf {

using polymer::DumbbellBlock;
using polymer::Tensor;
using polymer::Vector;

void DumbbellGrid::stress(std::vector<double>& kramers_xy, std::vector<double>& kramers_n1) const {
  // Kramers extra stress per unit n kT: <Q f(Q)> - I (MODEL.md section 2, tension positive).
  for (std::size_t j = 0; j < moments_.size(); ++j) {
    kramers_xy[j] = moments_[j].kramers(0, 1);
    kramers_n1[j] = moments_[j].kramers(0, 0) - moments_[j].kramers(1, 1);
  }
}

const char* DumbbellGrid::failure() const {
  for (std::size_t count : overstretched_)
    if (count > 0) return extension_exceeded_.c_str();
  for (const auto& m : moments_)
    if (!m.kramers.allFinite()) return "non-finite dumbbell configuration (NaN or overflow)";
  return nullptr;
}

void DumbbellGrid::pack_cell(std::size_t cell, double* out) const {
  polymer::pack_moments(moments_.at(cell), parameters_.dimension, out);
  out[cell_values() - 1] = static_cast<double>(overstretched_[cell]);  // exact below 2^53
}

void DumbbellGrid::unpack_cell(std::size_t cell, const double* values) {
  moments_.at(cell) = polymer::unpack_moments(values, parameters_.dimension);
  overstretched_[cell] = static_cast<std::size_t>(values[cell_values() - 1]);
}

namespace {

template <int D>
class DumbbellGridOfDimension final : public DumbbellGrid {
 public:
  explicit DumbbellGridOfDimension(const DumbbellGridParameters& p)
      : DumbbellGrid(p), first_cell_(p.held_cells->first), held_(p.held_cells->second - p.held_cells->first) {
    const std::size_t n = p.dumbbells;
    const bool fields = p.correlation == NoiseCorrelation::configuration_fields;
    for (auto& component : q_) component.resize(n * held_);
    // This step's normals for the held cells: BCF one increment per field, for all its cells.
    for (auto& component : xi_) component.resize(held_ == 0 ? 0 : fields ? n : n * held_);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      double q[D];
      for (std::size_t h = 0; h < held_; ++h) {
        // A field starts uniform in space; CONNFFESSIT dumbbells independently per cell.
        if (h == 0 || !fields) {
          const std::uint64_t id = fields ? p.first_dumbbell + i
                                          : (first_cell_ + h) * p.index_range + p.first_dumbbell + i;
          polymer::equilibrium_configuration(D, p.spring, p.seed, static_cast<std::uint32_t>(id), q);
        }
        for (int a = 0; a < D; ++a) q_[a][h * n + i] = q[a];
      }
    }
    moments_.resize(p.cells);
    overstretched_.assign(p.cells, 0);
    average_held_cells();
  }

  void advance(const std::vector<double>& kappa_xy) override {
    draw_increments();
    const std::size_t n = parameters_.dumbbells;
    const bool fields = parameters_.correlation == NoiseCorrelation::configuration_fields;
#pragma omp parallel for schedule(static)
    for (std::size_t h = 0; h < held_; ++h) {
      const std::size_t j = first_cell_ + h;
      Tensor<D> kappa = Tensor<D>::Zero();
      kappa(0, 1) = kappa_xy[j];
      const polymer::Stepper<D> stepper =
          polymer::make_stepper<D>(parameters_.integrator, kappa, parameters_.spring, parameters_.dt);
      DumbbellBlock<D> block;
      block.count = n;
      std::array<const double*, D> xi_rows;
      for (int a = 0; a < D; ++a) {
        block.q[a] = q_[a].data() + h * n;
        xi_rows[a] = xi_[a].data() + (fields ? 0 : h * n);  // BCF: one increment for all cells
      }
      overstretched_[j] = std::visit([&](const auto& s) { return s.advance(block, xi_rows.data()); }, stepper);
      moments_[j] = cell_moments(h);
    }
    ++steps_taken_;
  }

  std::vector<double> configurations(std::size_t cell) const override {
    if (cell < first_cell_ || cell >= first_cell_ + held_)
      throw std::out_of_range("dumbbell grid: cell " + std::to_string(cell) + " is not held here");
    const std::size_t n = parameters_.dumbbells, h = cell - first_cell_;
    std::vector<double> rows(n * D);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < D; ++a) rows[i * D + a] = q_[a][h * n + i];
    return rows;
  }

  void restore(const std::vector<double>& rows, std::uint64_t steps_taken) override {
    const std::size_t n = parameters_.dumbbells, cells = parameters_.cells;
    if (rows.size() != cells * n * D) {
      throw std::invalid_argument("dumbbell grid: a restored state has " + std::to_string(rows.size()) +
                                  " values, the grid holds " + std::to_string(cells * n * D));
    }
    const std::size_t offset = first_cell_ * n;  // the first held dumbbell among every cell's
    for (std::size_t k = 0; k < held_ * n; ++k)
      for (int a = 0; a < D; ++a) q_[a][k] = rows[(offset + k) * D + a];
    overstretched_.assign(cells, 0);
    average_held_cells();
    steps_taken_ = steps_taken;
  }

 private:
  // The standard normals of this step for the held cells (noise.h keying of the header above).
  void draw_increments() {
    if (held_ == 0) return;
    const std::size_t n = parameters_.dumbbells;
    const polymer::noise::Key key{parameters_.seed, polymer::noise::Stream::dumbbell_increment};
    if (parameters_.correlation == NoiseCorrelation::configuration_fields) {
      const std::size_t blocks = (n + block_size - 1) / block_size;
#pragma omp parallel for schedule(static)
      for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t first = b * block_size;
        std::array<double*, D> rows;
        for (int a = 0; a < D; ++a) rows[a] = xi_[a].data() + first;
        const auto draw = polymer::noise::configuration_field(static_cast<std::uint32_t>(parameters_.first_dumbbell + first));
        polymer::noise::standard_normals(key, draw.index, draw.sub_index, steps_taken_,
                                         std::min(block_size, n - first), D, rows.data());
      }
      return;
    }
    // CONNFFESSIT: for each dumbbell i the bulk generator runs over the held cells (index =
    // cell, sub_index = dumbbell); the values are then placed cell-major, a chunk of dumbbells
    // at a time so that each cell's row is written in runs of `chunk` consecutive doubles.
    constexpr std::size_t chunk = 64;
    const std::size_t chunks = (n + chunk - 1) / chunk;
#pragma omp parallel
    {
      std::array<std::vector<double>, D> across_cells;  // [a][(i - first) * held_ + h]
      for (int a = 0; a < D; ++a) across_cells[a].resize(chunk * held_);
#pragma omp for schedule(static)
      for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t first = c * chunk, count = std::min(chunk, n - first);
        for (std::size_t i = 0; i < count; ++i) {
          std::array<double*, D> rows;
          for (int a = 0; a < D; ++a) rows[a] = across_cells[a].data() + i * held_;
          const auto draw = polymer::noise::cell_dumbbell(static_cast<std::uint32_t>(first_cell_),
                                                          static_cast<std::uint32_t>(parameters_.first_dumbbell + first + i));
          polymer::noise::standard_normals(key, draw.index, draw.sub_index, steps_taken_, held_, D, rows.data());
        }
        for (int a = 0; a < D; ++a)
          for (std::size_t h = 0; h < held_; ++h)
            for (std::size_t i = 0; i < count; ++i) xi_[a][h * n + first + i] = across_cells[a][i * held_ + h];
      }
    }
  }

  void average_held_cells() {
#pragma omp parallel for schedule(static)
    for (std::size_t h = 0; h < held_; ++h) moments_[first_cell_ + h] = cell_moments(h);
  }

  // The averages of held cell h, summed as polymer::Ensemble sums them (blocks of block_size,
  // the block sums added in order), so one cell reproduces the ensemble's moments bit for bit.
  CellMoments cell_moments(std::size_t h) const {
    const std::size_t n = parameters_.dumbbells;
    const std::size_t blocks = (n + block_size - 1) / block_size;
    const polymer::Spring spring = parameters_.spring;
    std::array<const double*, D> rows;  // the cell's dumbbells
    for (int a = 0; a < D; ++a) rows[a] = q_[a].data() + h * n;
    CellMoments total;
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t first = b * block_size, last = std::min(n, first + block_size);
      polymer::add_block_moments(total, polymer::block_moments<D>(rows, first, last, spring));
    }
    total.conformation /= static_cast<double>(n);
    total.kramers /= static_cast<double>(n);
    return total;
  }

  std::size_t first_cell_, held_;          // the held cells [first_cell_, first_cell_ + held_)
  std::array<std::vector<double>, D> q_;   // q_[a][h * N + i]: component a, held cell h, dumbbell i
  std::array<std::vector<double>, D> xi_;  // this step's standard normals
};

}  // namespace

std::unique_ptr<DumbbellGrid> DumbbellGrid::create(const DumbbellGridParameters& parameters) {
  DumbbellGridParameters p = parameters;
  if (p.index_range == 0) p.index_range = p.first_dumbbell + p.dumbbells;
  if (p.dumbbells == 0) throw std::invalid_argument("dumbbell grid: at least one dumbbell or field is needed");
  if (p.cells == 0) throw std::invalid_argument("dumbbell grid: at least one cell is needed");
  if (!p.held_cells) p.held_cells = std::pair<std::size_t, std::size_t>{0, p.cells};
  if (p.held_cells->first > p.held_cells->second || p.held_cells->second > p.cells)
    throw std::invalid_argument("dumbbell grid: the held cells are not a range of its cells");
  if (p.first_dumbbell + p.dumbbells > p.index_range)
    throw std::invalid_argument("dumbbell grid: dumbbell indices beyond the reserved index range");
  const std::uint64_t largest_index = p.correlation == NoiseCorrelation::independent_cells
                                          ? p.cells * p.index_range
                                          : p.index_range;
  if (largest_index > 0xffffffffull) {
    throw std::invalid_argument("dumbbell grid: " + std::to_string(largest_index) +
                                " dumbbell indices (cells x dumbbells x realisations) exceed the "
                                "noise key's 2^32 - 1");
  }
  switch (p.dimension) {
    case 2: return std::make_unique<DumbbellGridOfDimension<2>>(p);
    case 3: return std::make_unique<DumbbellGridOfDimension<3>>(p);
    default: throw std::invalid_argument("dimension must be 2 or 3, got " + std::to_string(p.dimension));
  }
}

}  // namespace qflow::bcf
