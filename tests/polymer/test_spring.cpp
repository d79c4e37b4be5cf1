// Spring laws: force = -dV/dQ (Eq. 17 of the seed paper), checked by finite differences, and
// each law's limits.
#include <gtest/gtest.h>

#include <limits>

#include "polymer/spring.h"

using qflow::polymer::Spring;

namespace {

// f(Q) = Q * factor(Q^2) must equal dV/dQ along Q: dV/d|Q| = |Q| factor.
void expect_force_is_potential_gradient(const Spring& spring, double q) {
  const double h = 1e-6;
  const double dv = (spring.potential((q + h) * (q + h)) - spring.potential((q - h) * (q - h))) / (2 * h);
  EXPECT_NEAR(dv, q * spring.force_factor(q * q), 1e-7 * (1.0 + std::abs(dv))) << "at |Q| = " << q;
}

}  // namespace

TEST(Spring, HookeanForceIsLinear) {
  const Spring s = Spring::hookean();
  for (double q : {0.1, 1.0, 3.0}) expect_force_is_potential_gradient(s, q);
  EXPECT_DOUBLE_EQ(s.force_factor(123.0), 1.0);
  EXPECT_DOUBLE_EQ(s.extension_fraction(5.0), 0.0);
}

TEST(Spring, FeneForceIsPotentialGradientAndDivergesAtQ0) {
  const Spring s = Spring::fene(50.0);
  for (double q : {0.1, 1.0, 5.0, 7.0}) expect_force_is_potential_gradient(s, q);
  EXPECT_GT(s.force_factor(49.999), 1e4);
  EXPECT_NEAR(s.extension_fraction(25.0), 0.5, 1e-15);
}

TEST(Spring, FeneRejectsNonPositiveExtensibility) {
  EXPECT_THROW(Spring::fene(0.0), std::invalid_argument);
  EXPECT_THROW(Spring::fene(-1.0), std::invalid_argument);
}

TEST(Spring, CohenForceIsPotentialGradientHookeanAtSmallQAndDivergesAtQ0) {
  const double b = 50.0;
  const Spring s = Spring::cohen(b);
  for (double q : {0.1, 1.0, 5.0, 7.0}) expect_force_is_potential_gradient(s, q);
  // x = Q^2/b -> 0: f(Q)/Q = 1 + (2/3) x + (2/3) x^2 + ..., V = Q^2/2 + b x^2/6 + b x^3/9 + ...
  const double q2 = 1e-4, x = q2 / b;
  EXPECT_NEAR(s.force_factor(q2), 1.0 + (2.0 / 3.0) * x, x * x);
  EXPECT_NEAR(s.potential(q2), 0.5 * q2 + b * x * x / 6.0, b * x * x * x);
  // At Q0 the force diverges as (2/3) / (1 - x): two thirds of FENE's 1 / (1 - x).
  for (double x : {0.5, 0.9, 0.999, 1.0 - 1e-9}) {
    EXPECT_NEAR(s.force_factor(x * b), 1.0 / 3.0 + (2.0 / 3.0) / (1.0 - x), 1e-12 * s.force_factor(x * b)) << x;
    EXPECT_LT(s.force_factor(x * b), Spring::fene(b).force_factor(x * b)) << x;
  }
  EXPECT_NEAR(s.extension_fraction(25.0), 0.5, 1e-15);
  EXPECT_TRUE(s.finitely_extensible());
  EXPECT_FALSE(Spring::hookean().finitely_extensible());
}

TEST(Spring, CohenRejectsNonPositiveOrInfiniteExtensibility) {
  EXPECT_THROW(Spring::cohen(0.0), std::invalid_argument);
  EXPECT_THROW(Spring::cohen(-1.0), std::invalid_argument);
  EXPECT_THROW(Spring::cohen(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(Spring, FenePClosure) {
  EXPECT_DOUBLE_EQ(qflow::polymer::fene_p_closure(0.0, 50.0), 1.0);
  EXPECT_DOUBLE_EQ(qflow::polymer::fene_p_closure(25.0, 50.0), 2.0);
}
