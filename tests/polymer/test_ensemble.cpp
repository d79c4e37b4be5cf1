// The ensemble method against MODEL.md section 6. Dumbbells are independent, so an average
// over N of them at one time has the standard error sd/sqrt(N) computed from the ensemble
// itself, or from the Gaussian (Isserlis) variances where Q is exactly Gaussian (Hookean
// springs, exact update). Every tolerance is 4 such standard errors.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include "polymer/references.h"
#include "test_support.h"

namespace ref = qflow::polymer::reference;
using namespace qflow::polymer;
using namespace qflow::polymer::testing;

namespace {

double squared(const double* q, int d) {
  double s = 0;
  for (int a = 0; a < d; ++a) s += q[a] * q[a];
  return s;
}

}  // namespace

class Equilibrium : public ::testing::TestWithParam<int> {};

TEST_P(Equilibrium, HookeanMeanSquareLengthIsDkTOverH) {
  const int d = GetParam();
  auto p = shear_parameters(d, 200000, 0.0, 0.5);
  const auto ensemble = run_until(p, 10.0);
  const auto [q2, se] = ensemble_mean(*ensemble, [dimension = d](const double* q) { return squared(q, dimension); });
  // Gaussian: Var(Q^2) = 2 D, so SE = sqrt(2 D / N).
  EXPECT_NEAR(se, std::sqrt(2.0 * d / p.dumbbells), 0.05 * se);
  EXPECT_NEAR(q2, d, 4 * se) << "D = " << d;
}

namespace {
// <Q^2> and its standard error over 2e5 dumbbells drawn by the equilibrium sampler of `spring`
// in d dimensions (the semi-implicit scheme's ensemble, before any step).
std::pair<double, double> sampled_q2(int d, const Spring& spring) {
  EnsembleParameters p = shear_parameters(d, 200000, 0.0, 0.01);
  p.spring = spring;
  p.integrator = Integrator::semi_implicit;
  return ensemble_mean(*Ensemble::create(p), [d](const double* q) { return squared(q, d); });
}
}  // namespace

TEST_P(Equilibrium, FeneSamplerGivesExactEquilibrium) {
  const int d = GetParam();
  const auto [q2, se] = sampled_q2(d, Spring::fene(10.0));
  EXPECT_NEAR(q2, ref::fene_equilibrium_q2(d, 10.0), 4 * se);
}

// Cohen's law (spring.h): the rejection sampler's draws, and an ensemble stepped by the
// semi-implicit scheme for 5 relaxation times, against the <Q^2>_eq of the quadrature
// (references.h). The scheme's bias is O(dt^2): FENE's at b = 10 is 2e-3 per component at
// dt = 0.4 (test_stepper.cpp), so about 1e-4 in <Q^2> at dt = 0.05, far below the standard
// error of 2e5 dumbbells, about 4e-3.
TEST_P(Equilibrium, CohenSamplerGivesExactEquilibrium) {
  const int d = GetParam();
  const auto [q2, se] = sampled_q2(d, Spring::cohen(10.0));
  EXPECT_NEAR(q2, ref::equilibrium_q2(d, Spring::cohen(10.0)), 4 * se) << "D = " << d;
}

TEST_P(Equilibrium, CohenEnsembleStaysAtEquilibriumUnderTheSemiImplicitStep) {
  const int d = GetParam();
  EnsembleParameters p = shear_parameters(d, 200000, 0.0, 0.05, 3);
  p.spring = Spring::cohen(10.0);
  p.integrator = default_integrator(p.spring.law);
  ASSERT_EQ(p.integrator, Integrator::semi_implicit);
  const auto ensemble = run_until(p, 5.0);
  const auto [q2, se] = ensemble_mean(*ensemble, [dimension = d](const double* q) { return squared(q, dimension); });
  EXPECT_NEAR(q2, ref::equilibrium_q2(d, p.spring), 4 * se) << "D = " << d;
  // <Q f(Q)> = I at equilibrium for any law (integration by parts against exp(-V)).
  const auto [kramers_xx, kramers_se] = ensemble_mean(*ensemble, [&](const double* q) {
    return q[0] * q[0] * p.spring.force_factor(squared(q, d));
  });
  EXPECT_NEAR(kramers_xx, 1.0, 4 * kramers_se) << "D = " << d;
}

