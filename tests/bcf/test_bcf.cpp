// Brownian configuration fields and grid CONNFFESSIT (bcf/) on start-up Couette flow: the
// single-cell identity with the `ensemble` method, thread-count independence, convergence of
// the means to the deterministic scheme, the N^-1/2 law of the noise and BCF's variance
// reduction, FENE against FENE-P, bad input. Standard errors are over independent
// realisations (disjoint noise indices), with fixed seeds.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "bcf/dumbbell_grid.h"
#include "bcf/stochastic_couette.h"
#include "continuum/conformation.h"
#include "continuum/couette.h"
#include "polymer/ensemble.h"

namespace qflow::bcf {
namespace {

using continuum::CouetteParameters;

// The default case (beta = 1/9, Wi = 1, Re = 0.1: CouetteParameters' defaults) on J cells.
CouetteParameters couette(std::size_t cells) {
  CouetteParameters p;
  p.cells = cells;
  return p;
}

DumbbellGridParameters grid_polymer(NoiseCorrelation correlation, std::size_t n, double dt = 0.01) {
  DumbbellGridParameters p;
  p.correlation = correlation;
  p.dumbbells = n;
  p.dt = dt;
  p.seed = 20031;
  return p;
}

const char* name(NoiseCorrelation c) {
  return c == NoiseCorrelation::configuration_fields ? "BCF" : "CONNFFESSIT";
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Mean and standard error over realisations of u(1/2) (or the wall stress) now.
struct Estimate {
  double mean, standard_error, deviation;
};
template <class F>
Estimate over_realisations(const StochasticCouette& run, F value) {
  const double r = static_cast<double>(run.realisations());
  double sum = 0.0, squares = 0.0;
  for (std::size_t k = 0; k < run.realisations(); ++k) sum += value(run.flow(k));
  const double mean = sum / r;
  for (std::size_t k = 0; k < run.realisations(); ++k) squares += std::pow(value(run.flow(k)) - mean, 2);
  const double deviation = std::sqrt(squares / (r - 1.0));
  return {mean, deviation / std::sqrt(r), deviation};
}

double mid_gap(const continuum::FixedStepCouette& f) { return f.mid_gap_velocity(); }
double wall_stress(const continuum::FixedStepCouette& f) { return f.wall_shear_stress(); }

// ---- One cell in homogeneous shear = the ensemble method, bit for bit --------------------------

template <int D>
void expect_single_cell_equals_ensemble(polymer::Spring spring, polymer::Integrator integrator) {
  const double wi = 1.5, dt = 0.01;
  const std::size_t n = 3000;  // not a multiple of the block size
  polymer::EnsembleParameters e;
  e.dimension = D;
  e.dumbbells = n;
  e.spring = spring;
  e.integrator = integrator;
  e.kappa(0, 1) = wi;
  e.dt = dt;
  e.seed = 77;
  auto ensemble = polymer::Ensemble::create(e);
  DumbbellGridParameters g = grid_polymer(NoiseCorrelation::configuration_fields, n, dt);
  g.dimension = D;
  g.cells = 1;
  g.spring = spring;
  g.integrator = integrator;
  g.seed = 77;
  auto grid = DumbbellGrid::create(g);
  for (int step = 0; step < 60; ++step) {
    ensemble->step();
    grid->advance({wi});
  }
  const auto q_ensemble = ensemble->configurations(), q_grid = grid->configurations(0);
  ASSERT_EQ(q_ensemble.size(), q_grid.size());
  for (std::size_t k = 0; k < q_grid.size(); ++k)
    ASSERT_TRUE(same_bits(q_ensemble[k], q_grid[k])) << "component " << k;
  const auto m = ensemble->moments();
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      EXPECT_TRUE(same_bits(m.kramers(a, b), grid->moments()[0].kramers(a, b)));
      EXPECT_TRUE(same_bits(m.conformation(a, b), grid->moments()[0].conformation(a, b)));
    }
  }
}

TEST(DumbbellGrid, OneCellInHomogeneousShearIsTheEnsembleBitForBit) {
  expect_single_cell_equals_ensemble<2>(polymer::Spring::hookean(), polymer::Integrator::exact_linear);
  expect_single_cell_equals_ensemble<3>(polymer::Spring::hookean(), polymer::Integrator::exact_linear);
  expect_single_cell_equals_ensemble<2>(polymer::Spring::fene(20.0), polymer::Integrator::semi_implicit);
  expect_single_cell_equals_ensemble<2>(polymer::Spring::hookean(), polymer::Integrator::euler_maruyama);
}

TEST(DumbbellGrid, BcfNoiseIsUniformInSpaceAndConnffessitIndependentPerCell) {
  // With the same kappa everywhere, BCF fields stay uniform; CONNFFESSIT cells do not.
  for (auto c : {NoiseCorrelation::configuration_fields, NoiseCorrelation::independent_cells}) {
    DumbbellGridParameters g = grid_polymer(c, 500);
    g.cells = 4;
    auto grid = DumbbellGrid::create(g);
    for (int step = 0; step < 10; ++step) grid->advance(std::vector<double>(4, 0.7));
    const bool uniform = grid->configurations(0) == grid->configurations(3);
    EXPECT_EQ(uniform, c == NoiseCorrelation::configuration_fields) << name(c);
  }
}

// A rank's share of the cells (stochastic_couette.h): grids holding [0, 3) and [3, 7) of 7
// cells advance their cells as the whole grid does, bit for bit (dumbbells and averages), and
// a cell's packed averages set another grid's cell to the same bits.
TEST(DumbbellGrid, HeldCellsAdvanceAsTheWholeGridDoes) {
  for (auto c : {NoiseCorrelation::configuration_fields, NoiseCorrelation::independent_cells}) {
    DumbbellGridParameters g = grid_polymer(c, 1500);  // two blocks, the second partial
    g.cells = 7;
    g.first_dumbbell = 1500, g.index_range = 3000;  // the second of two realisations
    auto whole = DumbbellGrid::create(g);
    g.held_cells = std::pair<std::size_t, std::size_t>{0, 3};
    auto low = DumbbellGrid::create(g);
    g.held_cells = std::pair<std::size_t, std::size_t>{3, 7};
    auto high = DumbbellGrid::create(g);
    const std::vector<double> kappa = {0.1, 0.4, 0.9, 1.3, 0.9, 0.4, 0.1};
    for (int step = 0; step < 15; ++step)
      for (auto* grid : {whole.get(), low.get(), high.get()}) grid->advance(kappa);
    std::vector<double> packed(whole->cell_values()), repacked(whole->cell_values());
    for (std::size_t j = 0; j < 7; ++j) {
      DumbbellGrid& holder = j < 3 ? *low : *high;
      EXPECT_EQ(holder.configurations(j), whole->configurations(j)) << name(c) << " cell " << j;
      whole->pack_cell(j, packed.data());
      holder.pack_cell(j, repacked.data());
      EXPECT_EQ(std::memcmp(packed.data(), repacked.data(), packed.size() * sizeof(double)), 0) << name(c) << j;
      DumbbellGrid& other = j < 3 ? *high : *low;
      other.unpack_cell(j, packed.data());
      other.pack_cell(j, repacked.data());
      EXPECT_EQ(std::memcmp(packed.data(), repacked.data(), packed.size() * sizeof(double)), 0) << name(c) << j;
    }
    EXPECT_THROW(low->configurations(3), std::out_of_range);
  }
}

TEST(StochasticCouette, SameBitsAtOneAndTwoThreads) {
  // One realisation (threads share its cells and noise chunks) and two (threads share the
  // realisations).
  for (auto c : {NoiseCorrelation::configuration_fields, NoiseCorrelation::independent_cells}) {
    for (std::size_t realisations : {1, 2}) {
      std::vector<double> u[2];
      for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        StochasticCouette run(couette(16), grid_polymer(c, 1500), realisations);
        for (int step = 0; step < 40; ++step) run.step();
        u[threads - 1] = run.flow(realisations - 1).velocity();
      }
      ASSERT_EQ(u[0].size(), u[1].size());
      for (std::size_t i = 0; i < u[0].size(); ++i)
        EXPECT_TRUE(same_bits(u[0][i], u[1][i])) << name(c) << ", " << realisations << " realisations, node " << i;
    }
  }
  omp_set_num_threads(2);
}

