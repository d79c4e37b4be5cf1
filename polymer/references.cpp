#include "polymer/references.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>

#include "polymer/stepper.h"

namespace qflow::polymer::reference {

// <QQ>(t) = E E^T + Sigma from <QQ>(0) = I. The Van Loan exponential of a long interval loses
// the covariance's positive definiteness to rounding (at Wi = 1, t of order 10^3), so the
// interval is halved to h <= 1 lambda_H (exactly: by powers of two) and doubled back,
// Sigma(2h) = E(h) Sigma(h) E(h)^T + Sigma(h), E(2h) = E(h)^2: for t <= 1 the one exponential.
template <int D>
Tensor<D> hookean_conformation(const Tensor<D>& kappa, double t) {
  if (t <= 0.0) return Tensor<D>::Identity();
  int doublings = 0;
  double h = t;
  for (; h > 1.0; h *= 0.5) ++doublings;
  const ExactLinear<D> exact(kappa, h);
  Tensor<D> e = exact.propagator(), sigma = exact.noise_covariance();
  for (int k = 0; k < doublings; ++k) {
    sigma = (e * sigma * e.transpose() + sigma).eval();
    e = (e * e).eval();
  }
  return e * e.transpose() + sigma;
}

namespace {

// Whether every eigenvalue of the real D x D matrix m has a negative real part, by the
// Routh-Hurwitz conditions on its characteristic polynomial
// lambda^D + c_1 lambda^(D-1) + ... + c_D: in 2D c_1 = -tr m > 0 and c_2 = det m > 0; in 3D
// c_1 = -tr m > 0, c_3 = -det m > 0 and c_1 c_2 > c_3, with c_2 the sum of the principal 2 x 2
// minors.
template <int D>
bool is_hurwitz(const Tensor<D>& m) {
  const double c1 = -m.trace();
  if constexpr (D == 2) {
    return c1 > 0.0 && m.determinant() > 0.0;
  } else {
    const double c2 = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) + m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0) +
                      m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
    const double c3 = -m.determinant();
    return c1 > 0.0 && c3 > 0.0 && c1 * c2 > c3;
  }
}

}  // namespace

template <int D>
Tensor<D> hookean_steady_conformation(const Tensor<D>& kappa) {
  const Tensor<D> drift = kappa - 0.5 * Tensor<D>::Identity();
  if (!is_hurwitz<D>(drift)) return Tensor<D>::Constant(std::numeric_limits<double>::quiet_NaN());
  // vec(kappa A + A kappa^T - A) = (I (x) (kappa - I/2) + (kappa - I/2) (x) I) vec(A) = -vec(I).
  constexpr int n = D * D;
  Eigen::Matrix<double, n, n> lyapunov = Eigen::Matrix<double, n, n>::Zero();
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b)
      for (int c = 0; c < D; ++c) {
        lyapunov(a + D * b, c + D * b) += drift(a, c);  // (drift A)_ab
        lyapunov(a + D * b, a + D * c) += drift(b, c);  // (A drift^T)_ab
      }
  Eigen::Matrix<double, n, 1> rhs;
  for (int b = 0; b < D; ++b)
    for (int a = 0; a < D; ++a) rhs(a + D * b) = a == b ? -1.0 : 0.0;
  const Eigen::Matrix<double, n, 1> solution = lyapunov.fullPivLu().solve(rhs);
  Tensor<D> a;
  for (int b = 0; b < D; ++b)
    for (int c = 0; c < D; ++c) a(c, b) = solution(c + D * b);
  return a;
}

Eigen::Matrix3d hookean_conformation(int dimension, const Eigen::Matrix3d& kappa, std::optional<double> t) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  if (dimension == 2) {
    const Tensor<2> kappa2 = kappa.topLeftCorner<2, 2>();
    a.topLeftCorner<2, 2>() = t ? hookean_conformation<2>(kappa2, *t) : hookean_steady_conformation<2>(kappa2);
  } else {
    a = t ? hookean_conformation<3>(kappa, *t) : hookean_steady_conformation<3>(kappa);
  }
  return a;
}

ShearConformation hookean_shear_startup(double wi, double t) {
  const double decay = std::exp(-t);
  return {1.0 + 2.0 * wi * wi * (1.0 - (1.0 + t) * decay), wi * (1.0 - decay), 1.0};
}

ShearConformation hookean_shear_steady(double wi) { return {1.0 + 2.0 * wi * wi, wi, 1.0}; }

