#pragma once
// Dumbbells on the cells of the continuum grid (MODEL.md section 7), in dumbbell units
// (spring.h, stepper.h), in the two forms the grid methods take:
//
//   Brownian configuration fields (Hulsen, van Heel, van den Brule 1997): N_f fields Q_k(y);
//     in planar Couette flow u . grad Q_k = 0 (Q_k does not vary along x), so each field
//     obeys the dumbbell SDE (S1) at every cell with the cell's kappa, driven by a Wiener
//     increment dW_k that is the same at every cell. Noise key (noise.h): index = field k,
//     sub_index = 0; initial fields uniform in space, drawn from the spring's equilibrium
//     with index k: so a one-cell field set is the `ensemble` method's dumbbell set, bit for bit.
//   CONNFFESSIT (Laso and Ottinger 1993): N independent dumbbells per cell. Noise key: index =
//     cell j, sub_index = dumbbell i; initial configurations independent per cell, drawn with
//     index j * index_range + i.
//
// Dumbbell indices run over [first_dumbbell, first_dumbbell + dumbbells): independent
// realisations of one run take disjoint ranges below index_range. Every cell is advanced
// by the polymer/ steppers (one stepper per cell and step, with that cell's kappa), and its
// averages are summed over fixed blocks in a fixed order, so results are bit-identical at any
// thread count (cells and noise blocks are shared out by OpenMP).
//
// A grid may hold only some of its cells, [first, last) of DumbbellGridParameters::held_cells:
// a rank's share of a run split over ranks (stochastic_couette.h). It keeps, advances and
// averages the dumbbells of those cells alone, drawing their numbers by the keys above (a
// BCF grid draws every field's increment, which all its cells share); the averages of the
// other cells are set from the ranks that hold them (pack_cell, unpack_cell).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "continuum/couette.h"
#include "polymer/dumbbell_settings.h"
#include "polymer/ensemble.h"
#include "polymer/spring.h"
#include "polymer/stepper.h"

namespace qflow::bcf {

enum class NoiseCorrelation {
  configuration_fields,  // BCF: one increment per field, the same at every cell
  independent_cells,     // CONNFFESSIT: independent increments per cell and dumbbell
};

// DumbbellSettings::dumbbells: N_f fields, or N dumbbells per cell.
struct DumbbellGridParameters : polymer::DumbbellSettings {
  NoiseCorrelation correlation = NoiseCorrelation::configuration_fields;
  std::size_t cells = 32;
  std::uint32_t first_dumbbell = 0;  // this realisation's first index
  std::uint64_t index_range = 0;     // indices reserved over all realisations (0: dumbbells)
  // The cells this grid holds and advances, [first, last) (nullopt: every cell).
  std::optional<std::pair<std::size_t, std::size_t>> held_cells;
};

// Averages over one cell's dumbbells: the ensemble's moments (entries beyond D zero).
using CellMoments = polymer::EnsembleMoments;

class DumbbellGrid : public continuum::GridPolymer {
 public:
  static constexpr std::size_t block_size = 1024;  // as polymer::Ensemble::block_size

  static std::unique_ptr<DumbbellGrid> create(const DumbbellGridParameters& parameters);

  // The averages of every cell after the last advance() (at equilibrium before the first);
  // those of cells the grid does not hold as last set by unpack_cell.
  const std::vector<CellMoments>& moments() const { return moments_; }
  // Q of every dumbbell of cell j, row-major N x D (a held cell; std::out_of_range otherwise).
  virtual std::vector<double> configurations(std::size_t cell) const = 0;
  // Puts the grid back to a stored state (checkpoints): the configurations of every cell in
  // turn, configurations(0), configurations(1), ..., and steps_taken(), which keys the noise;
  // the grid takes its held cells' rows. A stored state is a sound one: no dumbbell
  // overstretched. Throws std::invalid_argument if the sizes do not fit.
  virtual void restore(const std::vector<double>& rows, std::uint64_t steps_taken) = 0;

  // Cell j's averages and how many of its dumbbells overstretched in the last advance, as
  // cell_values() doubles (polymer::pack_moments, then the count): what the ranks of a run
  // exchange after every advance. pack_cell reads a held cell, unpack_cell sets another.
  std::size_t cell_values() const { return polymer::moment_values(parameters_.dimension) + 1; }
  void pack_cell(std::size_t cell, double* out) const;
  void unpack_cell(std::size_t cell, const double* values);

  void stress(std::vector<double>& kramers_xy, std::vector<double>& kramers_n1) const override;
  const char* failure() const override;
  const DumbbellGridParameters& parameters() const { return parameters_; }
  std::uint64_t steps_taken() const { return steps_taken_; }

 protected:
  explicit DumbbellGrid(const DumbbellGridParameters& parameters)
      : parameters_(parameters),
        extension_exceeded_(std::string(polymer::display_name(parameters.spring.law)) +
                            " extension exceeded: dumbbells reached |Q| >= Q0") {}
  DumbbellGridParameters parameters_;
  std::string extension_exceeded_;  // failure() once a dumbbell is overstretched
  std::vector<CellMoments> moments_;
  std::vector<std::size_t> overstretched_;  // per cell, in the last advance
  std::uint64_t steps_taken_ = 0;
};

}  // namespace qflow::bcf