INSTANTIATE_TEST_SUITE_P(Dimensions, Equilibrium, ::testing::Values(2, 3));

struct ShearCase {
  int dimension;
  double wi;
};

class SteadyShear : public ::testing::TestWithParam<ShearCase> {};

TEST_P(SteadyShear, ViscosityNormalStressAndLengthMatchHookeanTheory) {
  const auto [d, wi] = GetParam();
  const std::size_t n = 400000;
  const auto ensemble = run_until(shear_parameters(d, n, wi, 0.5), 30.0);  // e^-30 of the start left
  const auto steady = ref::hookean_shear_steady(wi);

  // eta_p = <Qx Qy>/Wi in n kT lambda_H; SE from Var(Qx Qy) = Cxx Cyy + Cxy^2.
  const auto [qxqy, qxqy_se] = ensemble_mean(*ensemble, [](const double* q) { return q[0] * q[1]; });
  const double qxqy_sd = std::sqrt(ref::variance_qxqy(steady.xx, steady.xy, steady.yy) / n);
  EXPECT_NEAR(qxqy_se, qxqy_sd, 0.05 * qxqy_sd);
  EXPECT_NEAR(qxqy / wi, 1.0, 4 * qxqy_sd / wi) << "eta_p at Wi " << wi;

  // psi1 = <Qx^2 - Qy^2>/Wi^2, where the signal stands above the noise.
  const double n1_sd = std::sqrt(ref::variance_first_normal_difference(steady.xx, steady.xy, steady.yy) / n);
  const auto [n1, n1_se] = ensemble_mean(*ensemble, [](const double* q) { return q[0] * q[0] - q[1] * q[1]; });
  EXPECT_NEAR(n1_se, n1_sd, 0.05 * n1_sd);
  if (2 * wi * wi > 4 * n1_sd) {
    EXPECT_NEAR(n1 / (wi * wi), 2.0, 4 * n1_sd / (wi * wi)) << "psi1 at Wi " << wi;
  }

  // <Q^2>/<Q^2>_eq = 1 + 2 Wi^2 / D.
  const auto [q2, q2_se] = ensemble_mean(*ensemble, [dimension = d](const double* q) { return squared(q, dimension); });
  EXPECT_NEAR(q2 / d, ref::hookean_q2_ratio_shear(d, wi), 4 * q2_se / d) << "q2_ratio at Wi " << wi;
}

INSTANTIATE_TEST_SUITE_P(WeissenbergNumbers, SteadyShear,
                         ::testing::Values(ShearCase{2, 0.1}, ShearCase{2, 1.0}, ShearCase{2, 10.0},
                                           ShearCase{3, 0.1}, ShearCase{3, 1.0}, ShearCase{3, 10.0}));

TEST(StartUpShear, ConformationFollowsTheExactCurveAtFiveTimes) {
  const double wi = 2.0;
  const std::size_t n = 200000;
  auto ensemble = Ensemble::create(shear_parameters(2, n, wi, 0.05));
  for (double t : {0.25, 0.5, 1.0, 2.0, 4.0}) {
    while (ensemble->time() < t - 1e-9) ensemble->step();
    const auto exact = ref::hookean_shear_startup(wi, t);
    const auto [axy, axy_se] = ensemble_mean(*ensemble, [](const double* q) { return q[0] * q[1]; });
    const auto [axx, axx_se] = ensemble_mean(*ensemble, [](const double* q) { return q[0] * q[0]; });
    EXPECT_NEAR(axy, exact.xy, 4 * axy_se) << "A_xy at t = " << t;
    EXPECT_NEAR(axx, exact.xx, 4 * axx_se) << "A_xx at t = " << t;
  }
}

