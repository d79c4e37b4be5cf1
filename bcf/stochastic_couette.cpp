#include "bcf/stochastic_couette.h"

#include <algorithm>
#include <stdexcept>

namespace qflow::bcf {

StochasticCouette::StochasticCouette(const continuum::CouetteParameters& couette, DumbbellGridParameters polymer,
                                     std::size_t realisations, const ranks::Team& team)
    : team_(team), cells_(couette.cells) {
  if (realisations == 0) throw std::invalid_argument("start-up Couette: at least one realisation is needed");
  continuum::check_fixed_step(couette, polymer.dt);
  polymer.cells = couette.cells;
  polymer.index_range = static_cast<std::uint64_t>(realisations) * polymer.dumbbells;
  const auto [first, last] = team_.share(realisations * cells_);
  for (std::size_t r = 0; r < realisations; ++r) {
    polymer.first_dumbbell = static_cast<std::uint32_t>(r * polymer.dumbbells);
    // Realisation r's cells among this rank's: [first, last) less r J, clamped to [0, J).
    const auto clamp = [&](std::size_t item) { return std::clamp(item, r * cells_, (r + 1) * cells_) - r * cells_; };
    polymer.held_cells = std::pair<std::size_t, std::size_t>{clamp(first), clamp(last)};
    polymers_.push_back(DumbbellGrid::create(polymer));
  }
  share_cell_averages();  // the equilibrium averages of every cell, on every rank
  for (const auto& grid : polymers_)
    flows_.push_back(std::make_unique<continuum::FixedStepCouette>(couette, polymer.dt, *grid));
}

std::pair<std::size_t, std::size_t> StochasticCouette::held_items() const {
  return team_.share(polymers_.size() * cells_);
}

void StochasticCouette::share_cell_averages() {
  const std::size_t items = polymers_.size() * cells_, values = polymers_.front()->cell_values();
  const auto [first, last] = held_items();
  std::vector<double> local((last - first) * values);
  for (std::size_t k = first; k < last; ++k) polymers_[k / cells_]->pack_cell(k % cells_, &local[(k - first) * values]);
  const std::vector<double> all = team_.all_gather(local, items, values);
  for (std::size_t k = 0; k < items; ++k)
    if (k < first || k >= last) polymers_[k / cells_]->unpack_cell(k % cells_, &all[k * values]);
}

void StochasticCouette::step() {
  // Realisations are independent: shared out among the threads when this rank holds cells of
  // several (each then runs its cells on one thread; dynamically, since a rank's realisations
  // hold different numbers of its cells), the cells of the one realisation otherwise. The
  // averages cross between ranks on the main thread, between the two halves of the step.
  const std::size_t count = flows_.size();
  const auto [first, last] = held_items();
  const std::size_t busy = first == last ? 0 : (last - 1) / cells_ - first / cells_ + 1;
#pragma omp parallel for schedule(dynamic) if (busy > 1)
  for (std::size_t r = 0; r < count; ++r) flows_[r]->advance_polymer();
  share_cell_averages();
#pragma omp parallel for schedule(static) if (count > 1)
  for (std::size_t r = 0; r < count; ++r) flows_[r]->advance_velocity();
}

std::vector<std::vector<double>> StochasticCouette::dumbbells() const {
  const auto [first, last] = held_items();
  std::vector<double> local;
  for (std::size_t k = first; k < last; ++k) {
    const std::vector<double> rows = polymers_[k / cells_]->configurations(k % cells_);
    local.insert(local.end(), rows.begin(), rows.end());
  }
  const std::vector<double> all = team_.gather(local);  // the ranks' cells in order: every cell in order
  std::vector<std::vector<double>> out(polymers_.size());
  if (all.empty()) return out;
  const std::size_t per_realisation = all.size() / polymers_.size();
  for (std::size_t r = 0; r < out.size(); ++r)
    out[r].assign(all.begin() + static_cast<std::ptrdiff_t>(r * per_realisation),
                  all.begin() + static_cast<std::ptrdiff_t>((r + 1) * per_realisation));
  return out;
}

void StochasticCouette::restore(const std::vector<RealisationState>& states, std::size_t steps) {
  if (states.size() != polymers_.size())
    throw std::invalid_argument("start-up Couette: " + std::to_string(states.size()) + " stored realisations for " +
                                std::to_string(polymers_.size()));
  for (std::size_t r = 0; r < states.size(); ++r) polymers_[r]->restore(states[r].dumbbells, steps);
  share_cell_averages();
  for (std::size_t r = 0; r < states.size(); ++r)
    flows_[r]->restore(states[r].velocity, states[r].previous_velocity, steps);
}

const char* StochasticCouette::failure() const {
  for (const auto& polymer : polymers_)
    if (const char* reason = polymer->failure()) return reason;
  return nullptr;
}

}  // namespace qflow::bcf
