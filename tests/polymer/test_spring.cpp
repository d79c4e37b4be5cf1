// Spring laws: force = -dV/dQ (Eq. 17 of the seed paper), checked by finite differences.
#include <gtest/gtest.h>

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

TEST(Spring, FenePClosure) {
  EXPECT_DOUBLE_EQ(qflow::polymer::fene_p_closure(0.0, 50.0), 1.0);
  EXPECT_DOUBLE_EQ(qflow::polymer::fene_p_closure(25.0, 50.0), 2.0);
}
