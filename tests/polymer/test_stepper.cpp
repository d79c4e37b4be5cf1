// Time-step bias of each stepper, at the order stepper.h states. The Hookean equilibrium is
// the test problem whose discrete stationary law is known in closed form:
//   Euler–Maruyama  Q' = (1 - dt/2) Q + sqrt(dt) xi  =>  <Qx^2> = 1 / (1 - dt/4)   (order 1)
//   exact update                                      =>  <Qx^2> = 1 at any dt
// FENE has no closed form for the discrete law: its bias is measured against the exact FENE
// equilibrium <Q^2> = D b / (b + D + 2) and its order read off the halving of dt.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "polymer/references.h"
#include "test_support.h"

namespace ref = qflow::polymer::reference;
using namespace qflow::polymer;
using namespace qflow::polymer::testing;

namespace {

// <Q^2>/D after relaxing for t_end, with its standard error (independent dumbbells).
std::pair<double, double> equilibrium_q2_per_component(EnsembleParameters p, double t_end) {
  const auto ensemble = run_until(p, t_end);
  const int d = p.dimension;
  const auto [q2, se] = ensemble_mean(*ensemble, [d](const double* q) {
    double s = 0;
    for (int a = 0; a < d; ++a) s += q[a] * q[a];
    return s;
  });
  return {q2 / d, se / d};
}

}  // namespace

TEST(StepperBias, EulerMaruyamaHookeanIsFirstOrderAsPredicted) {
  std::vector<double> bias, bias_se;
  for (double dt : {0.4, 0.2, 0.1}) {
    EnsembleParameters p = shear_parameters(2, 1000000, 0.0, dt, 3);
    p.integrator = Integrator::euler_maruyama;
    const auto [q2, se] = equilibrium_q2_per_component(p, 24.0);
    const double predicted = 1.0 / (1.0 - dt / 4.0);
    EXPECT_NEAR(q2, predicted, 4 * se) << "dt = " << dt;
    bias.push_back(q2 - 1.0);
    bias_se.push_back(se);
  }
  // Halving dt halves the bias: observed order log2(b(dt)/b(dt/2)) = 1 within its error.
  for (int k = 0; k < 2; ++k) {
    const double order = std::log2(bias[k] / bias[k + 1]);
    const double order_se = std::hypot(bias_se[k] / bias[k], bias_se[k + 1] / bias[k + 1]) / std::log(2.0);
    EXPECT_NEAR(order, 1.0, 4 * order_se + 0.05) << "order between dt and dt/2, k = " << k;
  }
}

TEST(StepperBias, ExactUpdateHasNoTimeStepBias) {
  for (double dt : {0.1, 1.0, 4.0}) {
    const auto [q2, se] = equilibrium_q2_per_component(shear_parameters(3, 1000000, 0.0, dt, 5), 24.0);
    EXPECT_NEAR(q2, 1.0, 4 * se) << "dt = " << dt;
  }
}

TEST(StepperBias, ExactUpdateMatchesTheStartUpCurveWithOneLargeStep) {
  // One step of 3 lambda_H in shear lands on the exact start-up conformation.
  const double wi = 1.0, t = 3.0;
  auto ensemble = Ensemble::create(shear_parameters(2, 400000, wi, t, 9));
  ensemble->step();
  const auto exact = ref::hookean_shear_startup(wi, t);
  const auto [axy, se] = ensemble_mean(*ensemble, [](const double* q) { return q[0] * q[1]; });
  EXPECT_NEAR(axy, exact.xy, 4 * se);
}

