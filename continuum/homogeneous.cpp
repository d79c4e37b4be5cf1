#include "continuum/homogeneous.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "continuum/arkode.h"
#include "continuum/conformation.h"

namespace qflow::continuum {

struct HomogeneousConformation::State {
  HomogeneousOptions options;
  Eigen::Matrix3d kappa = Eigen::Matrix3d::Zero();
  int d;
  ImplicitIntegrator integrator;  // A, D x D, column major; a dense Jacobian (a band of full width)

  State(const Eigen::Matrix3d& k, const HomogeneousOptions& o);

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

HomogeneousConformation::State::State(const Eigen::Matrix3d& k, const HomogeneousOptions& o)
    : options(o), d(o.dimension),
      integrator(static_cast<std::size_t>(d * d),
                 {arkode_conformation_rate, this, static_cast<sunindextype>(d * d - 1), 3, o.relative_tolerance,
                  o.absolute_tolerance, o.spring.law == polymer::SpringLaw::hookean}) {
  kappa.topLeftCorner(d, d) = k.topLeftCorner(d, d);
}

HomogeneousConformation::HomogeneousConformation(const Eigen::Matrix3d& kappa, const HomogeneousOptions& options) {
  if (options.dimension != 2 && options.dimension != 3)
    throw std::invalid_argument("continuum solver: dimension must be 2 or 3, got " + std::to_string(options.dimension));
  check_closure(options.spring);
  state_ = std::make_unique<State>(kappa, options);
  State& s = *state_;
  // The model's equilibrium: Z A = I, A = I / Z with Z = (b + D)/b for FENE-P.
  const double z = options.spring.law == polymer::SpringLaw::hookean
                       ? 1.0
                       : (options.spring.b + options.dimension) / options.spring.b;
  Eigen::Map<Eigen::MatrixXd>(s.integrator.data(), s.d, s.d) = Eigen::MatrixXd::Identity(s.d, s.d) / z;
  s.integrator.start(0.0);
}

HomogeneousConformation::~HomogeneousConformation() = default;

void HomogeneousConformation::advance_to(double t) { state_->integrator.advance_to(t); }
double HomogeneousConformation::time() const { return state_->integrator.time(); }

Eigen::Matrix3d HomogeneousConformation::conformation() const {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  a.topLeftCorner(state_->d, state_->d) = state_->matrix(state_->integrator.data());
  return a;
}

Eigen::Matrix3d HomogeneousConformation::kramers() const {
  const Eigen::Matrix3d a = conformation();
  return state_->closure(a.topLeftCorner(state_->d, state_->d)) * a;
}

std::vector<double> HomogeneousConformation::unknowns() const { return state_->integrator.unknowns(); }

void HomogeneousConformation::restart(const std::vector<double>& unknowns, double t) {
  state_->integrator.restart(unknowns, t);
}

long HomogeneousConformation::internal_steps() const { return state_->integrator.internal_steps(); }

}  // namespace qflow::continuum
