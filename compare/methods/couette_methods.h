#pragma once
#include <memory>

#include "compare/method.h"

namespace qflow::compare {

// The grid methods of start-up Couette flow (flow.type = "startup-couette", keys under
// [couette]; continuum/couette.h):
//   continuum    Oldroyd-B (Hookean) or FENE-P (FENE) conformation tensor, ARKODE
//   bcf          Brownian configuration fields, polymer.dumbbells fields
//   connffessit  polymer.dumbbells independent dumbbells per grid cell
std::unique_ptr<Method> make_continuum_method(const Scene& scene);
std::unique_ptr<Method> make_bcf_method(const Scene& scene);
std::unique_ptr<Method> make_connffessit_method(const Scene& scene);

}  // namespace qflow::compare