// Over R independent ensembles of N dumbbells, the variance of the ensemble averages of
// Qx Qy and Qx^2 - Qy^2 equals the single-dumbbell variance over N (MODEL.md section 6).
class EstimatorVariance : public ::testing::TestWithParam<std::size_t> {};

TEST_P(EstimatorVariance, EqualsSingleDumbbellVarianceOverN) {
  const std::size_t n = GetParam();
  const std::size_t realisations = 2000;
  const double wi = 1.0, t = 5.0;
  std::vector<double> shear_means, normal_means;
  for (std::size_t r = 0; r < realisations; ++r) {
    // One exact step of length t: the exact update has no time-step error.
    auto ensemble = Ensemble::create(shear_parameters(2, n, wi, t, 1000 + r));
    ensemble->step();
    const EnsembleMoments m = ensemble->moments();
    shear_means.push_back(m.conformation(0, 1));
    normal_means.push_back(m.conformation(0, 0) - m.conformation(1, 1));
  }
  const auto sample_variance = [](const std::vector<double>& x) {
    double mean = 0, squares = 0;
    for (double v : x) mean += v;
    mean /= x.size();
    for (double v : x) squares += (v - mean) * (v - mean);
    return squares / (x.size() - 1);
  };
  const auto c = ref::hookean_shear_startup(wi, t);
  const double expected_shear = ref::variance_qxqy(c.xx, c.xy, c.yy) / n;
  const double expected_normal = ref::variance_first_normal_difference(c.xx, c.xy, c.yy) / n;
  // The sample variance itself scatters by about sqrt(2/(R-1)) = 3.2%: 10% is 3 of those.
  EXPECT_NEAR(sample_variance(shear_means) / expected_shear, 1.0, 0.10) << "N = " << n;
  EXPECT_NEAR(sample_variance(normal_means) / expected_normal, 1.0, 0.10) << "N = " << n;
}

INSTANTIATE_TEST_SUITE_P(EnsembleSizes, EstimatorVariance, ::testing::Values(100, 10000));

namespace {
// Steps the ensemble 1000 times, failing at the first step that leaves a dumbbell at or
// beyond Q0; the largest Q^2/b seen (every 50 steps).
double largest_extension_fraction(Ensemble& ensemble) {
  double max_fraction = 0;
  for (int s = 0; s < 1000; ++s) {
    if (ensemble.step() != 0) {
      ADD_FAILURE() << "a dumbbell reached Q0 at step " << s;
      break;
    }
    if (s % 50 == 0) max_fraction = std::max(max_fraction, ensemble.moments().max_extension_fraction);
  }
  return max_fraction;
}
}  // namespace

TEST(Fene, SemiImplicitNeverReachesQ0EvenAtWi50) {
  EnsembleParameters p = shear_parameters(3, 20000, 50.0, 0.01);
  p.spring = Spring::fene(50.0);
  p.integrator = Integrator::semi_implicit;
  const double max_fraction = largest_extension_fraction(*Ensemble::create(p));
  EXPECT_LT(max_fraction, 1.0);
  EXPECT_GT(max_fraction, 0.9);  // the flow does stretch the dumbbells close to Q0
}

TEST(Fene, EulerMaruyamaOverstretchesAtWi50AndSaysSo) {
  EnsembleParameters p = shear_parameters(3, 20000, 50.0, 0.01);
  p.spring = Spring::fene(50.0);
  p.integrator = Integrator::euler_maruyama;
  auto ensemble = Ensemble::create(p);
  std::size_t overstretched = 0;
  for (int s = 0; s < 1000 && overstretched == 0; ++s) overstretched = ensemble->step();
  EXPECT_GT(overstretched, 0u);
}

