#pragma once
// Start-up of planar Couette flow on a 1D grid in y (MODEL.md section 7): fluid at rest
// between walls at y = 0 (still) and y = h (moving at U from t = 0+), periodic and unbounded
// in x, so u = u(y, t) e_x and the only velocity gradient is d_y u.
//
// Reduced units (DESIGN.md): y in h, t in lambda (= lambda_H), u in U, stresses in eta_0 U/h,
// eta_0 = eta_s + eta_p. With beta = eta_s/eta_0, Wi = lambda U/h, Re = rho U h/eta_0 and the
// elasticity number E = Wi/Re = lambda eta_0/(rho h^2) the momentum equation
// rho du/dt = eta_s d2u/dy2 + d tau_xy/dy reads
//     du/dt = E [beta d2u/dy2 + d tau_xy/dy],                                     (C1)
// and a dumbbell (conformation A = <QQ> in kT/H) sees kappa = (grad v)^T with
// kappa_xy = Wi du/dy; its extra stress is tau = ((1 - beta)/Wi) (<Q f(Q)> - I), since
// n kT = eta_p/lambda for Hookean dumbbells (MODEL.md section 6). FENE springs use the same
// scale n kT lambda/eta_0 = 1 - beta.
//
// Discretisation: a staggered (MAC) grid of J cells. Velocities live at the nodes
// y_i = i dy (i = 0..J; u_0 = 0 and u_J = wall speed are the wall conditions), polymer
// stresses and dumbbells at the cell centres y_{j+1/2}. The shear rate of cell j is
// (u_{j+1} - u_j)/dy, the stress divergence at node i is (tau_i - tau_{i-1})/dy and the
// viscous term the three-point Laplacian: all second order, and the stress difference
// telescopes, so the momentum balance is exact (total momentum changes only through the wall
// fluxes). Its eigenvectors are the discrete sines, the same wall conditions FFTW's sine
// transforms would fit, but a tridiagonal solve costs O(J) and needs no transform. A mid-gap
// value is a node for even J, else the mean of the two nodes around y = 1/2.
#include <cstddef>
#include <vector>

namespace qflow::continuum {

struct CouetteParameters {
  double beta = 1.0 / 9.0;   // eta_s / eta_0, in (0, 1]
  double weissenberg = 1.0;  // Wi = lambda U / h > 0
  double reynolds = 0.1;     // Re = rho U h / eta_0 > 0
  std::size_t cells = 32;    // J >= 2

  double elasticity() const { return weissenberg / reynolds; }  // E = Wi / Re
  // 1 - beta over Wi: the polymer stress per unit of (<Q f(Q)> - I), in eta_0 U/h.
  double stress_scale() const { return (1.0 - beta) / weissenberg; }
  // Throws std::invalid_argument naming the parameter, its value and what is allowed.
  void validate() const;
};

class StaggeredGrid {
 public:
  explicit StaggeredGrid(std::size_t cells);
  std::size_t cells() const { return cells_; }
  double spacing() const { return spacing_; }
  double node(std::size_t i) const { return static_cast<double>(i) * spacing_; }
  double centre(std::size_t j) const { return (static_cast<double>(j) + 0.5) * spacing_; }

  // Shear rate of each cell, (u_{j+1} - u_j)/dy, from the J + 1 node velocities.
  void shear_rate(const double* u, double* rate) const;
  // u(1/2) from the node velocities.
  double mid_gap(const double* u) const;
  // Total shear stress at the still wall, beta du/dy + tau_xy, from cell 0. The wall value
  // equals the cell-centre value to O(dy^2), since d sigma/dy = (du/dt)/E = 0 at y = 0.
  double wall_shear_stress(const double* u, const double* tau_xy, double beta) const;

 private:
  std::size_t cells_;
  double spacing_;
};

// The right-hand side of (C1) at the interior nodes i = 1..J-1, written to rate[i] (rate[0]
// and rate[J] are set to zero): the viscous term plus the polymer force.
void momentum_rate(const StaggeredGrid& grid, const CouetteParameters& p, const double* u,
                   const double* tau_xy, double* rate);

// One implicit step of (C1) with the polymer stress given at the new time,
//   u' - c E beta L u' = b + c E D tau',   u'_0 = 0, u'_J = wall speed,
// L the three-point Laplacian, D the stress difference, c the step's implicit weight and b
// the part known from earlier steps: backward Euler is c = dt, b = u^n; BDF2 is c = 2 dt/3,
// b = (4 u^n - u^{n-1})/3. One tridiagonal solve (Thomas), the factorisation made once. Both
// are L-stable, so the impulsive start leaves no oscillation.
class MomentumSolver {
 public:
  MomentumSolver(const StaggeredGrid& grid, const CouetteParameters& p, double implicit_weight);
  // u: J + 1 node values, b on entry, u' on return; tau_xy: J cell stresses at the new time.
  void advance(std::vector<double>& u, const std::vector<double>& tau_xy, double wall_speed) const;

