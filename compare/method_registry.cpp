#include "compare/method.h"
#include "compare/methods/ensemble_method.h"

namespace qflow::compare {

const std::vector<MethodInfo>& registered_methods() {
  static const std::vector<MethodInfo> methods = {
      {"ensemble", "independent dumbbells in an imposed homogeneous velocity gradient",
       [](const Scene& scene) { return make_ensemble_method(scene); }},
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