// ---- Means converge to the deterministic scheme --------------------------------------------

TEST(StochasticCouette, MeansConvergeToTheContinuumWithin4StandardErrors) {
  const std::size_t cells = 16, realisations = 16;
  const double dt = 0.01;
  const std::vector<double> times = {0.25, 0.5, 1.0, 2.0};
  // Two deterministic solutions on the same grid: the limit N -> infinity of the same
  // fixed-step scheme (Hookean dumbbell means, ExactLinear's expectation, on the same steps),
  // and the ARKODE Oldroyd-B continuum solution with error control. They differ by the
  // scheme's time-step bias, O(dt^2), printed beside.
  continuum::MeanHookeanPolymer mean_polymer(cells, 2, dt);
  continuum::FixedStepCouette mean_flow(couette(cells), dt, mean_polymer);
  continuum::ConformationCouette oldroyd(couette(cells), {});
  std::vector<double> u_limit, s_limit, u_oldroyd, s_oldroyd;
  for (double t : times) {
    while (mean_flow.time() < t - 1e-9) mean_flow.step();
    oldroyd.advance_to(t);
    u_limit.push_back(mean_flow.mid_gap_velocity());
    s_limit.push_back(mean_flow.wall_shear_stress());
    u_oldroyd.push_back(oldroyd.mid_gap_velocity());
    s_oldroyd.push_back(oldroyd.wall_shear_stress());
  }
  for (auto c : {NoiseCorrelation::configuration_fields, NoiseCorrelation::independent_cells}) {
    for (std::size_t n : {100, 1000}) {
      StochasticCouette run(couette(cells), grid_polymer(c, n, dt), realisations);
      for (std::size_t k = 0; k < times.size(); ++k) {
        while (run.time() < times[k] - 1e-9) run.step();
        const Estimate u = over_realisations(run, mid_gap), s = over_realisations(run, wall_stress);
        std::printf("%-11s N = %4zu t = %.2f: u_mid - ARKODE = %+.2e +- %.1e (%+.1f SE); wall stress "
                    "- ARKODE = %+.2e +- %.1e (%+.1f SE); scheme's limit - ARKODE: u %+.1e, stress %+.1e\n",
                    name(c), n, times[k], u.mean - u_oldroyd[k], u.standard_error,
                    (u.mean - u_oldroyd[k]) / u.standard_error, s.mean - s_oldroyd[k], s.standard_error,
                    (s.mean - s_oldroyd[k]) / s.standard_error, u_limit[k] - u_oldroyd[k],
                    s_limit[k] - s_oldroyd[k]);
        if (n == 1000) {
          const std::string at = std::string(name(c)) + " t = " + std::to_string(times[k]);
          EXPECT_LT(std::abs(u.mean - u_oldroyd[k]), 4.0 * u.standard_error) << at;
          EXPECT_LT(std::abs(s.mean - s_oldroyd[k]), 4.0 * s.standard_error) << at;
          EXPECT_LT(std::abs(u.mean - u_limit[k]), 4.0 * u.standard_error) << at;
          EXPECT_LT(std::abs(s.mean - s_limit[k]), 4.0 * s.standard_error) << at;
        }
      }
    }
  }
}

