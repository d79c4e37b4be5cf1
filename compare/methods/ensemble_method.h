#pragma once
#include <memory>

#include "compare/method.h"

namespace qflow::compare {

// The `ensemble` method: polymer::Ensemble in the scene's homogeneous flow.
std::unique_ptr<Method> make_ensemble_method(const Scene& scene);

}  // namespace qflow::compare
