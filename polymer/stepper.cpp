#include "polymer/stepper.h"

#include <cmath>
#include <stdexcept>
#include <Eigen/Cholesky>
#include <unsupported/Eigen/MatrixFunctions>

namespace qflow::polymer {

const char* to_string(Integrator integrator) {
  switch (integrator) {
    case Integrator::euler_maruyama: return "euler";
    case Integrator::exact_linear: return "exact";
    case Integrator::semi_implicit: return "semi-implicit";
  }
  return "?";
}

Integrator default_integrator(SpringLaw law) {
  return law == SpringLaw::hookean ? Integrator::exact_linear : Integrator::semi_implicit;
}

namespace {

// The drift of (S1) for dumbbell i: kappa.Q - f(Q)/2, written into drift[a].
template <int D>
inline void dumbbell_drift(const Tensor<D>& kappa, double spring_factor, const double* q,
                           double* drift) {
  for (int a = 0; a < D; ++a) {
    double advection = 0.0;
    for (int b = 0; b < D; ++b) advection += kappa(a, b) * q[b];
    drift[a] = advection - 0.5 * spring_factor * q[a];
  }
}

template <int D>
inline double squared_length(const double* q) {
  double q2 = 0.0;
  for (int a = 0; a < D; ++a) q2 += q[a] * q[a];
  return q2;
}

}  // namespace

// ---- Euler–Maruyama --------------------------------------------------------------------------

template <int D>
EulerMaruyama<D>::EulerMaruyama(const Tensor<D>& kappa, Spring spring, double dt)
    : kappa_(kappa), spring_(spring), dt_(dt), sqrt_dt_(std::sqrt(dt)) {}

template <int D>
std::size_t EulerMaruyama<D>::advance(DumbbellBlock<D> block, const double* const* xi) const {
  return with_law(spring_.law, [&](auto law) { return advance_as<decltype(law)::value>(block, xi); });
}

// The loop with the law a constant: nothing of the other laws inside it. A finitely
// extensible dumbbell that the explicit step carried to |Q| >= Q0 is counted.
template <int D>
template <SpringLaw Law>
std::size_t EulerMaruyama<D>::advance_as(DumbbellBlock<D> block, const double* const* xi) const {
  std::size_t overstretched = 0;
  const double b = spring_.b;
#pragma omp simd reduction(+ : overstretched)
  for (std::size_t i = 0; i < block.count; ++i) {
    double q[D], drift[D];
    for (int a = 0; a < D; ++a) q[a] = block.q[a][i];
    const double factor = force_factor_of<Law>(squared_length<D>(q), b);
    dumbbell_drift<D>(kappa_, factor, q, drift);
    for (int a = 0; a < D; ++a) q[a] += drift[a] * dt_ + sqrt_dt_ * xi[a][i];
    for (int a = 0; a < D; ++a) block.q[a][i] = q[a];
    if constexpr (Law != SpringLaw::hookean) overstretched += squared_length<D>(q) >= b ? 1 : 0;
  }
  return overstretched;
}

// ---- Exact update of the linear (Hookean) SDE ------------------------------------------------

template <int D>
ExactLinear<D>::ExactLinear(const Tensor<D>& kappa, double dt) {
  const Tensor<D> drift_matrix = kappa - 0.5 * Tensor<D>::Identity();  // M
  // Van Loan: exp([[-M, I], [0, M^T]] dt) = [[F11, F12], [0, F22]], E = F22^T, Sigma = F22^T F12.
  Eigen::Matrix<double, 2 * D, 2 * D> van_loan = Eigen::Matrix<double, 2 * D, 2 * D>::Zero();
  van_loan.template topLeftCorner<D, D>() = -drift_matrix * dt;
  van_loan.template topRightCorner<D, D>() = Tensor<D>::Identity() * dt;
  van_loan.template bottomRightCorner<D, D>() = drift_matrix.transpose() * dt;
  const Eigen::Matrix<double, 2 * D, 2 * D> blocks = van_loan.exp();
  const Tensor<D> f12 = blocks.template topRightCorner<D, D>();
  const Tensor<D> f22 = blocks.template bottomRightCorner<D, D>();
  propagator_ = f22.transpose();
  covariance_ = f22.transpose() * f12;
  covariance_ = 0.5 * (covariance_ + covariance_.transpose()).eval();
  Eigen::LLT<Tensor<D>> llt(covariance_);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("exact dumbbell update: the noise covariance over one step is not "
                                "positive definite (time step too small or too large?)");
  }
  cholesky_ = llt.matrixL();
}

