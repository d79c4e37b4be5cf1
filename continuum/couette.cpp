#include "continuum/couette.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "polymer/stepper.h"

namespace qflow::continuum {

namespace {

[[noreturn]] void refuse(const char* name, double value, const char* allowed) {
  std::ostringstream text;
  text << "start-up Couette: " << name << " = " << value << ": " << allowed;
  throw std::invalid_argument(text.str());
}

}  // namespace

void CouetteParameters::validate() const {
  if (!(beta > 0.0 && beta <= 1.0)) refuse("beta", beta, "must be in (0, 1] (eta_s / eta_0)");
  if (!(weissenberg > 0.0) || !std::isfinite(weissenberg))
    refuse("Wi", weissenberg, "must be positive and finite (lambda U / h)");
  if (!(reynolds > 0.0) || !std::isfinite(reynolds))
    refuse("Re", reynolds, "must be positive and finite (rho U h / eta_0)");
  if (cells < 2) refuse("cells", static_cast<double>(cells), "the grid needs at least 2 cells");
}

// ---- Grid ------------------------------------------------------------------------------------

StaggeredGrid::StaggeredGrid(std::size_t cells)
    : cells_(cells), spacing_(1.0 / static_cast<double>(cells)) {
  if (cells < 2) throw std::invalid_argument("start-up Couette: the grid needs at least 2 cells");
}

void StaggeredGrid::shear_rate(const double* u, double* rate) const {
  for (std::size_t j = 0; j < cells_; ++j) rate[j] = (u[j + 1] - u[j]) / spacing_;
}

double StaggeredGrid::mid_gap(const double* u) const {
  const std::size_t half = cells_ / 2;
  return cells_ % 2 == 0 ? u[half] : 0.5 * (u[half] + u[half + 1]);
}

double StaggeredGrid::wall_shear_stress(const double* u, const double* tau_xy, double beta) const {
  return beta * (u[1] - u[0]) / spacing_ + tau_xy[0];
}

// ---- Momentum equation (C1) ------------------------------------------------------------------

// Viscous term E beta d2u/dy2 at node i (MODEL.md section 7), three-point Laplacian.
inline double viscous_term(const CouetteParameters& p, double dy, const double* u, std::size_t i) {
  return p.elasticity() * p.beta * (u[i + 1] - 2.0 * u[i] + u[i - 1]) / (dy * dy);
}

// Polymer force E d tau_xy/dy at node i, the difference of the stresses of cells i and i - 1.
inline double polymer_force(const CouetteParameters& p, double dy, const double* tau_xy, std::size_t i) {
  return p.elasticity() * (tau_xy[i] - tau_xy[i - 1]) / dy;
}

void momentum_rate(const StaggeredGrid& grid, const CouetteParameters& p, const double* u,
                   const double* tau_xy, double* rate) {
  const std::size_t j = grid.cells();
  rate[0] = rate[j] = 0.0;
  for (std::size_t i = 1; i < j; ++i)
    rate[i] = viscous_term(p, grid.spacing(), u, i) + polymer_force(p, grid.spacing(), tau_xy, i);
}

MomentumSolver::MomentumSolver(const StaggeredGrid& grid, const CouetteParameters& p,
                               double implicit_weight)
    : grid_(&grid),
      diffusion_number_(p.elasticity() * p.beta * implicit_weight / (grid.spacing() * grid.spacing())),
      force_factor_(p.elasticity() * implicit_weight / grid.spacing()),
      pivot_(grid.cells() + 1, 0.0) {
  // Rows i = 1..J-1: (1 + 2r) u'_i - r u'_{i-1} - r u'_{i+1} = rhs_i. Forward sweep pivots.
  const double r = diffusion_number_;
  for (std::size_t i = 1; i < grid.cells(); ++i)
    pivot_[i] = (1.0 + 2.0 * r) - (i > 1 ? r * r / pivot_[i - 1] : 0.0);
}

void MomentumSolver::advance(std::vector<double>& u, const std::vector<double>& tau_xy,
                             double wall_speed) const {
  const std::size_t j = grid_->cells();
  const double r = diffusion_number_;
  // Right-hand side b_i + E c D tau'_i, the walls' known values moved to it; forward sweep.
  u[0] = 0.0;
  for (std::size_t i = 1; i < j; ++i) {
    double rhs = u[i] + force_factor_ * (tau_xy[i] - tau_xy[i - 1]);
    if (i == j - 1) rhs += r * wall_speed;
    if (i > 1) rhs += r * u[i - 1] / pivot_[i - 1];
    u[i] = rhs;
  }
  // Back substitution.
  u[j] = wall_speed;
  for (std::size_t i = j - 1; i >= 1; --i) {
    const double above = i + 1 < j ? u[i + 1] : 0.0;
    u[i] = (u[i] + r * above) / pivot_[i];
  }
}

// ---- Mean-field Hookean polymer --------------------------------------------------------------

MeanHookeanPolymer::MeanHookeanPolymer(std::size_t cells, int dimension, double dt)
    : dimension_(dimension), dt_(dt), xx_(cells, 1.0), xy_(cells, 0.0), yy_(cells, 1.0) {}

void MeanHookeanPolymer::advance(const std::vector<double>& kappa_xy) {
  // The xy block is decoupled from z (A_zz stays 1), so the 2D propagator serves D = 3.
  for (std::size_t j = 0; j < xx_.size(); ++j) {
    polymer::Tensor<2> kappa = polymer::Tensor<2>::Zero();
    kappa(0, 1) = kappa_xy[j];
    const polymer::ExactLinear<2> update(kappa, dt_);
    polymer::Tensor<2> a;
    a << xx_[j], xy_[j], xy_[j], yy_[j];
    const polymer::Tensor<2> next =
        update.propagator() * a * update.propagator().transpose() + update.noise_covariance();
    xx_[j] = next(0, 0);
    xy_[j] = 0.5 * (next(0, 1) + next(1, 0));
    yy_[j] = next(1, 1);
  }
}

void MeanHookeanPolymer::stress(std::vector<double>& kramers_xy, std::vector<double>& kramers_n1) const {
  for (std::size_t j = 0; j < xx_.size(); ++j) {
    kramers_xy[j] = xy_[j];  // Hookean: <Q f(Q)> = <QQ>
    kramers_n1[j] = xx_[j] - yy_[j];
  }
}

// ---- Fixed-step coupled scheme ---------------------------------------------------------------

FixedStepCouette::FixedStepCouette(const CouetteParameters& p, double dt, GridPolymer& polymer)
    : parameters_(p), dt_(dt), grid_(p.cells), first_step_(grid_, p, dt),
      bdf2_(grid_, p, 2.0 * dt / 3.0), polymer_(polymer), u_(p.cells + 1, 0.0),
      u_previous_(p.cells + 1, 0.0), rate_(p.cells, 0.0), rate_previous_(p.cells, 0.0),
      kappa_(p.cells), kramers_xy_(p.cells, 0.0), kramers_n1_(p.cells, 0.0),
      tau_xy_(p.cells, 0.0), n1_(p.cells, 0.0) {
  check_fixed_step(p, dt);
  u_.back() = 1.0;  // u^0 = u(0+): fluid at rest, the top wall already moving at U
}

void FixedStepCouette::half_step_kappa() {
  // kappa^{n+1/2} = Wi (3 gdot^n - gdot^{n-1})/2; on the first step, Wi gdot^0.
  grid_.shear_rate(u_.data(), rate_.data());
  grid_.shear_rate(u_previous_.data(), rate_previous_.data());
  const double wi = parameters_.weissenberg;
  for (std::size_t j = 0; j < rate_.size(); ++j)
    kappa_[j] = steps_ == 0 ? wi * rate_[j] : wi * (1.5 * rate_[j] - 0.5 * rate_previous_[j]);
}

void FixedStepCouette::update_stresses() {
  // tau = (1 - beta)/Wi (<Q f(Q)> - I), MODEL.md section 6 in the units of (C1).
  polymer_.stress(kramers_xy_, kramers_n1_);
  const double scale = parameters_.stress_scale();
  for (std::size_t j = 0; j < tau_xy_.size(); ++j) {
    tau_xy_[j] = scale * kramers_xy_[j];
    n1_[j] = scale * kramers_n1_[j];
  }
}

void FixedStepCouette::step() {
  advance_polymer();
  advance_velocity();
}

void FixedStepCouette::advance_polymer() {
  half_step_kappa();
  polymer_.advance(kappa_);
}

void FixedStepCouette::advance_velocity() {
  update_stresses();
  // The momentum step solves for u^{n+1} in place of its known part b (MomentumSolver).
  std::vector<double>& next = u_previous_;
  if (steps_ == 0) {
    next = u_;
    first_step_.advance(next, tau_xy_, 1.0);
  } else {
    for (std::size_t i = 0; i < next.size(); ++i) next[i] = (4.0 * u_[i] - u_previous_[i]) / 3.0;
    bdf2_.advance(next, tau_xy_, 1.0);  // the top wall moves at U
  }
  std::swap(u_, u_previous_);
  ++steps_;
}

void FixedStepCouette::restore(const std::vector<double>& velocity,
                               const std::vector<double>& previous_velocity, std::size_t steps) {
  if (velocity.size() != u_.size() || previous_velocity.size() != u_.size())
    throw std::invalid_argument("start-up Couette: a restored velocity field has " +
                                std::to_string(velocity.size()) + " nodes, the grid has " +
                                std::to_string(u_.size()));
  u_ = velocity;
  u_previous_ = previous_velocity;
  steps_ = steps;
  update_stresses();
}

double fixed_step_amplification(const CouetteParameters& p, double dt) {
  const double dy = 1.0 / static_cast<double>(p.cells);
  const double e = p.elasticity(), decay = std::exp(-dt);
  double largest = 0.0;
  for (std::size_t m = 1; m < p.cells; ++m) {
    // Discrete sine mode m: L -> -s^2, the cell gradient and the stress difference -> +-s.
    const double s = 2.0 * std::sin(M_PI * static_cast<double>(m) * dy / 2.0) / dy;
    // Steps 1-3: tau' = decay tau + (1 - decay)(1 - beta) s (3 u - u_)/2.
    const double g = (1.0 - decay) * (1.0 - p.beta) * s;
    // Step 4: (3 + 2 dt E beta s^2) u' = 4 u - u_ - 2 dt E s tau'.
    const double d = 3.0 + 2.0 * dt * e * p.beta * s * s, f = 2.0 * dt * e * s / d;
    Eigen::Matrix3d map;  // rows: u', u_' = u, tau'; columns: u, u_, tau
    map << 4.0 / d - f * 1.5 * g, -1.0 / d + f * 0.5 * g, -f * decay,
           1.0, 0.0, 0.0,
           1.5 * g, -0.5 * g, decay;
    largest = std::max(largest, map.eigenvalues().cwiseAbs().maxCoeff());
  }
  return largest;
}

void check_fixed_step(const CouetteParameters& p, double dt) {
  p.validate();
  if (!(dt > 0.0) || !std::isfinite(dt)) refuse("dt", dt, "must be positive and finite");
  const double g = fixed_step_amplification(p, dt);
  if (g > 1.0 + 1e-12) {
    std::ostringstream text;
    text << "start-up Couette: time step dt = " << dt << " is beyond the stability limit of the "
         << "explicit polymer-stress coupling (largest amplification factor " << g
         << " > 1 for Wi = " << p.weissenberg << ", Re = " << p.reynolds << ", beta = " << p.beta
         << ", " << p.cells << " cells): take a smaller time step or fewer cells";
    throw std::invalid_argument(text.str());
  }
}

}  // namespace qflow::continuum
