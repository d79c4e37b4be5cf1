#pragma once
#include <memory>

#include "compare/method.h"

namespace qflow::compare {

// The `continuum` method on a homogeneous scene: the Oldroyd-B or FENE-P conformation tensor
// of one cell in the imposed flow (continuum/homogeneous.h), the deterministic cross-check of
// the `ensemble` method. Start-up Couette scenes go to the grid solver (couette_methods.h).
std::unique_ptr<Method> make_homogeneous_continuum_method(const Scene& scene);

}  // namespace qflow::compare