// ---- Noise: the N^-1/2 law and BCF's variance reduction ------------------------------------

// Standard deviations over realisations, pooled over the times 0.5, 1, 1.5, 2 (root mean
// square of the four sample deviations): of u(1/2), and of the polymer force at mid-gap,
// the stress difference (tau_{J/2} - tau_{J/2-1})/dy that drives the flow there.
struct Noise {
  double mid_gap_velocity, polymer_force;
};
Noise pooled_deviation(NoiseCorrelation c, std::size_t cells, std::size_t n, std::size_t realisations) {
  StochasticCouette run(couette(cells), grid_polymer(c, n), realisations);
  auto force = [cells](const continuum::FixedStepCouette& f) {
    return (f.shear_stress()[cells / 2] - f.shear_stress()[cells / 2 - 1]) * static_cast<double>(cells);
  };
  Noise variance{0.0, 0.0};
  for (double t : {0.5, 1.0, 1.5, 2.0}) {
    while (run.time() < t - 1e-9) run.step();
    variance.mid_gap_velocity += std::pow(over_realisations(run, mid_gap).deviation, 2) / 4.0;
    variance.polymer_force += std::pow(over_realisations(run, force).deviation, 2) / 4.0;
  }
  return {std::sqrt(variance.mid_gap_velocity), std::sqrt(variance.polymer_force)};
}

