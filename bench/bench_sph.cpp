// Throughput of the SPH fluid particles (particles/fluid.h) in 2D Lees–Edwards shear with the
// seed paper's parameters (C5 = 1386, eta_s = 0.01, C3 = 4.142e-3, Wi = 1, about 50
// neighbours inside r_c): particle-steps per second and per core, time per neighbour-list
// entry and per pair inside r_c, list rebuilds per step and memory per particle, for M = 2500
// and 40,000 particles, one Q or N_d = 16 dumbbells per particle, 1 and 2 threads; and 3D at
// 34^3 = 39,304 particles. Measures and prints; asserts nothing. Per CPU-second as well as
// per wall-second: on a shared machine the first is what the code costs (the times per entry
// and per pair are per CPU-second too).
//
// Roofline of the pair loop (2D, one list entry; measured on the 2D M = 2500 single-Q case):
// it loads a 4-byte index and 8 doubles of the neighbour (r, v, Pi/d^2 packed, V: 68 bytes,
// from L1/L2: the arrays of 2500 particles fit in L2, those of 40,000 in L3) and does about 80
// flops (differences 4, nearest image 11, r^2 3, sqrt and kernel 6, Pi sum 3, pressure and
// polymer 12, viscous 17 with its division, continuity 6, Eq. 28 gradient 12, lane sums 7):
// about 1.2 flops per byte. The compiled lane loop (AVX-512 build, objdump) is 350
// instructions per 8 entries, 44 per entry: 72 vmulpd, 74 vaddpd/vsubpd, 65 scalar loads and
// 16 vinsertf128 that build the gathers (GCC's znver3 tuning emulates them; forcing
// vgatherdpd measured 15% slower), 2 vsqrtpd and 2 vdivpd. perf: the pass takes 76% of a
// step, 6.2 ns (16 cycles at 2.6 GHz) per list entry, that is 13 Gflop/s and 11 GB/s against
// a core's ~40 Gflop/s without FMA (contraction is off project-wide) and ~100 GB/s from L2:
// neither roof. It is bound by latency: one 8-entry iteration (index, gather, nearest image,
// sqrt, kernel, terms: ~100 cycles deep) is nearly as long as the out-of-order window, so
// iterations barely overlap. Measured and not kept (none faster): 512-bit vectors, a packed
// 64-byte record per particle (one cache line per entry), a separate geometry pass over the
// list before the terms, no division. callgrind cannot run the AVX-512 build (SIGILL); on an
// AVX2 build it counts 139 instructions per list entry for the pass.
//
// Measured on the idle machine (2 vCPUs, one thread each; before the vectorised pass and the
// branchless cell scan: 8.0e5, 8.1e5 and 1.4e5):
//   2D, single Q, M = 2500    2.27e6 particle-steps/s (1 thread)  4.51e6 (2 threads, 1.99x)
//   2D, single Q, M = 40,000  2.12e6                              4.22e6 (1.99x)
//   2D, N_d = 16, M = 2500    1.78e6                              3.57e6
//   2D, N_d = 16, M = 40,000  1.48e6                              3.00e6
//   3D, single Q, M = 39,304  5.45e5 (list rebuilt every step)    1.14e6
// with 420, 660 and 594 bytes per particle. Two threads need an idle machine: while other
// processes hold a core, every parallel region of a step (six, a fork and join of 3-17 us on
// this machine) waits for the descheduled thread, and 2500 particles on two threads ran at
// 1.5-1.6x one thread, or far below when the spinning barriers lost their core.
//
// The thermal model's terms (measure_thermal_terms; 2D, M = 2500, one thread, per CPU-second,
// the fastest of 40 interleaved bursts of 25 steps, four runs): isothermal 2.65-2.67e6; the
// isothermal summed density 2.12e6 (1.26x the isothermal cost; the step's sum in 8 lanes as
// the thermal model's: 1.20-1.22e6, 2.2x, while it was sequential like the start's sum, which
// stays so for the published runs' bits); ideal gas with conduction 1.88-1.90e6 (1.41-1.42x the isothermal cost); with the dumbbell
// exchange 1.76-1.77e6 (1.50-1.52x: two more gathers per entry); with the SDPD noise
// 1.06-1.07e6 (medians 1.05-1.06e6; a Philox block per pair, drawn by both partners, about
// 5.7 ns of the pass's 16.5 per pair inside r_c; particles/thermal_noise.h); isothermal FENE
// 1.21x (the semi-implicit stepper per particle); FENE on top of every thermal term 1.59e6
// (1.66-1.68x the isothermal Hookean run, 1.38x the isothermal FENE one). Monaghan's artificial
// stress on the relative pressure with the summed density: 1.89e6 against 2.18e6 without it
// (1.15x: the kernel value and its fourth power per pair, Pi's principal axes per particle).
// The thermal model's step: the summed
// density's pass over the whole list (58 entries), which keeps each entry's F_ij and the
// entries inside r_c (48); the pass over those alone, with F_ij from there (no square root);
// 1260 B per particle against 420. What each step of the density pass gave (conduction):
// 1.70-1.71e6 with the row in one loop of 8 lanes and its compaction entry by entry; 1.74-1.77e6
// with the compaction four entries at a time by AVX-512 (particles/in_range.h); 1.88-1.91e6
// with the row's full blocks of 8 entries in a loop of their own, without the padding lanes'
// masks (row_density), the rest after. Measured and not kept: drawing each pair's noise once
// in a pre-pass (no faster: the draws cost their full 7.5 ns per pair outside the pass, and
// the pass's reads through the pair index cost what the halved draws save); 1/(T_i + T_j) in
// single precision; the adiabatic factor by exp(k log y) series instead of the binomial one
// (all within the machine's noise); slower (conduction against 1.74-1.77e6): the compaction
// done inside the density loop from the lanes (1.14-1.42e6), the density's square root from a
// single-precision 1/sqrt and two Newton steps (1.49-1.53e6), the pass split into an r^2 loop
// and a kernel loop over the stored r^2 (1.56-1.57e6), r_ij and the image's velocity shift
// stored by the density pass for the rates' pass (1.05-1.09e6: the density loop no longer
// vectorised); 512-bit vectors for fluid.cpp (no change); the rates' pass split into full
// blocks and the rest as the density pass is (a generic lambda for the lanes: conduction and
// exchange 4% faster, but the isothermal pass 7% and the noise 6% slower). Built and measured,
// left for later:
// skipping Box::nearest_image (the same bits) in the density pass for particles farther from
// every face than any listed pair's separation can reach while the list is valid gave 3% more
// on the thermal model (1.94-1.96e6) and 10% on the isothermal summed density when its sum
// was sequential (1.33-1.37e6);
// it needs that bound proved and tested (restore and rebuild included) before it is trusted.
//
//   build/bench/bench_sph            (about a minute)
//   build/bench/bench_sph 0          (the 2D M = 2500 single-Q case alone, one thread)
//   build/bench/bench_sph walls      (the walls' case alone: start-up Couette, measure_walls)
//   build/bench/bench_sph thermal    (the thermal model's terms one at a time, measure_thermal_terms)
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "continuum/startup_reference.h"
#include "bench/sph_case.h"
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