ElongationConformation hookean_elongation_steady(double wi) {
  if (!(wi < 0.5)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  return {1.0 / (1.0 - 2.0 * wi), 1.0 / (1.0 + 2.0 * wi)};
}

double hookean_q2_ratio_shear(int dimension, double wi) {
  return 1.0 + 2.0 * wi * wi / dimension;
}

double variance_qxqy(double cxx, double cxy, double cyy) { return cxx * cyy + cxy * cxy; }

double variance_first_normal_difference(double cxx, double cxy, double cyy) {
  return 2.0 * (cxx * cxx + cyy * cyy - 2.0 * cxy * cxy);
}

FenePShear fene_p_shear_steady(int dimension, double b, double wi) {
  if (!(b > 0.0)) throw std::invalid_argument("FENE-P: b must be positive");
  // p(Z) = b Z^3 - (b + D) Z^2 - 2 Wi^2 is negative at Z = (b + D)/b and convex and increasing
  // beyond: Newton from above converges monotonically to the one root.
  const double d = dimension;
  // The root lies below max(2 (b + D)/b, (4 Wi^2/b)^(1/3)): start above both.
  double z = 2.0 * (b + d) / b + std::cbrt(4.0 * wi * wi / b);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double p = (b * z - (b + d)) * z * z - 2.0 * wi * wi;
    const double slope = (3.0 * b * z - 2.0 * (b + d)) * z;
    const double step = p / slope;
    z -= step;
    if (std::abs(step) <= 1e-15 * z) break;
  }
  FenePShear result;
  result.z = z;
  result.conformation = {1.0 / z + 2.0 * wi * wi / (z * z * z), wi / (z * z), 1.0 / z};
  result.eta_p = 1.0 / z;
  result.psi1 = 2.0 / (z * z);
  return result;
}

double fene_equilibrium_q2(int dimension, double b) { return dimension * b / (b + dimension + 2); }
double fene_p_equilibrium_q2(int dimension, double b) { return dimension * b / (b + dimension); }

namespace {

// int_0^R g(r) dr by the tanh-sinh rule (Takahasi and Mori, Publ. RIMS Kyoto Univ. 9, 721,
// 1974): with r = R / (1 + exp(-2u)), u = (pi/2) sinh t, the integrand g(r) dr/dt decays
// doubly exponentially in |t|, so the trapezoid rule in t converges exponentially even where g
// is not smooth at an end (as (1 - Q^2/b)^(b/3) at Q0). The step in t is halved, adding the new
// points only, until two estimates agree to `tolerance` relative; |t| <= 4, where the weight
// R (pi/2) cosh t / (2 cosh^2 u) has fallen below 1e-35 R.
template <class G>
double tanh_sinh(const G& g, double r_max, double tolerance) {
  const auto term = [&](double t) {
    const double u = 0.5 * M_PI * std::sinh(t);
    const double cosh_u = std::cosh(u);
    const double r = r_max / (1.0 + std::exp(-2.0 * u));
    return g(r) * r_max * 0.5 * M_PI * std::cosh(t) / (2.0 * cosh_u * cosh_u);
  };
  double h = 0.5;
  long steps = 8;  // |t| <= steps h = 4
  double sum = term(0.0);
  for (long k = 1; k <= steps; ++k) sum += term(k * h) + term(-k * h);
  double estimate = h * sum;
  for (int halving = 0; halving < 12; ++halving) {
    h *= 0.5;
    steps *= 2;
    for (long k = 1; k <= steps; k += 2) sum += term(k * h) + term(-k * h);
    const double refined = h * sum;
    if (std::abs(refined - estimate) <= tolerance * std::abs(refined)) return refined;
    estimate = refined;
  }
  throw std::runtime_error("tanh-sinh quadrature did not converge to " + std::to_string(tolerance));
}

}  // namespace

double equilibrium_q2(int dimension, const Spring& spring) {
  // Beyond Q = 40 the Hookean density Q^(D+1) exp(-Q^2/2) is below the smallest double.
  const double q_max = spring.finitely_extensible() ? std::sqrt(spring.b) : 40.0;
  const auto radial_moment = [&](int power) {
    return tanh_sinh(
        [&](double q) {
          const double q2 = q * q;
          if (spring.finitely_extensible() && q2 >= spring.b) return 0.0;  // Q0 itself (rounding)
          return std::pow(q, power) * std::exp(-spring.potential(q2));
        },
        q_max, 1e-13);
  };
  return radial_moment(dimension + 1) / radial_moment(dimension - 1);
}
double fene_zero_shear_viscosity(int dimension, double b) { return b / (b + dimension + 2); }

template Tensor<2> hookean_conformation<2>(const Tensor<2>&, double);
template Tensor<3> hookean_conformation<3>(const Tensor<3>&, double);
template Tensor<2> hookean_steady_conformation<2>(const Tensor<2>&);
template Tensor<3> hookean_steady_conformation<3>(const Tensor<3>&);

}  // namespace qflow::polymer::reference
