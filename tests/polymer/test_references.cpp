// The analytic references agree with each other: the general matrix solutions (Van Loan,
// Lyapunov) with the closed forms of MODEL.md section 6, FENE-P with its cubic, and the
// equilibrium <Q^2> by quadrature with every closed form there is.
#include <gtest/gtest.h>

#include <cmath>

#include "polymer/references.h"

namespace ref = qflow::polymer::reference;
using qflow::polymer::Spring;
using qflow::polymer::Tensor;

TEST(References, GeneralStartupEqualsClosedFormShear) {
  for (double wi : {0.1, 1.0, 10.0}) {
    Tensor<2> kappa = Tensor<2>::Zero();
    kappa(0, 1) = wi;
    for (double t : {0.1, 1.0, 3.0, 10.0}) {
      const Tensor<2> a = ref::hookean_conformation<2>(kappa, t);
      const auto closed = ref::hookean_shear_startup(wi, t);
      const double scale = 1.0 + 2.0 * wi * wi;
      EXPECT_NEAR(a(0, 0), closed.xx, 1e-12 * scale) << "Wi " << wi << " t " << t;
      EXPECT_NEAR(a(0, 1), closed.xy, 1e-12 * scale);
      EXPECT_NEAR(a(1, 0), closed.xy, 1e-12 * scale);
      EXPECT_NEAR(a(1, 1), closed.yy, 1e-12 * scale);
    }
  }
}

// Long start-ups (the window averages of compare/ evaluate it up to thousands of lambda_H):
// the interval halved and doubled back stays positive definite and reaches the closed form,
// which is the steady state by then, where one Van Loan exponential of the whole interval
// lost its covariance to rounding.
TEST(References, LongStartupReachesTheSteadyState) {
  for (double wi : {1.0, 5.0}) {
    Tensor<2> kappa = Tensor<2>::Zero();
    kappa(0, 1) = wi;
    for (double t : {7.5, 2010.0}) {
      const Tensor<2> a = ref::hookean_conformation<2>(kappa, t);
      const auto closed = ref::hookean_shear_startup(wi, t);
      const double scale = 1.0 + 2.0 * wi * wi;
      EXPECT_NEAR(a(0, 0), closed.xx, 1e-12 * scale) << "Wi " << wi << " t " << t;
      EXPECT_NEAR(a(0, 1), closed.xy, 1e-12 * scale) << "Wi " << wi << " t " << t;
      EXPECT_NEAR(a(1, 1), closed.yy, 1e-12 * scale) << "Wi " << wi << " t " << t;
    }
  }
}

