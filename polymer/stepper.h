#pragma once
// Time steppers of the dumbbell SDE (MODEL.md section 2) in dumbbell units (length sqrt(kT/H),
// time lambda_H = zeta / 4H):
//     dQ = [kappa . Q - f(Q) / 2] dt + dW,                                   (S1)
// with kappa = (grad v)^T constant over a step, f the spring law of spring.h and dW a vector of
// independent Wiener increments (variance dt per component). Each stepper advances a block of
// dumbbells stored as structure of arrays, q[a][i] = component a of dumbbell i, given standard
// normals xi[a][i] (from noise.h); it returns how many dumbbells ended the step at or beyond
// the limit |Q|^2 >= b of a finitely extensible spring (always 0 for steppers that cannot get
// there).
//
// Weak orders (bias of a moment after a fixed time, as dt -> 0), measured in test_stepper.cpp:
//   euler_maruyama   order 1 (Hookean equilibrium: <Qx^2> = 1 / (1 - dt/4), exactly).
//   exact_linear     Hookean springs only: the exact transition law of the linear SDE
//                    (matrix exponential and noise covariance), no time-step bias at all.
//   semi_implicit    Ottinger's predictor-corrector with an implicit spring force in the
//                    corrector (Stochastic Processes in Polymeric Fluids, 1996, Sec. 4.3.2):
//                    |Q| < Q0 by construction; weak order 2 in the drift, measured order in
//                    test_stepper.cpp.
#include <array>
#include <cstddef>
#include <string>
#include <variant>
#include <vector>

#include "polymer/spring.h"
#include "polymer/tensor.h"

namespace qflow::polymer {

enum class Integrator { euler_maruyama, exact_linear, semi_implicit };

const char* to_string(Integrator integrator);

// The integrator a scene gets when it does not name one: exact for Hookean springs (no bias),
// semi-implicit for the finitely extensible laws (never over-stretches).
Integrator default_integrator(SpringLaw law);

// Structure-of-arrays view of a block of dumbbells.
template <int D>
struct DumbbellBlock {
  double* q[D];
  std::size_t count;
};

// One thread's standard normals for a block of up to `size` dumbbells: D rows, and the row
// pointers the steppers and noise::standard_normals take (rows.data()). Not copyable: the
// pointers point into its own rows.
template <int D>
struct NoiseRows {
  explicit NoiseRows(std::size_t size) {
    for (int a = 0; a < D; ++a) {
      values[a].resize(size);
      rows[a] = values[a].data();
    }
  }
  NoiseRows(const NoiseRows&) = delete;
  NoiseRows& operator=(const NoiseRows&) = delete;
  std::array<std::vector<double>, D> values;
  std::array<double*, D> rows;
};

// Explicit Euler–Maruyama step of (S1): Q += [kappa.Q - f(Q)/2] dt + sqrt(dt) xi.
template <int D>
class EulerMaruyama {
 public:
  EulerMaruyama(const Tensor<D>& kappa, Spring spring, double dt);
  std::size_t advance(DumbbellBlock<D> block, const double* const* xi) const;

 private:
  template <SpringLaw Law>
  std::size_t advance_as(DumbbellBlock<D> block, const double* const* xi) const;

  Tensor<D> kappa_;
  Spring spring_;
  double dt_, sqrt_dt_;
};

// Exact update of the linear SDE (S1) with Hookean springs: Q <- E Q + L xi with
// E = exp(M dt), M = kappa - I/2, and L L^T = Sigma = int_0^dt exp(M s) exp(M s)^T ds
// (Van Loan 1978, "Computing integrals involving the matrix exponential").
template <int D>
class ExactLinear {
 public:
  ExactLinear(const Tensor<D>& kappa, double dt);
  std::size_t advance(DumbbellBlock<D> block, const double* const* xi) const;

  const Tensor<D>& propagator() const { return propagator_; }
  const Tensor<D>& noise_covariance() const { return covariance_; }

 private:
  Tensor<D> propagator_;  // E
  Tensor<D> covariance_;  // Sigma
  Tensor<D> cholesky_;    // L, lower triangular
};

// Semi-implicit predictor-corrector (Ottinger 1996, Sec. 4.3.2; Somasi et al., J. Non-Newt.
// Fluid Mech. 108, 227, 2002):
//   predictor  Q* = Q + [kappa.Q - f(Q)/2] dt + dW
//   corrector  Q' + f(Q') dt/4 = Q + kappa.(Q + Q*) dt/2 - f(Q) dt/4 + dW =: Gamma
// Q' is parallel to Gamma; for FENE its length x sqrt(b) solves
//   x (1 + (dt/4) / (1 - x^2)) = g,  g = |Gamma| / sqrt(b)
// (equivalently Ottinger's cubic x^3 - g x^2 - (1 + dt/4) x + g = 0), whose one root in
// [0, 1) is found by Newton's method descending monotonically from an upper bound; for
// Cohen's law x (1 + (dt/4) (3 - x^2) / (3 (1 - x^2))) = g, a cubic of the same kind
// (stepper.cpp, corrected_length_as).
template <int D>
class SemiImplicit {
 public:
  SemiImplicit(const Tensor<D>& kappa, Spring spring, double dt);
  std::size_t advance(DumbbellBlock<D> block, const double* const* xi) const;

  // |Q'| from |Gamma|: the implicit spring solve of the corrector.
  double corrected_length(double gamma_length) const;

 private:
  template <SpringLaw Law>
  std::size_t advance_as(DumbbellBlock<D> block, const double* const* xi) const;
  template <SpringLaw Law>
  double corrected_length_as(double gamma_length) const;

  Tensor<D> kappa_;
  Spring spring_;
  double dt_, sqrt_dt_, sqrt_b_;
};

template <int D>
using Stepper = std::variant<EulerMaruyama<D>, ExactLinear<D>, SemiImplicit<D>>;

// Builds the stepper for an integrator; throws std::invalid_argument for exact_linear with a
// finitely extensible spring (its SDE is not linear).
template <int D>
Stepper<D> make_stepper(Integrator integrator, const Tensor<D>& kappa, Spring spring, double dt);

}  // namespace qflow::polymer
