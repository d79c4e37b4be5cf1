#include "continuum/conformation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "continuum/arkode.h"

namespace qflow::continuum {

namespace {

// Components of A per cell: xx, xy, yy (and zz in 3D).
enum Component { xx = 0, xy = 1, yy = 2, zz = 3 };

// The closure Z of (C2): 1 for Oldroyd-B, 1/(1 - tr A/b) for FENE-P.
inline double closure(const polymer::Spring& spring, double trace) {
  return spring.law == polymer::SpringLaw::hookean ? 1.0 : polymer::fene_p_closure(trace, spring.b);
}

// dA/dt of (C2) in simple shear, kappa_xy = kappa: (kappa A + A kappa^T) has xx: 2 kappa A_xy,
// xy: kappa A_yy, yy and zz: 0; the relaxation is -(Z A - I).
inline void conformation_rate(const double* a, int components, double kappa, double z, double* rate) {
  rate[xx] = 2.0 * kappa * a[xy] - (z * a[xx] - 1.0);
  rate[xy] = kappa * a[yy] - z * a[xy];
  rate[yy] = -(z * a[yy] - 1.0);
  if (components == 4) rate[zz] = -(z * a[zz] - 1.0);
}

}  // namespace

struct ConformationCouette::State {
  CouetteParameters parameters;
  ConformationOptions options;
  StaggeredGrid grid;
  int components;  // C
  std::size_t block;  // C + 1 unknowns per cell (the last cell has no interior node after it)
  ImplicitIntegrator integrator;  // the unknowns, interleaved; a band Jacobian of half-width C + 1
  // Work arrays of the right-hand side.
  mutable std::vector<double> u, rate, tau, momentum;

  State(const CouetteParameters& p, const ConformationOptions& o);

  std::size_t velocity_index(std::size_t node) const { return (node - 1) * block + components; }
  std::size_t conformation_index(std::size_t cell) const { return cell * block; }

  double trace(const double* a) const {
    return a[xx] + a[yy] + (components == 4 ? a[zz] : 0.0);
  }

  // Node velocities (walls included) from the state vector.
  void unpack_velocity(const double* state, std::vector<double>& nodes) const {
    nodes[0] = 0.0;
    nodes[grid.cells()] = 1.0;  // the top wall moves at U from t = 0+
    for (std::size_t i = 1; i < grid.cells(); ++i) nodes[i] = state[velocity_index(i)];
  }

  // Polymer tau_xy = (1 - beta)/Wi Z A_xy per cell.
  void polymer_stress(const double* state, std::vector<double>& out) const {
    for (std::size_t j = 0; j < grid.cells(); ++j) {
      const double* a = state + conformation_index(j);
      out[j] = parameters.stress_scale() * closure(options.spring, trace(a)) * a[xy];
    }
  }

