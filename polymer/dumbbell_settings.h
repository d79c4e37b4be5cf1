#pragma once
// What every method that carries dumbbells needs to know of them: the space dimension, how many
// (an ensemble, per particle, per grid cell, or configuration fields), the spring law, the SDE
// stepper, the time step (lambda_H) and the noise seed. A method's parameters extend it, so the
// scene is read into it once (compare/methods/dumbbell_settings.h) for every adapter.
#include <cstddef>
#include <cstdint>

#include "polymer/spring.h"
#include "polymer/stepper.h"

namespace qflow::polymer {

struct DumbbellSettings {
  int dimension = 2;                 // 2 or 3
  std::size_t dumbbells = 1000;
  Spring spring;
  Integrator integrator = Integrator::exact_linear;
  double dt = 0.01;                  // in lambda_H
  std::uint32_t seed = 1;
};

}  // namespace qflow::polymer
