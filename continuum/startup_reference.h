#pragma once
// The exact start-up of planar Couette flow of an Oldroyd-B fluid (couette.h, reduced units),
// from its Laplace transform. With tau_xy' = (1 - beta) du/dy - tau_xy (Oldroyd-B, A_yy = 1)
// and (C1), u(y, 0) = 0, tau(y, 0) = 0, u(0, t) = 0, u(1, t) = 1 for t > 0, the transforms are
//     s u^ = E eta(s) d2u^/dy2,   eta(s) = beta + (1 - beta)/(1 + s),
//     u^(y, s) = sinh(k y) / (s sinh k),            k = sqrt(s / (E eta(s))),
//     sigma^(y, s) = eta(s) du^/dy = eta(s) k cosh(k y) / (s sinh k),
// sigma = beta du/dy + tau_xy the total shear stress. u and sigma are the inverse transforms
// on a Bromwich line to the right of every pole (all poles of u^ but s = 0 have Re s < 0):
// the causal solution, zero for t <= 0, with no steady state subtracted (the eigenfunction
// series of the subtracted form can break causality for this fluid: Christov, arXiv
// 1305.5999). The inversion is the Fourier-series method with Euler summation (Abate and
// Whitt, "A unified framework for numerically inverting Laplace transforms", INFORMS J.
// Computing 18, 408, 2006, the "Euler" algorithm):
//     f(t) ~ (10^(M/3) / t) sum_{k=0}^{2M} eta_k Re F(beta_k / t),
//     beta_k = M ln(10)/3 + i pi k,  eta_k = (-1)^k xi_k,
//     xi_0 = 1/2, xi_k = 1 (1 <= k <= M), xi_2M = 2^-M,
//     xi_{2M-k} = xi_{2M-k+1} + 2^-M binom(M, k) (0 < k < M),
// about 0.6 M significant digits; M = 18 here (double precision limits M to about 20).
#include <utility>

namespace qflow::continuum {

class StartupCouetteReference {
 public:
  StartupCouetteReference(double beta, double elasticity, int terms = 18);

  // u(y, t)/U, y in [0, 1], t in lambda; 0 for t <= 0.
  double velocity(double y, double t) const;
  // The total shear stress beta du/dy + tau_xy at height y, in eta_0 U/h (at y = 0: the
  // stress on the still wall); 0 for t <= 0.
  double shear_stress(double y, double t) const;

  // The first maximum of u(1/2, t) over (0, t_end], located on a grid of `samples` points and
  // refined by golden-section search: (time, value).
  std::pair<double, double> mid_gap_peak(double t_end, int samples = 400) const;

 private:
  template <class F>
  double invert(F transform, double t) const;

  double beta_, elasticity_;
  int terms_;
};

}  // namespace qflow::continuum
