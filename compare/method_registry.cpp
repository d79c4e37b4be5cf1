#include "compare/method.h"
#include "compare/methods/couette_methods.h"
#include "compare/methods/ensemble_method.h"
#include "compare/methods/sph_method.h"

namespace qflow::compare {

const std::vector<MethodInfo>& registered_methods() {
  static const std::vector<MethodInfo> methods = {
      {"ensemble", "independent dumbbells in an imposed homogeneous velocity gradient", false, 10000,
       [](const Scene& scene) { return make_ensemble_method(scene); }},
      {"sph", "SPH fluid particles with one Q or N_d dumbbells each (the seed paper's model)", false, 1,
       [](const Scene& scene) { return make_sph_method(scene); }},
      {"continuum", "Oldroyd-B / FENE-P conformation tensor: on a grid (start-up Couette flow) or one cell (homogeneous flows)", true, 10000,
       [](const Scene& scene) { return make_continuum_method(scene); }},
      {"bcf", "Brownian configuration fields on a grid (start-up Couette flow)", false, 10000,
       [](const Scene& scene) { return make_bcf_method(scene); }},
      {"connffessit", "independent dumbbells in every grid cell (start-up Couette flow)", false, 10000,
       [](const Scene& scene) { return make_connffessit_method(scene); }},
  };
  return methods;
}

const MethodInfo& find_method(const std::string& name) {
  for (const auto& method : registered_methods())
    if (method.name == name) return method;
  std::string names;
  for (const auto& method : registered_methods()) names += (names.empty() ? "" : ", ") + method.name;
  throw SceneError("unknown method '" + name + "' (registered: " + names + ")");
}

}  // namespace qflow::compare
