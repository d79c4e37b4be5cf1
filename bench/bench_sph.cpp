// Throughput of the SPH fluid particles (particles/fluid.h) in 2D Lees–Edwards shear with the
// seed paper's parameters (C5 = 1386, eta_s = 0.01, C3 = 4.142e-3, Wi = 1, about 50
// neighbours inside r_c): particle-steps per second and per core, time per neighbour-list
// entry and per pair inside r_c, list rebuilds per step and memory per particle, for M = 2500
// and 40,000 particles, one Q or N_d = 16 dumbbells per particle, 1 and 2 threads; and 3D at
// 34^3 = 39,304 particles. Measures and prints; asserts nothing. Per CPU-second as well as
// per wall-second: on a shared machine the first is what the code costs.
//
// Roofline of the pair loop (2D, one list entry): it loads a 4-byte index and 8 doubles of
// the neighbour (r, v, Pi/d^2 packed, V: 68 bytes, from L2: the arrays of 2500 particles fit)
// and does about 70 flops (nearest image 9, r^2 and sqrt 4, kernel 4, pressure and polymer 11,
// viscous 9, continuity 4, Eq. 28 gradient 8, accumulation 13 with their adds), so about
// 1 flop per byte: far from the L2 bandwidth, it is bound by scalar arithmetic (sqrt and the
// adds), and the next factor would come from SIMD lanes, which GCC 12 does not yet produce
// for this loop.
//
//   build/bench/bench_sph            (about a minute)
//   build/bench/bench_sph 0          (the 2D M = 2500 single-Q case alone, one thread)
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "particles/fluid.h"

namespace {

using namespace qflow::particles;

// CPU time of the whole process (every thread): on a shared machine the figure per
// CPU-second is what the code costs, whatever else is running.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Case {
  int dimension;
  std::size_t per_side;
  std::size_t dumbbells;
};

void measure(const Case& c, int threads, double seconds) {
  omp_set_num_threads(threads);
  FluidParticleParameters p;
  p.dimension = c.dimension;
  p.particles_per_side = c.per_side;
  const double m = std::pow(static_cast<double>(c.per_side), c.dimension);
  p.cutoff = c.dimension == 2 ? std::sqrt(50.0 / (M_PI * m)) : std::cbrt(50.0 / (4.0 / 3.0 * M_PI * m));
  p.viscous = stated_viscous_coefficients(c.dimension, 0.01, 0.0);
  p.dumbbells = c.dumbbells;
  p.shear_rate = 1.0;
  p.dt = 0.9 * time_step_limits(p).limit();
  auto f = FluidParticles::create(p);
  for (int n = 0; n < 20; ++n) f->step();  // warm-up: first list rebuilds, caches
  const std::uint64_t builds_before = f->list_builds();
  std::size_t steps = 0;
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  double elapsed = 0.0;
  do {
    f->step();
    ++steps;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } while (elapsed < seconds);
  const double cpu = process_cpu_seconds() - cpu_start;
  const double particle_steps = static_cast<double>(steps) * m / elapsed;
  const double entries = static_cast<double>(f->neighbour_pairs());
  const double inside = entries * std::pow(p.cutoff / p.list_radius(), c.dimension);
  std::printf("%dD M = %6.0f  N_d = %2zu  threads %d: %9.3g particle-steps/s (%9.3g per core, %9.3g per CPU-second)  "
              "%5.1f ns per list entry, %5.1f ns per pair in r_c (%.0f entries, ~%.0f in r_c per particle)  "
              "rebuild every %.1f steps  %4.0f B/particle\n",
              c.dimension, m, c.dumbbells, threads, particle_steps, particle_steps / threads,
              static_cast<double>(steps) * m / cpu,
              1e9 * elapsed * threads / (steps * entries), 1e9 * elapsed * threads / (steps * inside),
              entries / m, inside / m,
              static_cast<double>(steps) / std::max<double>(1.0, static_cast<double>(f->list_builds() - builds_before)),
              static_cast<double>(f->state_bytes()) / m);
}

}  // namespace

// With an argument N, only the N-th case (0: 2D 2500 single-Q) on one thread, for quick looks.
int main(int argc, char** argv) {
  const Case cases[] = {{2, 50, 1}, {2, 200, 1}, {2, 50, 16}, {2, 200, 16}, {3, 34, 1}};
  if (argc > 1) {
    measure(cases[std::atoi(argv[1])], 1, 3.0);
    return 0;
  }
  for (const Case& c : cases)
    for (int threads : {1, 2}) measure(c, threads, 3.0);
  return 0;
}