TEST(StochasticCouette, NoiseFallsAsOneOverRootNForBoth) {
  // The sample deviation of R realisations has a relative standard error of about
  // 1/sqrt(2 (R - 1)) (Gaussian); pooling four correlated times helps by at most sqrt(4),
  // so we take the unpooled figure: the log-log slope between N = 64 and N = 1024 then has a
  // standard error of sqrt(2) / sqrt(2 (R - 1)) / ln 16.
  const std::size_t realisations = 24, cells = 16;
  const double slope_se = std::sqrt(2.0) / std::sqrt(2.0 * (realisations - 1.0)) / std::log(16.0);
  for (auto c : {NoiseCorrelation::configuration_fields, NoiseCorrelation::independent_cells}) {
    const double low = pooled_deviation(c, cells, 64, realisations).mid_gap_velocity;
    const double mid = pooled_deviation(c, cells, 256, realisations).mid_gap_velocity;
    const double high = pooled_deviation(c, cells, 1024, realisations).mid_gap_velocity;
    const double slope = std::log(high / low) / std::log(16.0);
    std::printf("%-11s std u(h/2): N = 64: %.3e, 256: %.3e, 1024: %.3e; slope %.3f +- %.3f "
                "(expected -0.5)\n", name(c), low, mid, high, slope, slope_se);
    EXPECT_LT(std::abs(slope + 0.5), 4.0 * slope_se) << name(c);
  }
}

TEST(StochasticCouette, BcfIsQuieterThanConnffessitByAFactorGrowingWithCells) {
  // At equal N (fields = dumbbells per cell). The force the polymer exerts at a node is a
  // stress difference over dy: CONNFFESSIT's cells are independent, so its noise grows as
  // 1/(dy sqrt(N)); BCF's fields are correlated in space and the difference cancels most of
  // it. The ratio of the force noise therefore grows with the number of cells. u(1/2)
  // integrates the force over the gap: CONNFFESSIT's independent cell noise averages over
  // the J N dumbbells of the grid (its deviation falls as J^-1/2), BCF's does not, so for
  // u(1/2) itself BCF's advantage shrinks as cells are added at fixed N per cell; it stays
  // above 1. The log of a ratio of two sample deviations has a standard error of about
  // sqrt(2 / (2 (R - 1))).
  const std::size_t realisations = 24, n = 256;
  const double log_ratio_se = std::sqrt(2.0 / (2.0 * (realisations - 1.0)));
  std::vector<double> force_ratio, velocity_ratio;
  std::printf("N = %zu, %zu realisations: standard deviations over realisations\n"
              "cells   u(h/2): BCF   CONNFFESSIT  ratio   polymer force at h/2: BCF   CONNFFESSIT  ratio\n",
              n, realisations);
  for (std::size_t cells : {4, 16, 64}) {
    const Noise bcf = pooled_deviation(NoiseCorrelation::configuration_fields, cells, n, realisations);
    const Noise connffessit = pooled_deviation(NoiseCorrelation::independent_cells, cells, n, realisations);
    velocity_ratio.push_back(connffessit.mid_gap_velocity / bcf.mid_gap_velocity);
    force_ratio.push_back(connffessit.polymer_force / bcf.polymer_force);
    std::printf("%5zu   %.3e     %.3e    %5.2f   %.3e                 %.3e    %6.2f\n", cells,
                bcf.mid_gap_velocity, connffessit.mid_gap_velocity, velocity_ratio.back(),
                bcf.polymer_force, connffessit.polymer_force, force_ratio.back());
  }
  for (std::size_t k = 0; k < force_ratio.size(); ++k) {
    EXPECT_GT(std::log(velocity_ratio[k]), 4.0 * log_ratio_se) << "u(1/2), grid " << k;
    EXPECT_GT(std::log(force_ratio[k]), 4.0 * log_ratio_se) << "force, grid " << k;
  }
  // Growth of the force-noise ratio from 4 to 64 cells, beyond 4 standard errors of the
  // difference of two log ratios.
  EXPECT_GT(std::log(force_ratio.back() / force_ratio.front()), 4.0 * std::sqrt(2.0) * log_ratio_se);
}

// ---- FENE dumbbells against the FENE-P closure ---------------------------------------------

