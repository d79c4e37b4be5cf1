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
  if (overstretched_ > 0) return extension_exceeded_.c_str();
  for (const auto& m : moments_)
    if (!m.kramers.allFinite()) return "non-finite dumbbell configuration (NaN or overflow)";
  return nullptr;
}

namespace {

template <int D>
class DumbbellGridOfDimension final : public DumbbellGrid {
 public:
  explicit DumbbellGridOfDimension(const DumbbellGridParameters& p) : DumbbellGrid(p) {
    const std::size_t n = p.dumbbells, cells = p.cells;
    for (auto& component : q_) component.resize(n * cells);
    if (p.correlation == NoiseCorrelation::independent_cells) {
      for (auto& component : xi_) component.resize(n * cells);
    } else {
      for (auto& component : xi_) component.resize(n);
    }
    const bool fields = p.correlation == NoiseCorrelation::configuration_fields;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      double q[D];
      for (std::size_t j = 0; j < cells; ++j) {
        // A field starts uniform in space; CONNFFESSIT dumbbells independently per cell.
        if (j == 0 || !fields) {
          const std::uint64_t id = fields ? p.first_dumbbell + i
                                          : j * p.index_range + p.first_dumbbell + i;
          polymer::equilibrium_configuration(D, p.spring, p.seed, static_cast<std::uint32_t>(id), q);
        }
        for (int a = 0; a < D; ++a) q_[a][j * n + i] = q[a];
      }
    }
    moments_.resize(cells);
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < cells; ++j) moments_[j] = cell_moments(j);
  }

  void advance(const std::vector<double>& kappa_xy) override {
    draw_increments();
    const std::size_t n = parameters_.dumbbells, cells = parameters_.cells;
    const bool fields = parameters_.correlation == NoiseCorrelation::configuration_fields;
    std::size_t overstretched = 0;
#pragma omp parallel for schedule(static) reduction(+ : overstretched)
    for (std::size_t j = 0; j < cells; ++j) {
      Tensor<D> kappa = Tensor<D>::Zero();
      kappa(0, 1) = kappa_xy[j];
      const polymer::Stepper<D> stepper =
          polymer::make_stepper<D>(parameters_.integrator, kappa, parameters_.spring, parameters_.dt);
      DumbbellBlock<D> block;
      block.count = n;
      std::array<const double*, D> xi_rows;
      for (int a = 0; a < D; ++a) {
        block.q[a] = q_[a].data() + j * n;
        xi_rows[a] = xi_[a].data() + (fields ? 0 : j * n);  // BCF: one increment for all cells
      }
      overstretched += std::visit([&](const auto& s) { return s.advance(block, xi_rows.data()); }, stepper);
      moments_[j] = cell_moments(j);
    }
    overstretched_ = overstretched;
    ++steps_taken_;
  }

  std::vector<double> configurations(std::size_t cell) const override {
    const std::size_t n = parameters_.dumbbells;
    std::vector<double> rows(n * D);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < D; ++a) rows[i * D + a] = q_[a][cell * n + i];
    return rows;
  }

  void restore(const std::vector<double>& rows, std::uint64_t steps_taken) override {
    const std::size_t n = parameters_.dumbbells, cells = parameters_.cells;
    if (rows.size() != cells * n * D) {
      throw std::invalid_argument("dumbbell grid: a restored state has " + std::to_string(rows.size()) +
                                  " values, the grid holds " + std::to_string(cells * n * D));
    }
    for (std::size_t k = 0; k < cells * n; ++k)
      for (int a = 0; a < D; ++a) q_[a][k] = rows[k * D + a];
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < cells; ++j) moments_[j] = cell_moments(j);
    overstretched_ = 0;
    steps_taken_ = steps_taken;
  }

 private:
  // The standard normals of this step (noise.h keying of the header above).
  void draw_increments() {
    const std::size_t n = parameters_.dumbbells, cells = parameters_.cells;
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
    // CONNFFESSIT: for each dumbbell i the bulk generator runs over the cells (index = cell,
    // sub_index = dumbbell); the values are then placed cell-major, a chunk of dumbbells at a
    // time so that each cell's row is written in runs of `chunk` consecutive doubles.
    constexpr std::size_t chunk = 64;
    const std::size_t chunks = (n + chunk - 1) / chunk;
#pragma omp parallel
    {
      std::array<std::vector<double>, D> across_cells;  // [a][(i - first) * cells + j]
      for (int a = 0; a < D; ++a) across_cells[a].resize(chunk * cells);
#pragma omp for schedule(static)
      for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t first = c * chunk, count = std::min(chunk, n - first);
        for (std::size_t i = 0; i < count; ++i) {
          std::array<double*, D> rows;
          for (int a = 0; a < D; ++a) rows[a] = across_cells[a].data() + i * cells;
          const auto draw = polymer::noise::cell_dumbbell(0, static_cast<std::uint32_t>(parameters_.first_dumbbell + first + i));
          polymer::noise::standard_normals(key, draw.index, draw.sub_index, steps_taken_, cells, D, rows.data());
        }
        for (int a = 0; a < D; ++a)
          for (std::size_t j = 0; j < cells; ++j)
            for (std::size_t i = 0; i < count; ++i) xi_[a][j * n + first + i] = across_cells[a][i * cells + j];
      }
    }
  }

  // The averages of cell j, summed as polymer::Ensemble sums them (blocks of block_size, the
  // block sums added in order), so one cell reproduces the ensemble's moments bit for bit.
  CellMoments cell_moments(std::size_t j) const {
    const std::size_t n = parameters_.dumbbells;
    const std::size_t blocks = (n + block_size - 1) / block_size;
    const polymer::Spring spring = parameters_.spring;
    std::array<const double*, D> rows;  // the cell's dumbbells
    for (int a = 0; a < D; ++a) rows[a] = q_[a].data() + j * n;
    CellMoments total;
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t first = b * block_size, last = std::min(n, first + block_size);
      polymer::add_block_moments(total, polymer::block_moments<D>(rows, first, last, spring));
    }
    total.conformation /= static_cast<double>(n);
    total.kramers /= static_cast<double>(n);
    return total;
  }

  std::array<std::vector<double>, D> q_;   // q_[a][j * N + i]: component a, cell j, dumbbell i
  std::array<std::vector<double>, D> xi_;  // this step's standard normals
};

}  // namespace

std::unique_ptr<DumbbellGrid> DumbbellGrid::create(const DumbbellGridParameters& parameters) {
  DumbbellGridParameters p = parameters;
  if (p.index_range == 0) p.index_range = p.first_dumbbell + p.dumbbells;
  if (p.dumbbells == 0) throw std::invalid_argument("dumbbell grid: at least one dumbbell or field is needed");
  if (p.cells == 0) throw std::invalid_argument("dumbbell grid: at least one cell is needed");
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
