// The runaway of sph-shear-reproduced at gdot = 10 (README.md, "A quiet fluid": why gdot = 10
// runs away). Hookean dumbbells advected by their particle's own Eq. 28 gradient are
// hypersensitive to its fluctuations at Wi = 10, and their stress, different from particle to
// particle, moves the particles and so feeds those fluctuations. Label physics, on 900
// particles (r_c = 0.1333: the same 50 neighbours as sph-shear's 2500), where both show within
// 3 lambda_H (about 35 CPU-s in all):
// - passive dumbbells (sph.dumbbell_stress = "passive", the feedback removed) leave the fluid
//   exactly the Newtonian solvent's, bit for bit;
// - coupled, the particles' peculiar velocity grows as the dumbbells stretch, passive it stays
//   where the solvent keeps it, while the mean Eq. 28 gradient keeps a negative growth rate
//   (mean_gradient_growth_rate): no mean gradient drives the runaway;
// - the sensitivity: along the particle paths of the solvent the deformation gradient outgrows
//   the imposed shear's exponentially, at a rate seven times larger at gdot = 10 than at 5.
// Each check fails without its cause: the passive arm's v' does not grow, the imposed gradient's
// excess rate is 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "compare/method.h"
#include "compare/scene.h"
#include "particles_support.h"

using namespace qflow::particles;
using namespace qflow::compare;
using namespace qflow::particles::testing;

namespace {

// An observable's values and exact references along a run, observed every `every` steps.
struct Track {
  std::vector<double> time, value, exact;
  // The mean of the values over [from, to).
  double mean(double from, double to) const {
    double sum = 0.0;
    int count = 0;
    for (std::size_t k = 0; k < time.size(); ++k) {
      if (time[k] >= from && time[k] < to) {
        sum += value[k];
        ++count;
      }
    }
    return sum / count;
  }
};

// sph-shear-reproduced at gdot = 10 on 900 particles for 3 lambda_H, with the overrides; the
// series of the named observables every 0.05 lambda_H.
std::vector<Track> high_weissenberg_run(const std::vector<std::string>& overrides, const std::vector<std::string>& names) {
  std::vector<std::string> keys{"flow.shear_rate=10", "sph.particles=900", "sph.cutoff=0.13333", "time.steps=12000",
                                "statistics.discard=1.0"};
  keys.insert(keys.end(), overrides.begin(), overrides.end());
  auto method = find_method("sph").build(load_scene("sph-shear-reproduced", keys));
  const std::vector<std::string>& all = method->observable_names();
  std::vector<std::size_t> index;
  for (const std::string& name : names) {
    index.push_back(static_cast<std::size_t>(std::find(all.begin(), all.end(), name) - all.begin()));
    EXPECT_LT(index.back(), all.size()) << name;
  }
  std::vector<Track> series(names.size());
  std::vector<double> values;
  for (int n = 1; n <= 12000; ++n) {
    method->step();
    if (n % 200 != 0) continue;
    method->observe(values);
    for (std::size_t c = 0; c < names.size(); ++c) {
      series[c].time.push_back(method->time());
      series[c].value.push_back(values[index[c]]);
      series[c].exact.push_back(method->reference_at(index[c], method->time()).value_or(0.0));
    }
  }
  return series;
}

}  // namespace

TEST(HighWeissenberg, PassiveDumbbellsLeaveTheNewtonianSolventBitForBit) {
  FluidParticleParameters p = with_relative_pressure(seed_paper_solvent(10.0, 2.5e-4), 0.01);
  p.particles_per_side = 20;
  p.cutoff = 0.2;  // 50 neighbours
  FluidParticleParameters passive = p;
  passive.dumbbells = 4;
  passive.dumbbell_stress = DumbbellStress::passive;
  auto newtonian_fluid = FluidParticles::create(p), passive_fluid = FluidParticles::create(passive);
  for (int n = 0; n < 400; ++n) {
    newtonian_fluid->step();
    passive_fluid->step();
  }
  for (std::size_t i = 0; i < p.particles(); ++i)
    for (int a = 0; a < 2; ++a) {
      ASSERT_EQ(newtonian_fluid->position(i, a), passive_fluid->position(i, a)) << i;
      ASSERT_EQ(newtonian_fluid->velocity(i, a), passive_fluid->velocity(i, a)) << i;
    }
  EXPECT_GT(passive_fluid->moments().conformation(0, 0), 1.5);  // stretched all the same: exact start-up A_xx = 1.94
  passive.thermal.energy = EnergyEquation::ideal_gas;
  passive.pressure = PressureForm::ideal_gas;
  EXPECT_NE(refusal_of(passive).find("passive dumbbells"), std::string::npos);
}