template <int D>
std::size_t ExactLinear<D>::advance(DumbbellBlock<D> block, const double* const* xi) const {
#pragma omp simd
  for (std::size_t i = 0; i < block.count; ++i) {
    double q[D], next[D];
    for (int a = 0; a < D; ++a) q[a] = block.q[a][i];
    for (int a = 0; a < D; ++a) {
      double value = 0.0;
      for (int b = 0; b < D; ++b) value += propagator_(a, b) * q[b];
      for (int b = 0; b <= a; ++b) value += cholesky_(a, b) * xi[b][i];
      next[a] = value;
    }
    for (int a = 0; a < D; ++a) block.q[a][i] = next[a];
  }
  return 0;
}

// ---- Semi-implicit predictor-corrector -------------------------------------------------------

template <int D>
SemiImplicit<D>::SemiImplicit(const Tensor<D>& kappa, Spring spring, double dt)
    : kappa_(kappa), spring_(spring), dt_(dt), sqrt_dt_(std::sqrt(dt)), sqrt_b_(std::sqrt(spring.b)) {}

namespace {

// The root x in [0, 1) of h(x) = x + c x / (1 - x^2) - g = 0 (c > 0, g >= 0): the corrector's
// length of a FENE spring, in x = |Q'| / sqrt(b) and g = |Gamma| / sqrt(b). h is increasing
// and convex on [0, 1), so Newton's method started above the root descends to it
// monotonically. This form is well conditioned where the equivalent cubic
// x^3 - g x^2 - (1 + c) x + g is not (near g = 1, where its terms cancel).
double finite_extension_root(double c, double g) {
  const auto h = [&](double x) { return x + c * x / ((1.0 - x) * (1.0 + x)) - g; };
  // An upper bound: x = g if g < 1, and x = 1 - c / (2 (g + 1)) for any g when c <= 4; halve
  // the distance to 1 until h >= 0 for the (unphysically) long steps beyond that.
  double x = std::min(g, 1.0 - c / (2.0 * (g + 1.0)));
  while (h(x) < 0.0) x = 0.5 * (1.0 + x);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double w = 1.0 / ((1.0 - x) * (1.0 + x));
    const double residual = x + c * x * w - g;
    if (residual <= 0.0) break;  // reached the root (to rounding)
    const double slope = 1.0 + c * (1.0 + x * x) * w * w;
    const double next = x - residual / slope;
    if (!(next < x)) break;  // no further descent in floating point
    x = std::max(next, 0.0);
  }
  return x;
}

}  // namespace

// The corrector's implicit spring term: Q' is parallel to Gamma and its length L solves
// L (1 + c factor(L^2)) = |Gamma| with c = dt/4, for each law.
template <int D>
template <SpringLaw Law>
double SemiImplicit<D>::corrected_length_as(double gamma_length) const {
  const double c = 0.25 * dt_;
  if constexpr (Law == SpringLaw::hookean) {
    return gamma_length / (1.0 + c);  // L (1 + c) = |Gamma|
  } else if constexpr (Law == SpringLaw::fene) {
    return sqrt_b_ * finite_extension_root(c, gamma_length / sqrt_b_);
  } else {
    // Cohen, in x = L / sqrt(b), g = |Gamma| / sqrt(b): x + c x (3 - x^2) / (3 (1 - x^2)) = g,
    // and since (3 - x^2) / (1 - x^2) = 1 + 2 / (1 - x^2),
    //   (1 + c/3) x + (2c/3) x / (1 - x^2) = g,
    // i.e. the cubic (3 + c) x^3 - 3 g x^2 - 3 (1 + c) x + 3 g = 0, whose one root in [0, 1) is
    // FENE's with c -> 2c / (3 + c) and g -> 3g / (3 + c).
    const double g = gamma_length / sqrt_b_;
    return sqrt_b_ * finite_extension_root(2.0 * c / (3.0 + c), 3.0 * g / (3.0 + c));
  }
}

