#pragma once
#include <memory>

#include "compare/method.h"
#include "ranks/team.h"

namespace qflow::compare {

// The `ensemble` method: polymer::Ensemble in the scene's homogeneous flow, its blocks of
// dumbbells split over the team's ranks.
std::unique_ptr<Method> make_ensemble_method(const Scene& scene, const ranks::Team& team);

}  // namespace qflow::compare