// Planar elongation at Wi = 50, far beyond the Hookean coil-stretch limit Wi = 1/2: Cohen
// dumbbells are held near Q0 (where f/Q = 1/3 + (2/3)/(1 - x) = 2 Wi, 1 - x ~ 7e-3).
namespace {
EnsembleParameters cohen_elongation(Integrator integrator) {
  EnsembleParameters p = shear_parameters(3, 20000, 0.0, 0.01);
  p.kappa(0, 0) = 50.0;
  p.kappa(1, 1) = -50.0;
  p.spring = Spring::cohen(50.0);
  p.integrator = integrator;
  return p;
}
}  // namespace

TEST(Cohen, SemiImplicitNeverReachesQ0InStrongElongation) {
  const double max_fraction = largest_extension_fraction(*Ensemble::create(cohen_elongation(Integrator::semi_implicit)));
  EXPECT_LT(max_fraction, 1.0);
  EXPECT_GT(max_fraction, 0.99);  // the flow does stretch the dumbbells close to Q0
}

TEST(Cohen, EulerMaruyamaOverstretchesInStrongElongationAndSaysSo) {
  auto ensemble = Ensemble::create(cohen_elongation(Integrator::euler_maruyama));
  std::size_t overstretched = 0;
  for (int s = 0; s < 1000 && overstretched == 0; ++s) overstretched = ensemble->step();
  EXPECT_GT(overstretched, 0u);
}

TEST(Fene, SteadyShearViscosityDiffersFromFeneP) {
  // b = 50, Wi = 1, 3D. The Peterlin closure is an approximation: the exact FENE dumbbell
  // viscosity differs from FENE-P's 1/Z. Measured here (seed 1, N = 2e5, dt = 0.02, t = 15):
  // FENE eta_p = 0.867 +- 0.004 against FENE-P 0.9145, 5% (12 standard errors) lower; both
  // below the Hookean value 1.
  const double b = 50.0, wi = 1.0;
  EnsembleParameters p = shear_parameters(3, 200000, wi, 0.02);
  p.spring = Spring::fene(b);
  p.integrator = Integrator::semi_implicit;
  const auto ensemble = run_until(p, 15.0);
  const auto [eta, se] = ensemble_mean(*ensemble, [&](const double* q) {
    return q[0] * q[1] * p.spring.force_factor(squared(q, 3)) / wi;
  });
  const auto fene_p = ref::fene_p_shear_steady(3, b, wi);
  std::printf("FENE b=%g Wi=%g: eta_p = %.4f +- %.4f; FENE-P eta_p = %.4f; difference %.4f (%.1f SE)\n",
              b, wi, eta, se, fene_p.eta_p, eta - fene_p.eta_p, (eta - fene_p.eta_p) / se);
  EXPECT_GT(std::abs(eta - fene_p.eta_p), 4 * se) << "FENE and FENE-P should differ measurably";
  EXPECT_LT(eta + 4 * se, 1.0) << "FENE thins below the Hookean viscosity";
  EXPECT_LT(fene_p.eta_p, 1.0);
}

TEST(Reproducibility, SameBitsAtOneAndTwoThreadsAndForTheSameSeed) {
  EnsembleParameters p = shear_parameters(3, 5000, 1.0, 0.05, 42);  // not a multiple of the block
  const auto run = [&](int threads, std::uint32_t seed) {
    omp_set_num_threads(threads);
    p.seed = seed;
    auto e = run_until(p, 2.5);
    const auto q = e->configurations();
    const auto m = e->moments();
    std::vector<double> all(q);
    all.insert(all.end(), m.kramers.data(), m.kramers.data() + 9);
    return all;
  };
  const auto one = run(1, 42), two = run(2, 42), again = run(2, 42), other = run(2, 43);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(two.data(), again.data(), two.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(two.data(), other.data(), two.size() * sizeof(double)), 0);
  omp_set_num_threads(omp_get_num_procs());
}