TEST(StepperBias, SemiImplicitFeneBiasShrinksAtSecondOrder) {
  // b = 10 makes the spring strongly non-linear at equilibrium. Measured (seed 7, N = 2e6):
  // bias 6.4e-3, 2.0e-3, 4.1e-4 (+- 4.4e-4) at dt = 0.8, 0.4, 0.2: observed order 1.65 +- 0.33
  // between the first two, consistent with weak order 2.
  const double b = 10.0;
  const double exact = ref::fene_equilibrium_q2(2, b) / 2.0;
  std::vector<double> bias, bias_se;
  for (double dt : {0.8, 0.4, 0.2}) {
    EnsembleParameters p = shear_parameters(2, 2000000, 0.0, dt, 7);
    p.spring = Spring::fene(b);
    p.integrator = Integrator::semi_implicit;
    const auto [q2, se] = equilibrium_q2_per_component(p, 24.0);
    bias.push_back(q2 - exact);
    bias_se.push_back(se);
    std::printf("semi-implicit FENE b=%g dt=%.2f: <Q^2>/D = %.5f, exact %.5f, bias %.2e +- %.1e\n", b,
                dt, q2, exact, q2 - exact, se);
  }
  ASSERT_GT(std::abs(bias[0]), 4 * bias_se[0]) << "the largest step must show a measurable bias";
  const double order = std::log2(bias[0] / bias[1]);
  const double order_se = std::hypot(bias_se[0] / bias[0], bias_se[1] / bias[1]) / std::log(2.0);
  std::printf("observed weak order %.2f +- %.2f\n", order, order_se);
  EXPECT_NEAR(order, 2.0, 4 * order_se + 0.1);
  EXPECT_LT(std::abs(bias[2]), std::abs(bias[1]));
}

TEST(StepperBias, ExactUpdateRefusesFiniteSpringsWhichTakeTheSemiImplicitOne) {
  for (const Spring spring : {Spring::fene(50), Spring::cohen(50)}) {
    EXPECT_THROW(make_stepper<2>(Integrator::exact_linear, Tensor<2>::Zero(), spring, 0.1), std::invalid_argument)
        << to_string(spring.law);
    EXPECT_EQ(default_integrator(spring.law), Integrator::semi_implicit) << to_string(spring.law);
  }
  EXPECT_EQ(default_integrator(SpringLaw::hookean), Integrator::exact_linear);
  EXPECT_THROW(make_stepper<2>(Integrator::euler_maruyama, Tensor<2>::Zero(), Spring::hookean(), -0.1),
               std::invalid_argument);
}

TEST(SemiImplicitCorrector, SolvesTheImplicitSpringEquationInsideQ0) {
  // |Q'| (1 + (dt/4) f(|Q'|)/|Q'|) = |Gamma| with |Q'| < sqrt(b), for FENE's f/Q = 1/(1 - x) and
  // Cohen's (3 - x)/(3 (1 - x)), x = |Q'|^2/b, for short and long steps and from nearly relaxed
  // to far beyond full extension. The left side is increasing in |Q'|, so the root is right to
  // 4 ulp when the residual changes sign within 4 ulp of it (a residual test would be
  // ill-conditioned near Q0, where the left side is steep).
  const double b = 50.0;
  for (const Spring spring : {Spring::fene(b), Spring::cohen(b)}) {
    for (double dt : {1e-4, 0.01, 0.5}) {
      const SemiImplicit<2> stepper(Tensor<2>::Zero(), spring, dt);
      for (double gamma : {0.0, 1e-3, 0.5, 3.0, 7.0, 7.07, 20.0, 1e3, 1e6}) {
        const double length = stepper.corrected_length(gamma);
        const std::string where = std::string(to_string(spring.law)) + " dt " + std::to_string(dt) +
                                  " |Gamma| " + std::to_string(gamma);
        ASSERT_LT(length, std::sqrt(b)) << where;
        ASSERT_GE(length, 0.0) << where;
        const auto residual = [&](double l) { return l * (1.0 + 0.25 * dt * spring.force_factor(l * l)) - gamma; };
        const double ulps = 4.0 * std::numeric_limits<double>::epsilon();
        EXPECT_LE(residual(length * (1.0 - ulps)), 0.0) << where;
        EXPECT_GE(residual(std::min(length * (1.0 + ulps), std::sqrt(b) * (1.0 - 1e-16))), 0.0) << where;
      }
    }
  }
}
