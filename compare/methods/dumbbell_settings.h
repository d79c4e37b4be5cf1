#pragma once
// The scene's dumbbells (polymer/dumbbell_settings.h), read once for every method's adapter.
#include "compare/scene.h"
#include "polymer/dumbbell_settings.h"

namespace qflow::compare {

inline polymer::DumbbellSettings dumbbell_settings(const Scene& scene) {
  polymer::DumbbellSettings s;
  s.dimension = scene.dimension;
  s.dumbbells = scene.polymer.dumbbells;
  s.spring = scene.spring();
  s.integrator = scene.integrator();
  s.dt = scene.time.dt;
  s.seed = scene.seed;
  return s;
}

}  // namespace qflow::compare
