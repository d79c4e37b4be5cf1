// The continuum start-up Couette solvers against the exact Oldroyd-B solution
// (startup_reference.h): the reference itself, the ARKODE conformation solver's order in space
// and time, the fixed-step scheme of the stochastic methods, FENE-P, and bad input; and the
// same conformation equation for one cell in homogeneous flow against the exact Hookean
// start-up and the FENE-P steady state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "continuum/conformation.h"
#include "continuum/couette.h"
#include "continuum/homogeneous.h"
#include "continuum/startup_reference.h"
#include "polymer/references.h"

namespace qflow::continuum {
namespace {

// The default case (beta = 1/9, Wi = 1, Re = 0.1: CouetteParameters' defaults) on J cells.
CouetteParameters default_couette(std::size_t cells) {
  CouetteParameters p;
  p.cells = cells;
  return p;
}

const std::vector<double> check_times = {0.25, 0.5, 1.0, 2.0, 4.0};

// The largest error of u(1/2, t) and of the wall shear stress over check_times.
template <class Solver>
double max_error(Solver& solver, const StartupCouetteReference& exact) {
  double error = 0.0;
  for (double t : check_times) {
    solver.advance_to(t);
    error = std::max(error, std::abs(solver.mid_gap_velocity() - exact.velocity(0.5, t)));
    error = std::max(error, std::abs(solver.wall_shear_stress() - exact.shear_stress(0.0, t)));
  }
  return error;
}

TEST(StartupReference, NewtonianLimitIsTheSineSeries) {
  // beta = 1: u = y + sum_n 2 (-1)^n / (n pi) sin(n pi y) exp(-n^2 pi^2 E t).
  const double e = 10.0;
  const StartupCouetteReference exact(1.0, e);
  for (double t : {0.002, 0.01, 0.05, 0.2}) {
    for (double y : {0.25, 0.5, 0.9}) {
      double series = y;
      for (int n = 1; n < 2000; ++n)
        series += 2.0 * std::pow(-1.0, n) / (n * M_PI) * std::sin(n * M_PI * y) *
                  std::exp(-n * n * M_PI * M_PI * e * t);
      EXPECT_NEAR(exact.velocity(y, t), series, 1e-9) << "y = " << y << ", t = " << t;
    }
  }
}

TEST(StartupReference, IsCausalAndReachesTheSteadyCouetteFlow) {
  const StartupCouetteReference exact(1.0 / 9.0, 10.0);
  EXPECT_EQ(exact.velocity(0.5, 0.0), 0.0);
  EXPECT_EQ(exact.velocity(0.5, -1.0), 0.0);
  // Until the start, diffused by the solvent over sqrt(4 E beta t) ~ 0.15 h at t = 0.005,
  // reaches it (weight exp(-h^2 / (4 E beta t)) ~ e^-45), the still wall feels nothing.
  EXPECT_LT(std::abs(exact.shear_stress(0.0, 0.005)), 1e-8);
  EXPECT_NEAR(exact.velocity(0.5, 40.0), 0.5, 1e-9);
  EXPECT_NEAR(exact.shear_stress(0.0, 40.0), 1.0, 1e-9);
  // Elastic overshoot: E = 10, beta = 1/9 (MODEL.md section 7).
  const auto [t_peak, u_peak] = exact.mid_gap_peak(8.0);
  std::printf("exact mid-gap peak: u = %.10f at t = %.8f lambda\n", u_peak, t_peak);
  EXPECT_GT(u_peak, 0.6);
}

TEST(StartupReference, TwoInversionAccuraciesAgree) {
  // M = 14 and M = 18 terms: the inversion error is far below the solver errors tested below.
  const StartupCouetteReference coarse(1.0 / 9.0, 10.0, 14), fine(1.0 / 9.0, 10.0, 18);
  for (double t : check_times) {
    EXPECT_NEAR(coarse.velocity(0.5, t), fine.velocity(0.5, t), 1e-8) << t;
    EXPECT_NEAR(coarse.shear_stress(0.0, t), fine.shear_stress(0.0, t), 1e-8) << t;
  }
}

TEST(ConformationCouette, ConvergesAtSecondOrderInSpace) {
  const StartupCouetteReference exact(1.0 / 9.0, 10.0);
  ConformationOptions options;
  options.order = 4;
  options.relative_tolerance = 1e-11;
  options.absolute_tolerance = 1e-12;
  std::printf("space: cells   max error (u_mid, wall stress; t = 0.25..4)   observed order\n");
  double previous = 0.0;
  std::vector<double> orders;
  for (std::size_t cells : {8, 16, 32, 64, 128}) {
    ConformationCouette solver(default_couette(cells), options);
    const double error = max_error(solver, exact);
    const double order = previous > 0.0 ? std::log2(previous / error) : 0.0;
    std::printf("       %5zu   %.3e   %s%.3f\n", cells, error, previous > 0.0 ? "" : "(none) ", order);
    if (previous > 0.0) orders.push_back(order);
    previous = error;
  }
  // The staggered second-order operators: the observed order tends to 2.
  EXPECT_NEAR(orders.back(), 2.0, 0.1);
  EXPECT_LT(previous, 1e-4);
}

TEST(ConformationCouette, FixedStepDirkConvergesAtItsOrderInTime) {
  // Fixed steps, the spatial error removed by comparing with a tight adaptive run on the same
  // grid.
  const CouetteParameters p = default_couette(32);
  ConformationOptions tight;
  tight.order = 5;
  tight.relative_tolerance = 1e-12;
  tight.absolute_tolerance = 1e-13;
  ConformationCouette reference(p, tight);
  std::vector<double> u_ref, s_ref;
  for (double t : check_times) {
    reference.advance_to(t);
    u_ref.push_back(reference.mid_gap_velocity());
    s_ref.push_back(reference.wall_shear_stress());
  }
  for (int order : {2, 3}) {
    std::printf("time (DIRK order %d): dt   max error   observed order\n", order);
    double previous = 0.0, last_order = 0.0;
    for (double dt : {0.05, 0.025, 0.0125, 0.00625}) {
      ConformationOptions fixed;
      fixed.order = order;
      fixed.fixed_step = dt;
      ConformationCouette solver(p, fixed);
      double error = 0.0;
      for (std::size_t n = 0; n < check_times.size(); ++n) {
        solver.advance_to(check_times[n]);
        error = std::max({error, std::abs(solver.mid_gap_velocity() - u_ref[n]),
                          std::abs(solver.wall_shear_stress() - s_ref[n])});
      }
      last_order = previous > 0.0 ? std::log2(previous / error) : 0.0;
      std::printf("       %.5f   %.3e   %.3f\n", dt, error, last_order);
      previous = error;
    }
    EXPECT_NEAR(last_order, order, 0.3) << "DIRK order " << order;
  }
}

TEST(FixedStepCouette, MeanHookeanSchemeConvergesAtSecondOrderInTime) {
  // Time order by self-convergence on one grid (the space error cancels): the largest change
  // of u(1/2, t) and of the wall shear stress over check_times when dt is halved. Beside it,
  // the error against the exact solution, which tends to the space error of 64 cells.
  const StartupCouetteReference exact(1.0 / 9.0, 10.0);
  const CouetteParameters p = default_couette(64);
  auto run = [&](double dt) {
    MeanHookeanPolymer polymer(p.cells, 2, dt);
    FixedStepCouette flow(p, dt, polymer);
    std::vector<double> values;
    for (double t : check_times) {
      while (flow.time() < t - 1e-9) flow.step();
      values.push_back(flow.mid_gap_velocity());
      values.push_back(flow.wall_shear_stress());
    }
    return values;
  };
  std::vector<double> exact_values;
  for (double t : check_times) {
    exact_values.push_back(exact.velocity(0.5, t));
    exact_values.push_back(exact.shear_stress(0.0, t));
  }
  auto largest_difference = [](const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
    return d;
  };
  std::printf("fixed-step scheme: dt   change on halving   observed order   error against exact\n");
  std::vector<double> coarse = run(0.01);
  double previous_change = 0.0, order = 0.0;
  for (double dt : {0.005, 0.0025, 0.00125, 0.000625}) {
    const std::vector<double> fine = run(dt);
    const double change = largest_difference(coarse, fine);
    order = previous_change > 0.0 ? std::log2(previous_change / change) : 0.0;
    std::printf("       %.6f   %.3e           %.3f            %.3e\n", 2.0 * dt, change, order,
                largest_difference(coarse, exact_values));
    previous_change = change;
    coarse = fine;
  }
  EXPECT_NEAR(order, 2.0, 0.25);
}

TEST(MeanHookeanPolymer, OneCellInHomogeneousShearFollowsTheExactStartup) {
  // The homogeneous-shear case as a single cell: A <- E A E^T + Sigma is exact for a constant
  // kappa, so it matches the closed-form Hookean start-up (MODEL.md section 6) to round-off.
  const double wi = 2.0, dt = 0.05;
  MeanHookeanPolymer cell(1, 2, dt);
  std::vector<double> xy(1), n1(1);
  for (int n = 1; n <= 100; ++n) {
    cell.advance({wi});
    cell.stress(xy, n1);
    const double s = n * dt;
    EXPECT_NEAR(xy[0], wi * (1.0 - std::exp(-s)), 1e-12) << "t = " << s;
    EXPECT_NEAR(n1[0], 2.0 * wi * wi * (1.0 - (1.0 + s) * std::exp(-s)), 1e-11) << "t = " << s;
  }
}

TEST(ConformationCouette, FenePTendsToOldroydBAsBGrows) {
  const StartupCouetteReference exact(1.0 / 9.0, 10.0);
  ConformationOptions options;
  options.spring = polymer::Spring::fene(1e7);
  ConformationCouette solver(default_couette(32), options);
  ConformationOptions hookean;
  ConformationCouette oldroyd(default_couette(32), hookean);
  solver.advance_to(2.0);
  oldroyd.advance_to(2.0);
  EXPECT_NEAR(solver.mid_gap_velocity(), oldroyd.mid_gap_velocity(), 1e-5);
  // b = 50 thins the fluid: the FENE-P wall stress in steady Couette flow is below Oldroyd-B's.
  ConformationOptions fene;
  fene.spring = polymer::Spring::fene(50.0);
  CouetteParameters fast = default_couette(32);
  fast.weissenberg = 10.0;
  fast.reynolds = 1.0;
  ConformationCouette thinning(fast, fene);
  thinning.advance_to(30.0);
  EXPECT_NEAR(thinning.mid_gap_velocity(), 0.5, 1e-6);
  EXPECT_LT(thinning.wall_shear_stress(), 0.9);
  EXPECT_GT(thinning.max_trace_fraction(), 0.0);
}

TEST(CouetteInput, BadParametersAreRefusedWithTheirName) {
  auto refused = [](CouetteParameters p, const std::string& name) {
    try {
      p.validate();
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
      return true;
    }
    return false;
  };
  CouetteParameters p = default_couette(32);
  auto with = [&](auto change) {
    CouetteParameters q = p;
    change(q);
    return q;
  };
  EXPECT_TRUE(refused(with([](auto& q) { q.weissenberg = 0.0; }), "Wi"));
  EXPECT_TRUE(refused(with([](auto& q) { q.weissenberg = -1.0; }), "Wi"));
  EXPECT_TRUE(refused(with([](auto& q) { q.reynolds = 0.0; }), "Re"));
  EXPECT_TRUE(refused(with([](auto& q) { q.beta = 0.0; }), "beta"));
  EXPECT_TRUE(refused(with([](auto& q) { q.cells = 1; }), "cells"));
  EXPECT_FALSE(refused(p, ""));
  // The explicit stress coupling: stable at the scene's dt, refused well beyond.
  EXPECT_NO_THROW(check_fixed_step(p, 0.01));
  CouetteParameters fine = default_couette(256);
  fine.beta = 0.01;
  EXPECT_GT(fixed_step_amplification(fine, 0.2), 1.0);
  try {
    check_fixed_step(fine, 0.2);
    ADD_FAILURE() << "an unstable time step was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("stability"), std::string::npos) << error.what();
  }
}

// ---- One cell in homogeneous flow ------------------------------------------------------------

TEST(HomogeneousConformation, OldroydBFollowsTheExactStartupInShearAndElongation) {
  // The exact A(t) = E A(0) E^T + Sigma(t) (polymer/references.h) at five times, in simple
  // shear (Wi = 3) and planar elongation (Wi = 0.2), 2D and 3D. ARKODE controls the local
  // error at rtol = 1e-9; the global error it leaves is allowed three orders more.
  Eigen::Matrix3d shear = Eigen::Matrix3d::Zero(), elongation = Eigen::Matrix3d::Zero();
  shear(0, 1) = 3.0;
  elongation(0, 0) = 0.2;
  elongation(1, 1) = -0.2;
  for (const Eigen::Matrix3d& kappa : {shear, elongation}) {
    for (int d : {2, 3}) {
      HomogeneousOptions options;
      options.dimension = d;
      HomogeneousConformation cell(kappa, options);
      for (double t : {0.1, 0.5, 1.0, 3.0, 10.0}) {
        cell.advance_to(t);
        const Eigen::Matrix3d exact = polymer::reference::hookean_conformation(d, kappa, t);
        EXPECT_LT((cell.conformation() - exact).cwiseAbs().maxCoeff(), 1e-6 * exact.cwiseAbs().maxCoeff())
            << "D = " << d << " t = " << t << "\n" << cell.conformation() << "\nexact\n" << exact;
        EXPECT_EQ(cell.kramers(), cell.conformation());  // Hookean: Z = 1
      }
    }
  }
}

TEST(HomogeneousConformation, FenePReachesItsSteadyShearStateAndRestsAtItsEquilibrium) {
  // Steady shear at Wi = 5, b = 20: Z solves b Z^3 - (b + D) Z^2 - 2 Wi^2 = 0 (MODEL.md
  // section 6); at rest A = I b/(b + D) stays put.
  for (int d : {2, 3}) {
    HomogeneousOptions options;
    options.dimension = d;
    options.spring = polymer::Spring::fene(20.0);
    Eigen::Matrix3d kappa = Eigen::Matrix3d::Zero();
    kappa(0, 1) = 5.0;
    HomogeneousConformation sheared(kappa, options);
    sheared.advance_to(40.0);  // e^-40 of the start left
    const auto steady = polymer::reference::fene_p_shear_steady(d, 20.0, 5.0);
    const Eigen::Matrix3d k = sheared.kramers();
    EXPECT_NEAR(k(0, 1) / 5.0, steady.eta_p, 1e-7 * steady.eta_p) << "D = " << d;
    EXPECT_NEAR((k(0, 0) - k(1, 1)) / 25.0, steady.psi1, 1e-7 * steady.psi1) << "D = " << d;
    HomogeneousConformation rest(Eigen::Matrix3d::Zero(), options);
    rest.advance_to(5.0);
    EXPECT_NEAR(rest.conformation().trace(), polymer::reference::fene_p_equilibrium_q2(d, 20.0), 1e-12);
  }
}

TEST(HomogeneousConformation, RefusesADimensionOtherThanTwoOrThree) {
  HomogeneousOptions options;
  options.dimension = 4;
  EXPECT_THROW(HomogeneousConformation(Eigen::Matrix3d::Zero(), options), std::invalid_argument);
}

}  // namespace
}  // namespace qflow::continuum