 private:
  const StaggeredGrid* grid_;
  double diffusion_number_;  // E beta c / dy^2
  double force_factor_;      // E c / dy
  std::vector<double> pivot_;  // modified diagonal of the forward sweep
};

// The polymer of a fixed-step Couette run: per cell, it advances over one step with the
// cell's shear rate frozen and reports <Q f(Q)> - I (xy and xx - yy components, in kT/H).
class GridPolymer {
 public:
  virtual ~GridPolymer() = default;
  // kappa_xy: per cell, the xy component Wi du/dy of kappa = (grad v)^T (the only one).
  virtual void advance(const std::vector<double>& kappa_xy) = 0;
  virtual void stress(std::vector<double>& kramers_xy, std::vector<double>& kramers_n1) const = 0;
  // A reason when the polymer state is unusable (FENE limit reached, non-finite values).
  virtual const char* failure() const = 0;
};

// The mean of Hookean dumbbells advanced by polymer::ExactLinear with a frozen kappa: per cell
// A <- E A E^T + Sigma (stepper.h), the exact expectation of the stochastic update, so the
// mean of a BCF or CONNFFESSIT run converges to this deterministic field as N grows.
class MeanHookeanPolymer final : public GridPolymer {
 public:
  MeanHookeanPolymer(std::size_t cells, int dimension, double dt);
  void advance(const std::vector<double>& kappa_xy) override;
  void stress(std::vector<double>& kramers_xy, std::vector<double>& kramers_n1) const override;
  const char* failure() const override { return nullptr; }

 private:
  int dimension_;
  double dt_;
  std::vector<double> xx_, xy_, yy_;  // per cell; A_zz stays 1
};

// The fixed-step coupled scheme shared by the stochastic methods (and the mean-field check),
// second order in dt: per step n -> n+1
//   1. kappa_xy of each cell at the half step, extrapolated from the two last velocity fields,
//      kappa^{n+1/2} = Wi (3 gdot(u^n) - gdot(u^{n-1}))/2 (Adams-Bashforth),
//   2. the polymer advanced over dt with that frozen kappa (the midpoint rule for the
//      dumbbells' linear drift: second order),
//   3. tau^{n+1} = (1 - beta)/Wi (<Q f(Q)>_xy) per cell,
//   4. the momentum BDF2 step with tau^{n+1}: (3 u^{n+1} - 4 u^n + u^{n-1})/(2 dt) = E [beta L
//      u^{n+1} + D tau^{n+1}].
// The first step has no u^{-1}: it takes kappa from u^0 and a backward Euler momentum step,
// one local error of O(dt^2), which leaves the global order at 2. The explicit
// stress-velocity coupling has a stability limit, checked by fixed_step_amplification below.
//
// The state that determines the rest of the run (for checkpoints): velocity(),
// previous_velocity(), steps_taken(), and the polymer's own state; the stresses follow from
// the polymer.
class FixedStepCouette {
 public:
  FixedStepCouette(const CouetteParameters& p, double dt, GridPolymer& polymer);
  FixedStepCouette(const FixedStepCouette&) = delete;  // the momentum solvers refer to grid_
  FixedStepCouette& operator=(const FixedStepCouette&) = delete;
  void step();  // advance_polymer(), then advance_velocity()
  // The step in two halves, for a polymer whose cells are advanced on several ranks
  // (bcf/stochastic_couette.h): steps 1-2, after which the polymer's owner completes every
  // cell's averages, then steps 3-4.
  void advance_polymer();
  void advance_velocity();
  double time() const { return static_cast<double>(steps_) * dt_; }
  std::size_t steps_taken() const { return steps_; }
  const std::vector<double>& velocity() const { return u_; }    // J + 1 nodes, u^n
  const std::vector<double>& previous_velocity() const { return u_previous_; }  // u^{n-1}
  const std::vector<double>& shear_stress() const { return tau_xy_; }  // J cells, polymer
  const std::vector<double>& first_normal_stress() const { return n1_; }  // J cells
  double mid_gap_velocity() const { return grid_.mid_gap(u_.data()); }
  double wall_shear_stress() const { return grid_.wall_shear_stress(u_.data(), tau_xy_.data(), parameters_.beta); }
  const StaggeredGrid& grid() const { return grid_; }
  // Continues from a saved state: u^n, u^{n-1} and n; the polymer is restored by its owner,
  // and its stresses are read back here.
  void restore(const std::vector<double>& velocity, const std::vector<double>& previous_velocity,
               std::size_t steps);

 private:
  void half_step_kappa();    // step 1
  void update_stresses();    // step 3

  CouetteParameters parameters_;
  double dt_;
  StaggeredGrid grid_;
  MomentumSolver first_step_, bdf2_;
  GridPolymer& polymer_;
  std::vector<double> u_, u_previous_, rate_, rate_previous_, kappa_, kramers_xy_, kramers_n1_,
      tau_xy_, n1_;
  std::size_t steps_ = 0;
};

// The largest modulus of the amplification factors of the fixed-step scheme, linearised about
// rest with Hookean springs, over the J - 1 discrete sine modes (von Neumann analysis of
// steps 1-4: per mode the 3 x 3 map of the (u^n, u^{n-1}, tau^n) amplitudes). Above 1 the
// scheme is unstable.
double fixed_step_amplification(const CouetteParameters& p, double dt);

// Throws std::invalid_argument when dt is not positive or fixed_step_amplification > 1.
void check_fixed_step(const CouetteParameters& p, double dt);

}  // namespace qflow::continuum
