#pragma once
// What plan_comparison refuses a scene with some overrides for (the SceneError's text), or ""
// when it plans the comparison: the refusal tests of a comparison's own keys.
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/scene.h"

namespace qflow::testing {

inline std::string plan_refusal(const std::vector<std::string>& overrides, const std::string& scene = "sph-shear") {
  try {
    compare::plan_comparison(scene, overrides);
  } catch (const compare::SceneError& error) {
    return error.what();
  }
  return "";
}

}  // namespace qflow::testing
