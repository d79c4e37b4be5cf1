#include "continuum/arkode.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace qflow::continuum {

ImplicitIntegrator::ImplicitIntegrator(std::size_t unknowns, const ImplicitSettings& settings)
    : settings_(settings), y_(static_cast<sunindextype>(unknowns), context_) {}

void ImplicitIntegrator::start(double t0) {
  stepper_.reset();  // the old integrator first: it refers to the band solver
  band_.reset();
  stepper_ = std::make_unique<sundials::ImplicitStepper>(settings_.rhs, t0, y_, context_);
  band_ = std::make_unique<sundials::BandSolver>(y_, settings_.half_bandwidth, settings_.half_bandwidth, context_);
  void* mem = stepper_->memory();
  using sundials::check;
  check(ARKStepSetUserData(mem, settings_.user_data), "ARKStepSetUserData");
  check(ARKStepSetLinearSolver(mem, band_->solver(), band_->matrix()), "ARKStepSetLinearSolver");
  check(ARKStepSetOrder(mem, settings_.order), "ARKStepSetOrder");
  check(ARKStepSStolerances(mem, settings_.relative_tolerance, settings_.absolute_tolerance), "ARKStepSStolerances");
  check(ARKStepSetMaxNumSteps(mem, 1000000), "ARKStepSetMaxNumSteps");
  if (settings_.linear) check(ARKStepSetLinear(mem, 0), "ARKStepSetLinear");
  if (settings_.fixed_step > 0.0) check(ARKStepSetFixedStep(mem, settings_.fixed_step), "ARKStepSetFixedStep");
  time_ = t0;
}

void ImplicitIntegrator::advance_to(double t) {
  if (t < time_) throw std::invalid_argument("continuum solver: cannot integrate backwards in time");
  if (t == time_) return;
  void* mem = stepper_->memory();
  sunrealtype reached = time_;
  sundials::check(ARKStepSetStopTime(mem, t), "ARKStepSetStopTime");
  sundials::check(ARKStepEvolve(mem, t, y_, &reached, ARK_NORMAL), "ARKStepEvolve");
  time_ = t;
}

void ImplicitIntegrator::restart(const std::vector<double>& unknowns, double t) {
  if (unknowns.size() != size())
    throw std::invalid_argument("continuum solver: a restart needs " + std::to_string(size()) + " unknowns, got " +
                                std::to_string(unknowns.size()));
  std::copy(unknowns.begin(), unknowns.end(), data());
  start(t);
}

long ImplicitIntegrator::internal_steps() const {
  long steps = 0;
  sundials::check(ARKStepGetNumSteps(stepper_->memory(), &steps), "ARKStepGetNumSteps");
  return steps;
}

}  // namespace qflow::continuum