TEST(HighWeissenberg, TheDumbbellsFeedbackMovesTheParticlesAsTheyStretch) {
  const std::vector<std::string> names{"q2_ratio", "peculiar_velocity_rms", "mean_gradient_growth_rate"};
  const std::vector<Track> coupled = high_weissenberg_run({}, names);
  const std::vector<Track> passive = high_weissenberg_run({"sph.dumbbell_stress=\"passive\""}, names);
  const auto growth = [](const Track& s) { return s.mean(2.5, 3.01) / s.mean(0.5, 1.0); };
  // Four replicas (seeds 20031 + k, `qflow run` with these keys, series every 40 steps): v' over
  // [2.5, 3] against [0.5, 1), coupled 2.81, 2.85, 3.24, 3.24, passive 1.15, 1.17, 1.15, 1.19;
  // <Q^2> at t = 3 over its exact start-up, coupled 3.3-4.7, passive 2.2-2.6 (on 900 particles
  // the solvent alone stretches them too: README.md); the mean gradient's growth rate averaged
  // over each lambda_H from 0.5 to 3, -0.31 to -0.22 (coupled), -0.32 to -0.30 (passive).
  EXPECT_GT(growth(coupled[1]), 2.0) << "v' of the coupled run, late over early";
  EXPECT_LT(growth(passive[1]), 1.5) << "v' of the passive run, late over early";
  EXPECT_GT(coupled[0].value.back() / coupled[0].exact.back(), passive[0].value.back() / passive[0].exact.back())
      << "q2_ratio over exact at t = 3";
  for (double from : {0.5, 1.5, 2.5}) {
    EXPECT_LT(coupled[2].mean(from, from + 1.01), -0.1) << "mean_gradient_growth_rate from t = " << from;
  }
}

namespace {

// The least-squares slope of y against x.
double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// The exponential rate at which <|F|^2> along the particles' paths outgrows the imposed
// shear's |F|^2 = D + (gdot t)^2, over [1, duration] after t0 (lambda_H): F is the deformation
// gradient of dF/dt = kappa_i(t) F with each particle's own Eq. 28 kappa_i, in the solvent of p.
// Passive, noise-free dumbbells set at t0 to sqrt(D) e_k (k = 0 .. D-1) move as
// Q_k(t) = e^(-(t - t0)/2) F_i(t, t0) sqrt(D) e_k, so that tr <QQ> = e^(-(t - t0)) <|F|^2>; the
// rate Lambda is the least-squares slope of ln(e^(t - t0) tr <QQ> / (D + (gdot (t - t0))^2)). The
// noisy Hookean <QQ> = int e^(-s) <F F^T>(s) ds over the lag s is unbounded once Lambda reaches
// 1/lambda_H; over a window soon after t0 Lambda is below its long-time value (the excess starts
// flat).
double excess_stretching_rate(FluidParticleParameters p, double t0, double duration) {
  p.dumbbells = static_cast<std::size_t>(p.dimension);
  p.dumbbell_noise = DumbbellNoise::none;
  p.dumbbell_stress = DumbbellStress::passive;
  auto fluid = FluidParticles::create(p);
  const auto steps = [&](double t) { return static_cast<int>(std::lround(t / p.dt)); };
  for (int n = 0; n < steps(t0); ++n) fluid->step();
  const double root_d = std::sqrt(static_cast<double>(p.dimension));
  for (std::size_t i = 0; i < fluid->fluid_particles(); ++i)
    for (int k = 0; k < p.dimension; ++k)
      for (int a = 0; a < p.dimension; ++a) fluid->set_elongation(i, k, a, a == k ? root_d : 0.0);
  fluid->refresh();
  std::vector<double> time, excess;
  for (int n = 1; n <= steps(duration); ++n) {
    fluid->step();
    const double t = n * p.dt, shear = p.shear_rate * t;
    if (t < 1.0 || n % 100 != 0) continue;
    time.push_back(t);
    excess.push_back(std::log(std::exp(t) * fluid->moments().conformation.trace() / (p.dimension + shear * shear)));
  }
  return least_squares_slope(time, excess);
}

}  // namespace

TEST(HighWeissenberg, TheParticlePathsStretchTheDumbbellsFarMoreAtShearRate10ThanAt5) {
  FluidParticleParameters p = with_relative_pressure(seed_paper_solvent(10.0, 2.5e-4), 0.01);
  p.particles_per_side = 30;  // 900 particles, r_c = 0.1333: 50 neighbours
  p.cutoff = 0.13333;
  p.seed = 20031;
  FluidParticleParameters imposed = p;
  imposed.dumbbell_gradient = DumbbellGradient::imposed;
  EXPECT_NEAR(excess_stretching_rate(imposed, 0.5, 3.0), 0.0, 1e-9);  // F = I + kappa t exactly
  // Four replicas (seeds 20031 + k) over [1.5, 3.5] lambda_H: Lambda = 0.694, 0.732, 0.677, 0.642
  // at gdot = 10 (mean 0.686, standard deviation 0.037), 0.103, 0.090, 0.115, 0.077 at 5 (0.096,
  // 0.016); over [3.5, 6.5] (seed 20031) 1.07 at 10, past 1/lambda_H, and 0.10 at 5: the passive
  // dumbbells of this solvent run away at 10 (<Q^2> 98 times exact at t = 10) without feedback.
  const double at_10 = excess_stretching_rate(p, 0.5, 3.0);
  p.shear_rate = 5.0;
  const double at_5 = excess_stretching_rate(p, 0.5, 3.0);
  EXPECT_GT(at_10, 0.5) << "Lambda at gdot = 10";
  EXPECT_LT(at_5, 0.25) << "Lambda at gdot = 5";
}
