#pragma once
// The seed paper's fluid as the SPH benchmarks run it (bench_sph.cpp, bench_sph_ranks.cpp):
// n^D particles, r_c for about 50 neighbours inside the cut-off, eta_s = 0.01, C5 = 1386 and
// C3 = 4.142e-3 (the defaults of particles/fluid.h), Wi = 1 in Lees–Edwards shear; the time
// step is the caller's (after any variant of the model).
#include <cmath>
#include <cstddef>

#include "particles/fluid.h"
#include "particles/viscous.h"

inline qflow::particles::FluidParticleParameters seed_paper_case(int dimension, std::size_t per_side, std::size_t dumbbells) {
  qflow::particles::FluidParticleParameters p;
  p.dimension = dimension;
  p.particles_per_side = per_side;
  const double m = std::pow(static_cast<double>(per_side), dimension);
  p.cutoff = dimension == 2 ? std::sqrt(50.0 / (M_PI * m)) : std::cbrt(50.0 / (4.0 / 3.0 * M_PI * m));
  p.viscous = qflow::particles::stated_viscous_coefficients(dimension, 0.01, 0.0);
  p.dumbbells = dumbbells;
  p.shear_rate = 1.0;
  return p;
}