  // The right-hand side of (C1)-(C2).
  void right_hand_side(const double* state, double* derivative) const {
    unpack_velocity(state, u);
    grid.shear_rate(u.data(), rate.data());
    polymer_stress(state, tau);
    for (std::size_t j = 0; j < grid.cells(); ++j) {
      const double* a = state + conformation_index(j);
      conformation_rate(a, components, parameters.weissenberg * rate[j],
                        closure(options.spring, trace(a)), derivative + conformation_index(j));
    }
    momentum_rate(grid, parameters, u.data(), tau.data(), momentum.data());
    for (std::size_t i = 1; i < grid.cells(); ++i) derivative[velocity_index(i)] = momentum[i];
  }
};

namespace {

int arkode_right_hand_side(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  const auto* state = static_cast<const ConformationCouette::State*>(data);
  state->right_hand_side(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  for (sunindextype k = 0; k < N_VGetLength(ydot); ++k)
    if (!std::isfinite(N_VGetArrayPointer(ydot)[k])) return 1;  // recoverable: ARKODE retries smaller
  return 0;
}

}  // namespace

ConformationCouette::State::State(const CouetteParameters& p, const ConformationOptions& o)
    : parameters(p), options(o), grid(p.cells), components(o.dimension == 3 ? 4 : 3),
      block(static_cast<std::size_t>(components) + 1),
      integrator(p.cells * block - 1,
                 {arkode_right_hand_side, this, static_cast<sunindextype>(block), o.order, o.relative_tolerance,
                  o.absolute_tolerance, o.spring.law == polymer::SpringLaw::hookean, o.fixed_step}),
      u(p.cells + 1), rate(p.cells), tau(p.cells), momentum(p.cells + 1) {}

void check_closure(const polymer::Spring& spring) {
  if (spring.law == polymer::SpringLaw::hookean || spring.law == polymer::SpringLaw::fene) return;
  throw std::invalid_argument(std::string("the continuum solver closes its conformation equation as Oldroyd-B "
                                          "(Hookean springs) or FENE-P (FENE springs): ") +
                              polymer::display_name(spring.law) + " springs have no closure here");
}

ConformationCouette::ConformationCouette(const CouetteParameters& p, const ConformationOptions& options) {
  p.validate();
  check_closure(options.spring);
  if (options.dimension != 2 && options.dimension != 3)
    throw std::invalid_argument("continuum solver: dimension must be 2 or 3, got " + std::to_string(options.dimension));
  if (options.order < 2 || options.order > 5)
    throw std::invalid_argument("continuum solver: DIRK order must be 2..5, got " + std::to_string(options.order));
  state_ = std::make_unique<State>(p, options);
  State& s = *state_;
  // Rest: u = 0, A = I.
  double* y = s.integrator.data();
  std::fill(y, y + s.integrator.size(), 0.0);
  for (std::size_t j = 0; j < p.cells; ++j) {
    double* a = y + s.conformation_index(j);
    a[xx] = a[yy] = 1.0;
    if (s.components == 4) a[zz] = 1.0;
  }
  if (options.spring.law == polymer::SpringLaw::fene) {
    // FENE-P at rest: Z A = I with Z = 1/(1 - tr A/b), so A = I/Z, Z = (b + D)/b.
    const double z = (options.spring.b + options.dimension) / options.spring.b;
    for (std::size_t j = 0; j < p.cells; ++j) {
      double* a = y + s.conformation_index(j);
      a[xx] = a[yy] = 1.0 / z;
      if (s.components == 4) a[zz] = 1.0 / z;
    }
  }
  s.integrator.start(0.0);
}

ConformationCouette::~ConformationCouette() = default;

std::vector<double> ConformationCouette::unknowns() const { return state_->integrator.unknowns(); }

void ConformationCouette::restart(const std::vector<double>& unknowns, double t) {
  state_->integrator.restart(unknowns, t);
}

void ConformationCouette::advance_to(double t) { state_->integrator.advance_to(t); }
double ConformationCouette::time() const { return state_->integrator.time(); }

std::vector<double> ConformationCouette::velocity() const {
  std::vector<double> nodes(state_->grid.cells() + 1);
  state_->unpack_velocity(state_->integrator.data(), nodes);
  return nodes;
}

std::vector<double> ConformationCouette::shear_stress() const {
  std::vector<double> tau(state_->grid.cells());
  state_->polymer_stress(state_->integrator.data(), tau);
  return tau;
}

std::vector<double> ConformationCouette::first_normal_stress() const {
  const State& s = *state_;
  std::vector<double> n1(s.grid.cells());
  for (std::size_t j = 0; j < s.grid.cells(); ++j) {
    const double* a = s.integrator.data() + s.conformation_index(j);
    n1[j] = s.parameters.stress_scale() * closure(s.options.spring, s.trace(a)) * (a[xx] - a[yy]);
  }
  return n1;
}

double ConformationCouette::mid_gap_velocity() const {
  const auto u = velocity();
  return state_->grid.mid_gap(u.data());
}

double ConformationCouette::wall_shear_stress() const {
  const auto u = velocity();
  const auto tau = shear_stress();
  return state_->grid.wall_shear_stress(u.data(), tau.data(), state_->parameters.beta);
}

double ConformationCouette::max_trace_fraction() const {
  const State& s = *state_;
  if (s.options.spring.law == polymer::SpringLaw::hookean) return 0.0;
  double largest = 0.0;
  for (std::size_t j = 0; j < s.grid.cells(); ++j)
    largest = std::max(largest, s.trace(s.integrator.data() + s.conformation_index(j)) / s.options.spring.b);
  return largest;
}

long ConformationCouette::internal_steps() const { return state_->integrator.internal_steps(); }

}  // namespace qflow::continuum
