// Monaghan's artificial stress (particles/fluid/pair_terms.h, FluidParticleParameters::
// artificial_stress): the term is the tensile part of Pi in its principal axes, the pair force
// keeps Newton's third law (momentum to round-off), the run gives the same bits at any thread
// count and after a restart, it is refused outside the isothermal model, and under tension
// (the relative pressure with a negative background) it keeps the particles from pairing up,
// which they do without it: the tensile instability (README.md, "The tensile instability").
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "particles/fluid/pair_terms.h"
#include "particles_support.h"

using namespace qflow::particles;
using namespace qflow::particles::testing;

namespace {

// R of artificial_stress_term for a D x D tensor Pi, unpacked.
template <int D>
Eigen::Matrix<double, D, D> artificial_stress_of(const Eigen::Matrix<double, D, D>& pi, double epsilon, double inverse_d2) {
  double packed_pi[packed_size<D>], packed_r[packed_size<D>];
  for (int a = 0; a < D; ++a)
    for (int b = a; b < D; ++b) packed_pi[packed<D>(a, b)] = pi(a, b);
  artificial_stress_term<D>(packed_pi, epsilon, inverse_d2, packed_r);
  Eigen::Matrix<double, D, D> r;
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) r(a, b) = packed_r[packed<D>(a, b)];
  return r;
}

// The fraction of particles whose nearest neighbour (nearest image) is closer than `fraction`
// of the lattice spacing L0/n: about 0 on a lattice or a fluid, most of them once pairs form.
double paired_fraction(const FluidParticles& f, double fraction) {
  const std::size_t m = f.particles();
  const int d = f.parameters().dimension;
  const double spacing = 1.0 / static_cast<double>(f.parameters().particles_per_side);
  std::size_t paired = 0;
  for (std::size_t i = 0; i < m; ++i) {
    double nearest2 = 1.0;
    for (std::size_t j = 0; j < m; ++j) {
      if (j == i) continue;
      double r2 = 0.0;
      for (int a = 0; a < d; ++a) {
        double x = f.position(i, a) - f.position(j, a);
        x -= std::round(x);
        r2 += x * x;
      }
      nearest2 = std::min(nearest2, r2);
    }
    if (nearest2 < fraction * fraction * spacing * spacing) ++paired;
  }
  return static_cast<double>(paired) / static_cast<double>(m);
}

// The seed paper's solvent (2500 particles, r_c = 0.08, C5 = 1386) at rest under tension: the
// relative pressure with background p_b (negative) and artificial stress epsilon.
FluidParticleParameters solvent_under_tension(double background, double epsilon, double dt) {
  FluidParticleParameters p = with_relative_pressure(seed_paper_solvent(0.0, dt), background);
  p.artificial_stress = epsilon;
  return p;
}

}  // namespace

// R_i = eps sum_k max(0, -pi_k) e_k e_k / d_i^2: isotropic tension gives eps |P| I / d^2
// (Monaghan's fluid form), compression nothing, and a tensor with one tensile axis at 30
// degrees the repulsion along that axis alone; in 3D the same with a rotated tensor.
TEST(ArtificialStress, TermIsTheTensilePartOfPiInItsPrincipalAxes) {
  const double eps = 0.3, inverse_d2 = 0.25;
  EXPECT_LT((artificial_stress_of<2>(-2.0 * Eigen::Matrix2d::Identity(), eps, inverse_d2) -
             eps * 2.0 * inverse_d2 * Eigen::Matrix2d::Identity()).norm(), 1e-15);
  EXPECT_EQ(artificial_stress_of<2>(3.0 * Eigen::Matrix2d::Identity(), eps, inverse_d2).norm(), 0.0);
  const double angle = M_PI / 6.0;
  const Eigen::Vector2d tensile(std::cos(angle), std::sin(angle)), compressed(-std::sin(angle), std::cos(angle));
  const Eigen::Matrix2d pi = -1.5 * tensile * tensile.transpose() + 4.0 * compressed * compressed.transpose();
  EXPECT_LT((artificial_stress_of<2>(pi, eps, inverse_d2) - eps * 1.5 * inverse_d2 * tensile * tensile.transpose()).norm(),
            1e-14);
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  const Eigen::Vector3d principal(-1.0, 2.0, -0.5);
  const Eigen::Matrix3d pi3 = rotation * principal.asDiagonal() * rotation.transpose();
  const Eigen::Vector3d tension(1.0, 0.0, 0.5);
  const Eigen::Matrix3d expected = eps * inverse_d2 * rotation * tension.asDiagonal() * rotation.transpose();
  EXPECT_LT((artificial_stress_of<3>(pi3, eps, inverse_d2) - expected).norm(), 1e-14);
  EXPECT_EQ(artificial_stress_weight(1.0), 1.0);
  EXPECT_EQ(artificial_stress_weight(0.5), 0.0625);
  EXPECT_EQ(artificial_stress_weight(0.0), 0.0);
}