// A variant of the model on top of a case: the terms of the thermal model (fluid.h,
// ThermalParameters), FENE springs.
using Variant = void (*)(FluidParticleParameters&);

void isothermal(FluidParticleParameters&) {}

FluidParticleParameters case_parameters(const Case& c, Variant variant) {
  FluidParticleParameters p = seed_paper_case(c.dimension, c.per_side, c.dumbbells);
  variant(p);
  p.dt = 0.9 * time_step_limits(p).limit();
  return p;
}

void measure(const Case& c, int threads, double seconds, Variant variant = isothermal, const char* name = "") {
  omp_set_num_threads(threads);
  const FluidParticleParameters p = case_parameters(c, variant);
  const double m = static_cast<double>(p.particles());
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
  std::printf("%s%dD M = %6.0f  N_d = %2zu  threads %d: %9.3g particle-steps/s (%9.3g per core, %9.3g per CPU-second)  "
              "%5.1f ns per list entry, %5.1f ns per pair in r_c (%.0f entries, ~%.0f in r_c per particle)  "
              "rebuild every %.1f steps  %4.0f B/particle\n",
              name, c.dimension, m, c.dumbbells, threads, particle_steps, particle_steps / threads,
              static_cast<double>(steps) * m / cpu,
              1e9 * cpu / (steps * entries), 1e9 * cpu / (steps * inside),
              entries / m, inside / m,
              static_cast<double>(steps) / std::max<double>(1.0, static_cast<double>(f->list_builds() - builds_before)),
              static_cast<double>(f->state_bytes()) / m);
}

