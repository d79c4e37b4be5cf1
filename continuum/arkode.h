#pragma once
// The one ARKODE start-up of the conformation solvers (conformation.h, homogeneous.h): the
// unknowns y in a serial vector and ARKStep on the fully implicit dy/dt = f(t, y), a DIRK
// method of the given order with its embedded error estimate under scalar tolerances (or fixed
// steps without error control), Newton iterations on a band Jacobian by difference quotients,
// a generous step budget, and, for a right-hand side linear in y (Oldroyd-B), one Newton
// iteration with a constant Jacobian, which is then exact. advance_to stops ARKODE at t (the
// unknowns there are a step's, not an interpolant's); restart starts a fresh ARKStep whose
// step size and error history begin anew, so what follows a restart depends only on
// (unknowns, t).
#include <cstddef>
#include <memory>
#include <vector>

#include "continuum/sundials.h"

namespace qflow::continuum {

struct ImplicitSettings {
  ARKRhsFn rhs;                  // f(t, y); it receives user_data
  void* user_data;
  sunindextype half_bandwidth;   // of the Jacobian, above and below the diagonal
  int order;                     // of the DIRK method
  double relative_tolerance, absolute_tolerance;
  bool linear;                   // f linear in y
  double fixed_step = 0.0;       // > 0: fixed steps of this size instead of error control
};

class ImplicitIntegrator {
 public:
  // `unknowns` values, to be set through data() before start().
  ImplicitIntegrator(std::size_t unknowns, const ImplicitSettings& settings);
  ImplicitIntegrator(const ImplicitIntegrator&) = delete;
  ImplicitIntegrator& operator=(const ImplicitIntegrator&) = delete;

  double* data() { return y_.data(); }
  const double* data() const { return y_.data(); }
  std::size_t size() const { return static_cast<std::size_t>(y_.size()); }

  // A fresh ARKStep on the current unknowns from time t0.
  void start(double t0);
  // Integrates to time t (>= time()); throws std::runtime_error if ARKODE fails.
  void advance_to(double t);
  double time() const { return time_; }

  std::vector<double> unknowns() const { return std::vector<double>(data(), data() + size()); }
  void restart(const std::vector<double>& unknowns, double t);
  long internal_steps() const;  // ARKODE steps since the last start

 private:
  ImplicitSettings settings_;
  sundials::Context context_;
  sundials::Vector y_;
  std::unique_ptr<sundials::BandSolver> band_;
  std::unique_ptr<sundials::ImplicitStepper> stepper_;
  double time_ = 0.0;
};

}  // namespace qflow::continuum