TEST(References, SteadyLyapunovSolutionEqualsClosedForms) {
  Tensor<3> shear = Tensor<3>::Zero();
  shear(0, 1) = 2.5;
  const Tensor<3> a = ref::hookean_steady_conformation<3>(shear);
  const auto closed = ref::hookean_shear_steady(2.5);
  EXPECT_NEAR(a(0, 0), closed.xx, 1e-12 * closed.xx);
  EXPECT_NEAR(a(0, 1), closed.xy, 1e-12 * closed.xx);
  EXPECT_NEAR(a(1, 1), 1.0, 1e-12);
  EXPECT_NEAR(a(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(a.trace() / 3.0, ref::hookean_q2_ratio_shear(3, 2.5), 1e-12 * a.trace());

  Tensor<2> elongation = Tensor<2>::Zero();
  elongation(0, 0) = 0.3;
  elongation(1, 1) = -0.3;
  const Tensor<2> e = ref::hookean_steady_conformation<2>(elongation);
  EXPECT_NEAR(e(0, 0), ref::hookean_elongation_steady(0.3).xx, 1e-12);
  EXPECT_NEAR(e(1, 1), ref::hookean_elongation_steady(0.3).yy, 1e-12);
  // Beyond lambda eps = 1/2 there is no steady state.
  elongation(0, 0) = 0.6;
  elongation(1, 1) = -0.6;
  EXPECT_FALSE(ref::hookean_steady_conformation<2>(elongation).allFinite());
  EXPECT_TRUE(std::isnan(ref::hookean_elongation_steady(0.6).xx));
}

// The steady state exists exactly while kappa - I/2 is stable (every eigenvalue in the left
// half-plane): 3D uniaxial elongation on either side of lambda eps = 1/2, and a flow whose
// kappa - I/2 has eigenvalues -3 and 0.1 +- i, so that its trace and determinant have the
// stable signs and only the third Routh-Hurwitz condition shows the growing mode.
TEST(References, SteadyConformationExistsExactlyWhileTheDriftIsStable) {
  for (double rate : {0.45, 0.55}) {
    Tensor<3> uniaxial = Tensor<3>::Zero();
    uniaxial.diagonal() << rate, -rate / 2, -rate / 2;
    const Tensor<3> a = ref::hookean_steady_conformation<3>(uniaxial);
    if (rate < 0.5) {
      EXPECT_NEAR(a(0, 0), 1.0 / (1.0 - 2.0 * rate), 1e-12 / (1.0 - 2.0 * rate));
      EXPECT_NEAR(a(1, 1), 1.0 / (1.0 + rate), 1e-12);
    } else {
      EXPECT_FALSE(a.allFinite()) << "lambda eps " << rate;
    }
  }
  Tensor<3> rotating = Tensor<3>::Zero();
  rotating(0, 0) = -2.5;
  rotating.bottomRightCorner<2, 2>() << 0.6, 1.0, -1.0, 0.6;
  EXPECT_FALSE(ref::hookean_steady_conformation<3>(rotating).allFinite());
  rotating(1, 1) = rotating(2, 2) = 0.4;  // eigenvalues -3 and -0.1 +- i: stable
  EXPECT_TRUE(ref::hookean_steady_conformation<3>(rotating).allFinite());
}

TEST(References, FenePSteadyShearSolvesItsCubicAndTendsToHookean) {
  for (int d : {2, 3}) {
    for (double wi : {0.0, 1.0, 50.0}) {
      const double b = 50.0;
      const auto f = ref::fene_p_shear_steady(d, b, wi);
      EXPECT_NEAR(b * f.z * f.z * f.z - (b + d) * f.z * f.z - 2 * wi * wi, 0.0, 1e-9 * (1 + wi * wi));
      const double trace = f.conformation.xx + f.conformation.yy + (d - 2) / f.z;
      EXPECT_NEAR(f.z, 1.0 / (1.0 - trace / b), 1e-10 * f.z);
    }
    // b -> infinity: Hookean.
    const auto hookean_limit = ref::fene_p_shear_steady(d, 1e12, 2.0);
    EXPECT_NEAR(hookean_limit.eta_p, 1.0, 1e-9);
    EXPECT_NEAR(hookean_limit.psi1, 2.0, 1e-9);
  }
  EXPECT_NEAR(ref::fene_p_equilibrium_q2(3, 50.0), 3.0 * 50.0 / 53.0, 1e-15);
  EXPECT_NEAR(ref::fene_equilibrium_q2(3, 50.0), 3.0 * 50.0 / 55.0, 1e-15);
}

TEST(References, EquilibriumQ2QuadratureGivesTheHookeanAndFeneClosedForms) {
  for (int d : {2, 3}) {
    EXPECT_NEAR(ref::equilibrium_q2(d, Spring::hookean()), d, 1e-12 * d);
    for (double b : {0.5, 1.0, 5.0, 10.0, 50.0, 1000.0, 1e5}) {
      const double exact = ref::fene_equilibrium_q2(d, b);  // D b / (b + D + 2)
      EXPECT_NEAR(ref::equilibrium_q2(d, Spring::fene(b)), exact, 1e-12 * exact) << "D " << d << " b " << b;
    }
  }
}

TEST(References, CohenEquilibriumQ2HasItsClosedFormAtB6In2DAndItsLargeBLimit) {
  // In 2D with x = Q^2/b, <Q^2> = b int x w dx / int w dx, w = exp(-b x/6) (1 - x)^(b/3); at
  // b = 6, w = e^-x (1 - x)^2 and the moments int x^n e^-x over [0, 1] give
  // <Q^2> = 6 (3 e - 8) / (e - 2).
  const double e = std::exp(1.0);
  EXPECT_NEAR(ref::equilibrium_q2(2, Spring::cohen(6.0)), 6.0 * (3.0 * e - 8.0) / (e - 2.0), 1e-12);
  for (int d : {2, 3}) {
    // Cohen's spring is softer than FENE's (f/Q = 1/3 + (2/3) / (1 - x) <= 1 / (1 - x)) and
    // stiffer than Hookean (f/Q >= 1).
    for (double b : {1.0, 10.0, 50.0}) {
      const double q2 = ref::equilibrium_q2(d, Spring::cohen(b));
      EXPECT_GT(q2, ref::fene_equilibrium_q2(d, b)) << "D " << d << " b " << b;
      EXPECT_LT(q2, d) << "D " << d << " b " << b;
    }
    // b -> infinity: V = Q^2/2 + Q^4/(6b) + O(b^-2), two thirds of FENE's Q^4/(4b), so to first
    // order in 1/b <Q^2> = D - (2/3) D (D + 2) / b (FENE: D - D (D + 2) / b). The relative
    // deviation from that line is O(1/b): 100 times smaller at b = 1e5 than at 1e3.
    const auto deviation = [d](double b) {
      const double q2 = ref::equilibrium_q2(d, Spring::cohen(b));
      return 1.0 - b * (d - q2) / (2.0 / 3.0 * d * (d + 2));
    };
    EXPECT_NEAR(deviation(1e3) / deviation(1e5), 100.0, 5.0) << "D " << d;
  }
}

TEST(References, GaussianEstimatorVariances) {
  // Equilibrium C = I: Var(QxQy) = 1, Var(Qx^2 - Qy^2) = 4 (Isserlis).
  EXPECT_DOUBLE_EQ(ref::variance_qxqy(1, 0, 1), 1.0);
  EXPECT_DOUBLE_EQ(ref::variance_first_normal_difference(1, 0, 1), 4.0);
}
