#pragma once
// The deterministic conformation-tensor solver in an imposed homogeneous flow: one cell of
// the continuum solver (conformation.h), for any constant velocity gradient kappa =
// (grad v)^T, as the cross-check of the `ensemble` method:
//     dA/dt = kappa.A + A.kappa^T - (Z A - I),                                       (C2)
// Z = 1 for Oldroyd-B (exact for the mean of Hookean dumbbells) and the Peterlin closure
// Z = 1/(1 - tr A / b) for FENE-P (MODEL.md section 6). A = <QQ> in kT/H, time in lambda_H;
// the extra stress is n kT (Z A - I). Start: the equilibrium of the model, A = I (Hookean) or
// A = I b/(b + D) (FENE-P).
//
// Time integration: SUNDIALS ARKODE (ARKStep, DIRK of order 3 with its embedded error
// estimate, Newton on the dense Jacobian of the D^2 unknowns by difference quotients).
#include <memory>
#include <vector>

#include "polymer/spring.h"
#include "polymer/tensor.h"

namespace qflow::continuum {

struct HomogeneousOptions {
  int dimension = 2;          // 2 or 3
  polymer::Spring spring;     // Hookean: Oldroyd-B; FENE: the FENE-P closure with its b (check_closure)
  double relative_tolerance = 1e-9;
  double absolute_tolerance = 1e-11;
};

class HomogeneousConformation {
 public:
  // kappa: the velocity gradient transposed, embedded in 3 x 3 (entries beyond D ignored).
  HomogeneousConformation(const Eigen::Matrix3d& kappa, const HomogeneousOptions& options);
  ~HomogeneousConformation();
  HomogeneousConformation(const HomogeneousConformation&) = delete;
  HomogeneousConformation& operator=(const HomogeneousConformation&) = delete;

  // Integrates to time t (>= time()); throws std::runtime_error if ARKODE fails (for FENE-P,
  // when tr A reaches b).
  void advance_to(double t);
  double time() const;

  Eigen::Matrix3d conformation() const;  // A, embedded in 3 x 3
  Eigen::Matrix3d kramers() const;       // Z A, the closure of <Q f(Q)>
  long internal_steps() const;           // ARKODE steps since the start or the last restart

  // The unknowns (A, D x D column major) and a restart from them at time t: a fresh ARKStep
  // whose step size and error history start anew, so what follows depends only on
  // (unknowns, t). A run that restarts at its checkpoint times continues, after a restore,
  // bit for bit as it would have.
  std::vector<double> unknowns() const;
  void restart(const std::vector<double>& unknowns, double t);

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace qflow::continuum