template <int D>
double SemiImplicit<D>::corrected_length(double gamma_length) const {
  return with_law(spring_.law, [&](auto law) { return corrected_length_as<decltype(law)::value>(gamma_length); });
}

template <int D>
std::size_t SemiImplicit<D>::advance(DumbbellBlock<D> block, const double* const* xi) const {
  return with_law(spring_.law, [&](auto law) { return advance_as<decltype(law)::value>(block, xi); });
}

// The loop with the law a constant (as Euler–Maruyama's). The corrector keeps |Q'| < Q0; a
// finitely extensible dumbbell found at |Q'| >= Q0 (rounding) is counted all the same.
template <int D>
template <SpringLaw Law>
std::size_t SemiImplicit<D>::advance_as(DumbbellBlock<D> block, const double* const* xi) const {
  std::size_t overstretched = 0;
  const double b = spring_.b;
  for (std::size_t i = 0; i < block.count; ++i) {
    double q[D], drift[D], predicted[D], gamma[D], dw[D];
    for (int a = 0; a < D; ++a) {
      q[a] = block.q[a][i];
      dw[a] = sqrt_dt_ * xi[a][i];
    }
    const double factor = force_factor_of<Law>(squared_length<D>(q), b);
    dumbbell_drift<D>(kappa_, factor, q, drift);
    for (int a = 0; a < D; ++a) predicted[a] = q[a] + drift[a] * dt_ + dw[a];
    for (int a = 0; a < D; ++a) {
      double advection = 0.0;
      for (int c = 0; c < D; ++c) advection += kappa_(a, c) * (q[c] + predicted[c]);
      gamma[a] = q[a] + 0.5 * dt_ * advection - 0.25 * dt_ * factor * q[a] + dw[a];
    }
    const double gamma_length = std::sqrt(squared_length<D>(gamma));
    const double scale = gamma_length > 0.0 ? corrected_length_as<Law>(gamma_length) / gamma_length : 0.0;
    for (int a = 0; a < D; ++a) block.q[a][i] = scale * gamma[a];
    if constexpr (Law != SpringLaw::hookean) {
      double q2 = 0.0;
      for (int a = 0; a < D; ++a) q2 += block.q[a][i] * block.q[a][i];
      overstretched += q2 >= b ? 1 : 0;
    }
  }
  return overstretched;
}

template <int D>
Stepper<D> make_stepper(Integrator integrator, const Tensor<D>& kappa, Spring spring, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("dumbbell time step must be positive and finite, got " +
                                std::to_string(dt));
  }
  switch (integrator) {
    case Integrator::euler_maruyama: return EulerMaruyama<D>(kappa, spring, dt);
    case Integrator::semi_implicit: return SemiImplicit<D>(kappa, spring, dt);
    case Integrator::exact_linear:
      if (spring.finitely_extensible()) {
        throw std::invalid_argument(std::string("the exact update needs a linear SDE: it takes Hookean springs "
                                                "only (use \"semi-implicit\" or \"euler\" for ") +
                                    display_name(spring.law) + ")");
      }
      return ExactLinear<D>(kappa, dt);
  }
  throw std::invalid_argument("unknown integrator");
}

template class EulerMaruyama<2>;
template class EulerMaruyama<3>;
template class ExactLinear<2>;
template class ExactLinear<3>;
template class SemiImplicit<2>;
template class SemiImplicit<3>;
template Stepper<2> make_stepper<2>(Integrator, const Tensor<2>&, Spring, double);
template Stepper<3> make_stepper<3>(Integrator, const Tensor<3>&, Spring, double);

}  // namespace qflow::polymer
