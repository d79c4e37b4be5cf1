#pragma once
// Analytic references for dumbbells in homogeneous flow (MODEL.md section 6; Bird, Curtiss,
// Armstrong and Hassager, Dynamics of Polymeric Liquids vol. 2, 2nd ed., chapters 11 and 13).
// Conformations A = <QQ> are in units of kT/H, times in lambda_H, kappa = (grad v)^T in
// 1/lambda_H. Stresses are the polymer extra stress (tension positive) in units of n kT:
// tau = <Q f(Q)> - I; MODEL.md's pressure tensor tau^p is its negative.
#include <optional>

#include "polymer/spring.h"
#include "polymer/tensor.h"

namespace qflow::polymer::reference {

// Hookean (Oldroyd-B) conformation at time t after start-up from equilibrium A(0) = I in the
// constant velocity gradient kappa: dA/dt = kappa A + A kappa^T - (A - I), solved exactly,
// A(t) = E A(0) E^T + Sigma(t) with the propagator and covariance of the exact update.
template <int D>
Tensor<D> hookean_conformation(const Tensor<D>& kappa, double t);

// Steady Hookean conformation: kappa A + A kappa^T - A + I = 0 (a Lyapunov equation). Exists
// only while every eigenvalue of kappa - I/2 has a negative real part; returns NaNs otherwise
// (e.g. planar elongation at lambda eps >= 1/2).
template <int D>
Tensor<D> hookean_steady_conformation(const Tensor<D>& kappa);

// Either of the above for D = 2 or 3 with kappa and the result embedded in 3 x 3 matrices
// (entries beyond D zero): the start-up at time t, or the steady state when t is empty.
Eigen::Matrix3d hookean_conformation(int dimension, const Eigen::Matrix3d& kappa, std::optional<double> t);

// Closed forms for simple shear v_x = Wi y (MODEL.md section 6), used to check the above.
struct ShearConformation {
  double xx, xy, yy;
};
ShearConformation hookean_shear_startup(double wi, double t);  // A_xy = Wi (1 - e^-t), ...
ShearConformation hookean_shear_steady(double wi);              // A_xx = 1 + 2 Wi^2, ...

// Planar elongation v = (eps x, -eps y): A_xx = 1/(1 - 2 Wi), A_yy = 1/(1 + 2 Wi), Wi < 1/2.
struct ElongationConformation {
  double xx, yy;
};
ElongationConformation hookean_elongation_steady(double wi);

// <Q^2>/<Q^2>_eq in steady shear: 1 + Wi^2 in 2D, 1 + 2 Wi^2 / 3 in 3D (Eq. 69).
double hookean_q2_ratio_shear(int dimension, double wi);

// Variance of the single-dumbbell stress estimators for Gaussian Q with covariance C
// (Isserlis): Var(Qx Qy) = Cxx Cyy + Cxy^2, Var(Qx^2 - Qy^2) = 2 (Cxx^2 + Cyy^2 - 2 Cxy^2).
double variance_qxqy(double cxx, double cxy, double cyy);
double variance_first_normal_difference(double cxx, double cxy, double cyy);

// FENE-P (Peterlin closure) in steady shear at extensibility b: Z solves
// b Z^3 - (b + D) Z^2 - 2 Wi^2 = 0; A_yy = 1/Z, A_xy = Wi/Z^2, A_xx = 1/Z + 2 Wi^2/Z^3.
struct FenePShear {
  double z;
  ShearConformation conformation;
  double eta_p;  // tau_xy / Wi = 1/Z, in n kT lambda_H
  double psi1;   // (tau_xx - tau_yy) / Wi^2 = 2 / Z^2, in n kT lambda_H^2
};
FenePShear fene_p_shear_steady(int dimension, double b, double wi);

// Equilibrium <Q^2> of FENE dumbbells (exact: D b / (b + D + 2)) and of FENE-P (D b / (b + D)).
double fene_equilibrium_q2(int dimension, double b);
double fene_p_equilibrium_q2(int dimension, double b);

// Equilibrium <Q^2> of dumbbells of any spring law, in kT/H: the ratio of the radial moments of
// the density exp(-V/kT) over Q in [0, Q0) (Hookean: [0, infinity)),
//   <Q^2> = int Q^(D+1) exp(-V/kT) dQ / int Q^(D-1) exp(-V/kT) dQ,
// each by tanh-sinh quadrature to 1e-13 relative. Cohen's law has no closed form; the closed
// forms D (Hookean) and fene_equilibrium_q2 check the quadrature (test_references.cpp).
double equilibrium_q2(int dimension, const Spring& spring);

// Zero-shear-rate polymer viscosity of exact FENE dumbbells, b / (b + D + 2) in n kT lambda_H
// (Bird et al. vol. 2, Eq. 13.5-49 for D = 3).
double fene_zero_shear_viscosity(int dimension, double b);

}  // namespace qflow::polymer::reference
