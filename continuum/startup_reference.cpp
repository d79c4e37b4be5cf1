#include "continuum/startup_reference.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

namespace qflow::continuum {

namespace {

using Complex = std::complex<double>;

// sinh(k y) / sinh(k) for Re k > 0, written with decaying exponentials so it cannot overflow.
Complex sinh_ratio(Complex k, double y) {
  return std::exp(k * (y - 1.0)) * (1.0 - std::exp(-2.0 * k * y)) / (1.0 - std::exp(-2.0 * k));
}

// cosh(k y) / sinh(k), likewise.
Complex cosh_ratio(Complex k, double y) {
  return std::exp(k * (y - 1.0)) * (1.0 + std::exp(-2.0 * k * y)) / (1.0 - std::exp(-2.0 * k));
}

}  // namespace

StartupCouetteReference::StartupCouetteReference(double beta, double elasticity, int terms)
    : beta_(beta), elasticity_(elasticity), terms_(terms) {
  if (!(beta > 0.0 && beta <= 1.0)) throw std::invalid_argument("start-up reference: beta must be in (0, 1]");
  if (!(elasticity > 0.0)) throw std::invalid_argument("start-up reference: E = Wi/Re must be positive");
  if (terms < 4 || terms > 24) throw std::invalid_argument("start-up reference: Euler terms M must be 4..24");
}

template <class F>
double StartupCouetteReference::invert(F transform, double t) const {
  if (t <= 0.0) return 0.0;  // causal: the wall starts at t = 0+
  const int m = terms_;
  // Euler weights xi_k (Abate and Whitt 2006).
  std::vector<double> xi(2 * m + 1, 1.0);
  xi[0] = 0.5;
  xi[2 * m] = std::ldexp(1.0, -m);
  double binomial = 1.0;  // binom(M, k)
  for (int k = 1; k < m; ++k) {
    binomial *= static_cast<double>(m - k + 1) / static_cast<double>(k);
    xi[2 * m - k] = xi[2 * m - k + 1] + std::ldexp(binomial, -m);
  }
  const double shift = static_cast<double>(m) * std::log(10.0) / 3.0;
  double sum = 0.0;
  for (int k = 0; k <= 2 * m; ++k) {
    const Complex s = Complex(shift, M_PI * k) / t;
    const double sign = (k % 2 == 0) ? 1.0 : -1.0;
    sum += sign * xi[k] * transform(s).real();
  }
  return std::pow(10.0, m / 3.0) / t * sum;
}

double StartupCouetteReference::velocity(double y, double t) const {
  return invert(
      [&](Complex s) {
        const Complex eta = beta_ + (1.0 - beta_) / (1.0 + s);  // eta(s)
        const Complex k = std::sqrt(s / (elasticity_ * eta));
        return sinh_ratio(k, y) / s;
      },
      t);
}

double StartupCouetteReference::shear_stress(double y, double t) const {
  return invert(
      [&](Complex s) {
        const Complex eta = beta_ + (1.0 - beta_) / (1.0 + s);
        const Complex k = std::sqrt(s / (elasticity_ * eta));
        return eta * k * cosh_ratio(k, y) / s;
      },
      t);
}

std::pair<double, double> StartupCouetteReference::mid_gap_peak(double t_end, int samples) const {
  double best_t = t_end, best_u = velocity(0.5, t_end);
  int best_index = samples;
  std::vector<double> u(samples + 1);
  for (int n = 1; n <= samples; ++n) u[n] = velocity(0.5, t_end * n / samples);
  for (int n = 2; n < samples; ++n) {
    if (u[n] >= u[n - 1] && u[n] >= u[n + 1]) {  // the first local maximum
      best_index = n;
      break;
    }
  }
  if (best_index == samples) return {best_t, best_u};  // monotone: the peak is at t_end
  double lo = t_end * (best_index - 1) / samples, hi = t_end * (best_index + 1) / samples;
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = hi - golden * (hi - lo), b = lo + golden * (hi - lo);
  double fa = velocity(0.5, a), fb = velocity(0.5, b);
  for (int iteration = 0; iteration < 60 && hi - lo > 1e-10; ++iteration) {
    if (fa > fb) {
      hi = b; b = a; fb = fa;
      a = hi - golden * (hi - lo); fa = velocity(0.5, a);
    } else {
      lo = a; a = b; fa = fb;
      b = lo + golden * (hi - lo); fb = velocity(0.5, b);
    }
  }
  best_t = 0.5 * (lo + hi);
  return {best_t, velocity(0.5, best_t)};
}

}  // namespace qflow::continuum
