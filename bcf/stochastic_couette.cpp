#include "bcf/stochastic_couette.h"

#include <stdexcept>

namespace qflow::bcf {

StochasticCouette::StochasticCouette(const continuum::CouetteParameters& couette,
                                     DumbbellGridParameters polymer, std::size_t realisations) {
  if (realisations == 0) throw std::invalid_argument("start-up Couette: at least one realisation is needed");
  continuum::check_fixed_step(couette, polymer.dt);
  polymer.cells = couette.cells;
  polymer.index_range = static_cast<std::uint64_t>(realisations) * polymer.dumbbells;
  for (std::size_t r = 0; r < realisations; ++r) {
    polymer.first_dumbbell = static_cast<std::uint32_t>(r * polymer.dumbbells);
    polymers_.push_back(DumbbellGrid::create(polymer));
    flows_.push_back(std::make_unique<continuum::FixedStepCouette>(couette, polymer.dt, *polymers_.back()));
  }
}

void StochasticCouette::step() {
  // Realisations are independent: shared out among the threads when there are several (each
  // then runs its cells on one thread), the cells of the one realisation otherwise.
  const std::size_t count = flows_.size();
#pragma omp parallel for schedule(static) if (count > 1)
  for (std::size_t r = 0; r < count; ++r) flows_[r]->step();
}

void StochasticCouette::restore(std::size_t r, const std::vector<double>& dumbbells,
                                const std::vector<double>& velocity,
                                const std::vector<double>& previous_velocity, std::size_t steps) {
  polymers_.at(r)->restore(dumbbells, steps);
  flows_.at(r)->restore(velocity, previous_velocity, steps);
}

const char* StochasticCouette::failure() const {
  for (const auto& polymer : polymers_)
    if (const char* reason = polymer->failure()) return reason;
  return nullptr;
}

}  // namespace qflow::bcf
