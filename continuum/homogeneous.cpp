#include "continuum/homogeneous.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "continuum/sundials.h"

namespace qflow::continuum {

struct HomogeneousConformation::State {
  HomogeneousOptions options;
  Eigen::Matrix3d kappa = Eigen::Matrix3d::Zero();
  int d;
  sundials::Context context;
  sundials::Vector y;  // A, D x D, column major
  std::unique_ptr<sundials::BandSolver> dense;  // a band of full width
  std::unique_ptr<sundials::ImplicitStepper> stepper;

  State(const Eigen::Matrix3d& k, const HomogeneousOptions& o)
      : options(o), d(o.dimension), y(static_cast<sunindextype>(o.dimension * o.dimension), context) {
    kappa.topLeftCorner(d, d) = k.topLeftCorner(d, d);
  }

  Eigen::Map<const Eigen::MatrixXd> matrix(const double* data) const { return {data, d, d}; }

  // The closure Z of (C2).
  double closure(const Eigen::MatrixXd& a) const {
    return options.spring.law == polymer::SpringLaw::hookean ? 1.0
                                                             : polymer::fene_p_closure(a.trace(), options.spring.b);
  }

  // The right-hand side of (C2).
  void conformation_rate(const double* state, double* derivative) const {
    const Eigen::MatrixXd a = matrix(state);
    const Eigen::MatrixXd k = kappa.topLeftCorner(d, d);
    Eigen::Map<Eigen::MatrixXd> rate(derivative, d, d);
    rate = k * a + a * k.transpose() - (closure(a) * a - Eigen::MatrixXd::Identity(d, d));
  }
};

namespace {

int arkode_conformation_rate(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  const auto* state = static_cast<const HomogeneousConformation::State*>(data);
  const double* a = N_VGetArrayPointer(y);
  // FENE-P beyond tr A = b has no meaning: recoverable, ARKODE retries a smaller step.
  if (state->options.spring.law == polymer::SpringLaw::fene && state->matrix(a).trace() >= state->options.spring.b)
    return 1;
  state->conformation_rate(a, N_VGetArrayPointer(ydot));
  for (sunindextype k = 0; k < N_VGetLength(ydot); ++k)
    if (!std::isfinite(N_VGetArrayPointer(ydot)[k])) return 1;
  return 0;
}

}  // namespace

HomogeneousConformation::HomogeneousConformation(const Eigen::Matrix3d& kappa, const HomogeneousOptions& options) {
  if (options.dimension != 2 && options.dimension != 3)
    throw std::invalid_argument("continuum solver: dimension must be 2 or 3, got " + std::to_string(options.dimension));
  state_ = std::make_unique<State>(kappa, options);
  State& s = *state_;
  // The model's equilibrium: Z A = I, A = I / Z with Z = (b + D)/b for FENE-P.
  const double z = options.spring.law == polymer::SpringLaw::hookean
                       ? 1.0
                       : (options.spring.b + options.dimension) / options.spring.b;
  Eigen::Map<Eigen::MatrixXd>(s.y.data(), s.d, s.d) = Eigen::MatrixXd::Identity(s.d, s.d) / z;
  start_integrator(0.0);
}

void HomogeneousConformation::start_integrator(double t0) {
  State& s = *state_;
  const HomogeneousOptions& options = s.options;
  s.stepper.reset();  // the old integrator first: it refers to the linear solver
  s.dense.reset();
  s.stepper = std::make_unique<sundials::ImplicitStepper>(arkode_conformation_rate, t0, s.y, s.context);
  const auto width = static_cast<sunindextype>(s.d * s.d - 1);
  s.dense = std::make_unique<sundials::BandSolver>(s.y, width, width, s.context);
  sundials::configure(*s.stepper, *s.dense,
                      {state_.get(), 3, options.relative_tolerance, options.absolute_tolerance,
                       options.spring.law == polymer::SpringLaw::hookean});
}

HomogeneousConformation::~HomogeneousConformation() = default;

void HomogeneousConformation::advance_to(double t) {
  if (t < time_) throw std::invalid_argument("continuum solver: cannot integrate backwards in time");
  if (t == time_) return;
  void* mem = state_->stepper->memory();
  sunrealtype reached = time_;
  sundials::check(ARKStepSetStopTime(mem, t), "ARKStepSetStopTime");
  sundials::check(ARKStepEvolve(mem, t, state_->y, &reached, ARK_NORMAL), "ARKStepEvolve");
  time_ = t;
}

Eigen::Matrix3d HomogeneousConformation::conformation() const {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  a.topLeftCorner(state_->d, state_->d) = state_->matrix(state_->y.data());
  return a;
}

Eigen::Matrix3d HomogeneousConformation::kramers() const {
  const Eigen::Matrix3d a = conformation();
  return state_->closure(a.topLeftCorner(state_->d, state_->d)) * a;
}

std::vector<double> HomogeneousConformation::unknowns() const {
  return std::vector<double>(state_->y.data(), state_->y.data() + state_->y.size());
}

void HomogeneousConformation::restart(const std::vector<double>& unknowns, double t) {
  if (unknowns.size() != static_cast<std::size_t>(state_->y.size()))
    throw std::invalid_argument("continuum solver: a restart needs " + std::to_string(state_->y.size()) +
                                " unknowns, got " + std::to_string(unknowns.size()));
  std::copy(unknowns.begin(), unknowns.end(), state_->y.data());
  start_integrator(t);
  time_ = t;
}

long HomogeneousConformation::internal_steps() const {
  long steps = 0;
  sundials::check(ARKStepGetNumSteps(state_->stepper->memory(), &steps), "ARKStepGetNumSteps");
  return steps;
}

}  // namespace qflow::continuum