// ---- The terms of the thermal model, one at a time (fluid.h, ThermalParameters) -----------
// 2D, M = 2500, one Q, Wi = 1, one thread: the isothermal run, then each term on top of it, so
// the cost of each is visible. The isothermal instantiation carries none of the thermal state
// or pair terms (compile-time: FluidParticlesOf<D, Isothermal<false>>; the artificial stress is Isothermal<true>).
void summed_density(FluidParticleParameters& p) { p.density = DensityForm::summed; }
void ideal_gas(FluidParticleParameters& p) {
  summed_density(p);
  p.thermal.energy = EnergyEquation::ideal_gas;
  p.thermal.heat_capacity_ratio = 1.11;
  p.thermal.conductivity = 18.0;  // water, 0.6 W/(m K), in rho0 v0^3 L0 / T0
}
void diffusing(FluidParticleParameters& p) {
  ideal_gas(p);
  p.thermal.polymer_diffusivity = 1e-3;
  p.dumbbell_noise = DumbbellNoise::none;  // uniform Q (MODEL.md section 4): no spurious exchange
}
void fluctuating(FluidParticleParameters& p) {  // SDPD noise of momentum and energy (particles/thermal_noise.h)
  ideal_gas(p);
  p.thermal.fluctuations = true;
}
void artificial_stress(FluidParticleParameters& p) {  // Monaghan's, on the relative pressure (fluid/pair_terms.h)
  summed_density(p);
  p.pressure = PressureForm::relative;
  p.background_pressure = 0.0;
  p.artificial_stress = 0.5;
}
void fene(FluidParticleParameters& p) {
  p.spring = qflow::polymer::Spring::fene(50.0);
  p.integrator = qflow::polymer::Integrator::semi_implicit;
}
void every_term(FluidParticleParameters& p) {  // the deterministic ones: energy, conduction, exchange, FENE
  diffusing(p);
  fene(p);
}

// The variants run in interleaved bursts of 25 steps, 40 rounds: a drift of the shared
// machine's speed then reaches every variant alike, and each one's fastest burst is its cost
// on a quiet core (contention only ever slows a burst). Printed: the fastest burst's and the
// median burst's particle-steps per CPU-second, and the cost against the isothermal run's
// (fastest against fastest).
void measure_thermal_terms() {
  omp_set_num_threads(1);
  const Case c{2, 50, 1};
  struct Term {
    const char* name;
    Variant variant;
    std::unique_ptr<FluidParticles> fluid;
    std::vector<double> burst;  // CPU-seconds per step
  };
  Term terms[] = {{"isothermal", isothermal, nullptr, {}},
                  {"isothermal, summed rho", summed_density, nullptr, {}},
                  {"+ artificial stress", artificial_stress, nullptr, {}},
                  {"ideal gas + conduction", ideal_gas, nullptr, {}},
                  {"+ polymer diffusion", diffusing, nullptr, {}},
                  {"ideal gas + fluctuations", fluctuating, nullptr, {}},
                  {"isothermal FENE b = 50", fene, nullptr, {}},
                  {"+ diffusion + FENE", every_term, nullptr, {}}};
  for (Term& t : terms) {
    t.fluid = FluidParticles::create(case_parameters(c, t.variant));
    for (int n = 0; n < 20; ++n) t.fluid->step();  // warm-up: first list rebuilds, caches
  }
  constexpr int rounds = 40, steps = 25;
  for (int round = 0; round < rounds; ++round)
    for (Term& t : terms) {
      const double start = process_cpu_seconds();
      for (int n = 0; n < steps; ++n) t.fluid->step();
      t.burst.push_back((process_cpu_seconds() - start) / steps);
    }
  const double m = static_cast<double>(terms[0].fluid->particles());
  const double isothermal_best = *std::min_element(terms[0].burst.begin(), terms[0].burst.end());
  for (Term& t : terms) {
    std::sort(t.burst.begin(), t.burst.end());
    const double entries = static_cast<double>(t.fluid->neighbour_pairs());
    std::printf("%-24s 2D M = %.0f, 1 thread: %9.3g particle-steps per CPU-second (fastest of %d bursts; median "
                "%9.3g)  %5.2fx the isothermal cost  %5.1f ns per list entry (%.0f per particle)  %4.0f B/particle\n",
                t.name, m, m / t.burst.front(), rounds, m / t.burst[t.burst.size() / 2], t.burst.front() / isothermal_best,
                1e9 * t.burst.front() / entries, entries / m, static_cast<double>(t.fluid->state_bytes()) / m);
  }
}