// The term enters s of the reversible pair force, symmetric in i and j: the total momentum of a
// fluid under tension with dumbbells stays put to round-off, at rest and in Lees–Edwards shear
// (y; x only at rest), while the term moves the particles (their state differs from the run
// without it).
TEST(ArtificialStress, ConservesMomentumToRoundOff) {
  for (double rate : {0.0, 2.0}) {
    FluidParticleParameters p = with_relative_pressure(small_system(2, 16), -0.05);
    p.shear_rate = rate;
    p.dumbbells = 1;
    p.polymer_stress_scale = 0.05;
    p.artificial_stress = 0.5;
    auto f = FluidParticles::create(p);
    p.artificial_stress = 0.0;
    auto without = FluidParticles::create(p);
    const Eigen::Vector3d start = f->moments().momentum;
    for (int n = 0; n < 1000; ++n) {
      f->step();
      without->step();
    }
    const Eigen::Vector3d end = f->moments().momentum;
    EXPECT_NE(f->position(0, 0), without->position(0, 0)) << "rate " << rate;
    EXPECT_LT(std::abs(end[1] - start[1]), 1e-13) << "rate " << rate;
    if (rate == 0.0) {
      EXPECT_LT(std::abs(end[0] - start[0]), 1e-13);
    }
  }
}

// The same bits at one and two threads, and a fluid restored from a checkpoint (which holds
// R_i) continues as the uninterrupted one, bit for bit.
TEST(ArtificialStress, SameBitsAtAnyThreadCountAndAfterARestart) {
  FluidParticleParameters p = with_relative_pressure(small_system(2, 30), -0.05);
  p.shear_rate = 1.0;
  p.dumbbells = 2;
  p.artificial_stress = 0.5;
  auto state_after = [&](int threads, int steps) {
    omp_set_num_threads(threads);
    auto f = FluidParticles::create(p);
    for (int n = 0; n < steps; ++n) f->step();
    return f;
  };
  auto same_state = [](const FluidParticles& x, const FluidParticles& y) {
    for (std::size_t i = 0; i < x.particles(); ++i)
      for (int a = 0; a < 2; ++a)
        if (x.position(i, a) != y.position(i, a) || x.velocity(i, a) != y.velocity(i, a) ||
            x.elongation(i, 1, a) != y.elongation(i, 1, a))
          return false;
    return true;
  };
  auto one = state_after(1, 60), two = state_after(2, 60);
  EXPECT_TRUE(same_state(*one, *two));
  auto first_half = state_after(2, 30);
  auto continued = FluidParticles::create(p);
  continued->restore(first_half->checkpoint());
  for (int n = 0; n < 30; ++n) continued->step();
  omp_set_num_threads(2);
  EXPECT_TRUE(same_state(*one, *continued));
  EXPECT_TRUE(first_half->checkpoint().arrays.count("artificial_stress_0"));
}

// A negative epsilon, and the term in the thermal model (it is not a GENERIC term, and the
// energy balance has no heat for its work): refused with the reason.
TEST(ArtificialStress, IsRefusedWhereItDoesNotApply) {
  const auto message = refusal_of;
  FluidParticleParameters negative = small_system(2, 16);
  negative.artificial_stress = -0.1;
  EXPECT_NE(message(negative).find("artificial stress epsilon must be >= 0"), std::string::npos) << message(negative);
  FluidParticleParameters thermal = small_system(2, 16);
  thermal.density = DensityForm::summed;
  thermal.thermal.energy = EnergyEquation::ideal_gas;
  thermal.artificial_stress = 0.2;
  EXPECT_NE(message(thermal).find("isothermal model"), std::string::npos) << message(thermal);
  FluidParticleParameters isothermal = small_system(2, 16);
  isothermal.artificial_stress = 0.2;
  EXPECT_EQ(message(isothermal), "");
}

// The tensile instability and its cure (README.md, "The tensile instability"): the seed
// paper's solvent at rest under tension (the relative pressure with p_b = -0.05 and -0.01 C5
// rho0), 1000 steps (0.25 lambda_H; the pairs form within the first 500): without the term
// most particles pair up (measured: 81% and 85% of them have a neighbour within half a
// spacing), with epsilon = 1 at p_b = -0.05 and 0.5 at -0.01 none does (measured 0, and still
// 0 after 4 lambda_H). In 3D (2744 particles, r_c = 0.1635), p_b = -0.05, 2000 steps: 56%
// paired without, none with epsilon = 0.5. Checked at more than 40% and at most 1%.
TEST(ArtificialStress, KeepsTheParticlesFromPairingUnderTension) {
  struct Case {
    int dimension;
    double background, epsilon;
    int steps;
  };
  for (const Case c : {Case{2, -0.05, 1.0, 1000}, Case{2, -0.01, 0.5, 1000}, Case{3, -0.05, 0.5, 2000}}) {
    auto paired_after = [&](double epsilon) {
      FluidParticleParameters p = solvent_under_tension(c.background, epsilon, 2.5e-4);
      if (c.dimension == 3) {
        p.dimension = 3;
        p.particles_per_side = 14;
        p.cutoff = 0.1635;
      }
      auto f = FluidParticles::create(p);
      for (int n = 0; n < c.steps; ++n) f->step();
      return paired_fraction(*f, 0.5);
    };
    EXPECT_GT(paired_after(0.0), 0.4) << c.dimension << "D, p_b = " << c.background;
    EXPECT_LE(paired_after(c.epsilon), 0.01) << c.dimension << "D, p_b = " << c.background << ", epsilon = " << c.epsilon;
  }
}