TEST(StochasticCouette, FeneBcfDiffersFromFenePContinuumByAMeasuredAmount) {
  // Strong flow and a short spring, where the Peterlin closure matters: Wi = 5, Re = 0.5
  // (E = 10), b = 20, 16 cells, dt = 0.005, N_f = 1000, 8 realisations. The closure shows in
  // the stresses: compared is the wall shear stress, where the FENE-P overshoot differs most;
  // u(h/2) and the wall n1 are printed beside it. The same comparison with Hookean springs
  // against Oldroyd-B measures the scheme's own bias at the same time.
  CouetteParameters p = couette(16);
  p.weissenberg = 5.0;
  p.reynolds = 0.5;
  const double dt = 0.005;
  const std::vector<double> times = {0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0};
  const std::size_t realisations = 8;
  auto wall_n1 = [](const continuum::FixedStepCouette& f) { return f.first_normal_stress()[0]; };
  std::vector<Estimate> wall_difference[2];
  for (int fene = 0; fene < 2; ++fene) {
    const polymer::Spring spring = fene ? polymer::Spring::fene(20.0) : polymer::Spring::hookean();
    DumbbellGridParameters g = grid_polymer(NoiseCorrelation::configuration_fields, 1000, dt);
    g.spring = spring;
    g.integrator = polymer::default_integrator(spring.law);
    StochasticCouette run(p, g, realisations);
    continuum::ConformationOptions options;
    options.spring = spring;
    continuum::ConformationCouette closure(p, options);
    std::printf("%s BCF - %s continuum:\n  t     u(h/2)              wall shear stress   wall n1\n",
                fene ? "FENE (b = 20)" : "Hookean", fene ? "FENE-P" : "Oldroyd-B");
    for (double t : times) {
      while (run.time() < t - 1e-9) run.step();
      closure.advance_to(t);
      const Estimate u = over_realisations(run, mid_gap), s = over_realisations(run, wall_stress),
                     n1 = over_realisations(run, wall_n1);
      const Estimate d = {s.mean - closure.wall_shear_stress(), s.standard_error, s.deviation};
      wall_difference[fene].push_back(d);
      std::printf("  %.2f  %+.4f +- %.4f   %+.4f +- %.4f   %+.4f +- %.4f\n", t,
                  u.mean - closure.mid_gap_velocity(), u.standard_error, d.mean, d.standard_error,
                  n1.mean - closure.first_normal_stress()[0], n1.standard_error);
    }
  }
  // At the time of the largest FENE difference: not zero (beyond 4 SE), and beyond the
  // scheme's bias measured with Hookean springs at that time.
  std::size_t k = 0;
  for (std::size_t i = 1; i < times.size(); ++i)
    if (std::abs(wall_difference[1][i].mean) > std::abs(wall_difference[1][k].mean)) k = i;
  const Estimate fene = wall_difference[1][k], hookean = wall_difference[0][k];
  std::printf("largest FENE - FENE-P wall stress difference, at t = %.2f: %+.4f +- %.4f "
              "(Hookean - Oldroyd-B there: %+.4f +- %.4f)\n",
              times[k], fene.mean, fene.standard_error, hookean.mean, hookean.standard_error);
  EXPECT_GT(std::abs(fene.mean), 4.0 * fene.standard_error);
  EXPECT_GT(std::abs(fene.mean), std::abs(hookean.mean) + 4.0 * hookean.standard_error);
}

// ---- Bad input -----------------------------------------------------------------------------

TEST(StochasticCouette, BadInputIsRefused) {
  DumbbellGridParameters g = grid_polymer(NoiseCorrelation::independent_cells, 0);
  EXPECT_THROW(DumbbellGrid::create(g), std::invalid_argument);
  g.dumbbells = 1u << 20;
  g.cells = 1u << 13;  // cells x dumbbells beyond the 32-bit noise index
  EXPECT_THROW(DumbbellGrid::create(g), std::invalid_argument);
  CouetteParameters p = couette(256);
  p.beta = 0.01;
  EXPECT_THROW(StochasticCouette(p, grid_polymer(NoiseCorrelation::configuration_fields, 10, 0.2), 1),
               std::invalid_argument);
  EXPECT_THROW(StochasticCouette(couette(16), grid_polymer(NoiseCorrelation::configuration_fields, 10), 0),
               std::invalid_argument);
  p = couette(16);
  p.weissenberg = 0.0;
  EXPECT_THROW(StochasticCouette(p, grid_polymer(NoiseCorrelation::configuration_fields, 10), 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace qflow::bcf