// ---- Walls (particles/walls.h): start-up Couette flow --------------------------------------
// Throughput with walls against the periodic box at the same lattice (n^2 slots, the same r_c,
// C5, viscosity, dumbbells and dt; Lees–Edwards at the flow's shear rate U/h), counted per FLUID
// particle-step with walls (the wall particles have no rates; the wall pass adds the fluid-wall
// pairs again near the walls); then the cost and the error of the Newtonian start-up at 10, 20,
// 40 rows across (Re = 0.01, Mach 0.1; to t = 0.2 h^2/nu): the speed-accuracy chart's points.
double cpu_seconds_per_step(FluidParticles& f, double seconds) {
  for (int n = 0; n < 20; ++n) f.step();
  std::size_t steps = 0;
  const double start = process_cpu_seconds();
  while (process_cpu_seconds() - start < seconds) {
    f.step();
    ++steps;
  }
  return (process_cpu_seconds() - start) / static_cast<double>(steps);
}

void measure_walls() {
  omp_set_num_threads(1);
  for (std::size_t gap : {20, 80}) {
    StartupCouette c;
    c.gap_particles = gap;
    const FluidParticleParameters walled = startup_couette_fluid(c);
    FluidParticleParameters periodic = walled;
    periodic.walls = WallParameters{};
    periodic.shear_rate = c.wall_speed() / c.gap();
    auto with_walls = FluidParticles::create(walled);
    auto without = FluidParticles::create(periodic);
    const double wall_rate = static_cast<double>(with_walls->fluid_particles()) / cpu_seconds_per_step(*with_walls, 2.0);
    const double periodic_rate = static_cast<double>(without->particles()) / cpu_seconds_per_step(*without, 2.0);
    std::printf("walls, %3zu rows across (%zu fluid of %zu slots, r_c = %.0f spacings, N_d = 1): %9.3g fluid "
                "particle-steps per CPU-second; periodic Lees-Edwards box of %zu particles: %9.3g; ratio %.2f\n",
                gap, with_walls->fluid_particles(), with_walls->particles(), c.cutoff_spacings, wall_rate,
                without->particles(), periodic_rate, periodic_rate / wall_rate);
  }
  for (std::size_t gap : {10, 20, 40}) {
    StartupCouette c;
    c.gap_particles = gap;
    c.beta = 1.0;
    c.dumbbells = 0;
    c.reynolds = 0.01;
    const double diffusion = c.reynolds / c.weissenberg;  // h^2 / nu in lambda_H
    auto f = FluidParticles::create(startup_couette_fluid(c));
    const qflow::continuum::StartupCouetteReference exact(1.0, 1.0);
    const double start = process_cpu_seconds();
    double largest = 0.0;
    for (double t : {0.02, 0.05, 0.1, 0.2}) {
      while (f->time() < t * diffusion - 1e-9 * f->parameters().dt) f->step();
      for (std::size_t i = 0; i < f->fluid_particles(); ++i) {
        const double y = (f->position(i, 1) - f->parameters().walls.thickness) / c.gap();
        largest = std::max(largest, std::abs(f->velocity(i, 0) / c.wall_speed() - exact.velocity(y, f->time() / diffusion)));
      }
    }
    std::printf("walls, Newtonian start-up, %2zu rows across: %6zu steps, %6.2f CPU-s to t = 0.2 h^2/nu, largest "
                "|u - u_exact| / U over t = 0.02-0.2: %.4f\n",
                gap, static_cast<std::size_t>(f->steps_taken()), process_cpu_seconds() - start, largest);
  }
}

}  // namespace

// With an argument N, only the N-th case (0: 2D 2500 single-Q) on one thread (or on as many as
// a second argument gives), for quick looks.
int main(int argc, char** argv) {
  const Case cases[] = {{2, 50, 1}, {2, 200, 1}, {2, 50, 16}, {2, 200, 16}, {3, 34, 1}};
  if (argc > 1 && std::string(argv[1]) == "walls") {
    measure_walls();
    return 0;
  }
  if (argc > 1 && std::string(argv[1]) == "thermal") {
    measure_thermal_terms();
    return 0;
  }
  if (argc > 1) {
    measure(cases[std::atoi(argv[1])], argc > 2 ? std::atoi(argv[2]) : 1, 3.0);
    return 0;
  }
  for (const Case& c : cases)
    for (int threads : {1, 2}) measure(c, threads, 3.0);
  measure_thermal_terms();
  measure_walls();
  return 0;
}
