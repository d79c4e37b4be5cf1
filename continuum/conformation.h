#pragma once
// The deterministic continuum solver of start-up Couette flow (couette.h): the momentum
// equation (C1) coupled to the conformation tensor A = <QQ> (in kT/H) of each cell,
//     dA/dt = kappa.A + A.kappa^T - (Z A - I),      kappa_xy = Wi du/dy,            (C2)
// Z = 1 for Oldroyd-B (Hookean dumbbells, exact for the mean) and the Peterlin closure
// Z = 1/(1 - tr A / b) for FENE-P (Bird et al. vol. 2, Eq. 13.5-56; MODEL.md section 6); the
// extra stress is tau = (1 - beta)/Wi (Z A - I). In 3D A_zz is carried too (it enters tr A).
// (C2) follows from the dumbbell SDE of stepper.h, (S1): d<QQ>/dt = kappa A + A kappa^T
// - <Q f(Q)> + I, closed by <Q f(Q)> = Z A.
//
// Time integration: the method of lines on the staggered grid of couette.h, integrated by
// SUNDIALS ARKODE (ARKStep, a diagonally implicit Runge-Kutta method of the chosen order with
// its embedded error estimate: adaptive steps under rtol/atol, or fixed steps for order
// studies), Newton iterations on a band Jacobian (difference quotients). The unknowns are
// interleaved cell by cell, [A of cell j, u of node j + 1], so the half-bandwidth is C + 1
// with C conformation components.
#include <cstddef>
#include <memory>
#include <vector>

#include "continuum/couette.h"
#include "polymer/spring.h"

namespace qflow::continuum {

// The closures of (C2) that the continuum solvers have: Oldroyd-B for Hookean springs, FENE-P
// for FENE ones. Throws std::invalid_argument for a spring law without one (Cohen's).
void check_closure(const polymer::Spring& spring);

struct ConformationOptions {
  int dimension = 2;                 // 2 or 3 (A_zz carried in 3D)
  polymer::Spring spring;            // Hookean: Oldroyd-B; FENE: the FENE-P closure with its b (check_closure)
  int order = 3;                     // order of ARKStep's DIRK method (2..5)
  double relative_tolerance = 1e-8;  // adaptive steps
  double absolute_tolerance = 1e-10;
  double fixed_step = 0.0;           // > 0: fixed steps of this size instead (no error control)
};

class ConformationCouette {
 public:
  ConformationCouette(const CouetteParameters& p, const ConformationOptions& options);
  ~ConformationCouette();
  ConformationCouette(const ConformationCouette&) = delete;
  ConformationCouette& operator=(const ConformationCouette&) = delete;

  // Integrates to time t (>= time()); throws std::runtime_error if ARKODE fails.
  void advance_to(double t);
  double time() const;

  std::vector<double> velocity() const;             // J + 1 nodes, walls included
  std::vector<double> shear_stress() const;         // polymer tau_xy per cell, eta_0 U/h
  std::vector<double> first_normal_stress() const;  // polymer tau_xx - tau_yy per cell
  double mid_gap_velocity() const;
  double wall_shear_stress() const;                 // total, at y = 0
  double max_trace_fraction() const;                // max over cells of tr A / b (0 for Hookean)
  long internal_steps() const;                      // ARKODE steps taken so far (since the last restart)

  // The unknowns (conformations and interior velocities, interleaved as above), and a
  // restart from them at time t: a fresh ARKStep, as at t = 0, whose step size and error
  // history start anew. What follows a restart depends only on (unknowns, t), so a run that
  // restarts at its checkpoint times continues, after a restore, bit for bit as it would have.
  std::vector<double> unknowns() const;
  void restart(const std::vector<double>& unknowns, double t);

  struct State;  // the integrator (arkode.h) and the right-hand side's data

 private:
  std::unique_ptr<State> state_;
};

}  // namespace qflow::continuum
