#pragma once
// Solid walls made of boundary particles (issue 6): planar Couette flow between a still wall and
// a moving one, periodic in x (and z), after Morris, Fox and Zhu, "Modeling low Reynolds number
// incompressible flows using SPH", J. Comput. Phys. 136, 214 (1997).
//
// Geometry. The walls lie INSIDE the cubic periodic box of box.h (shear rate 0, no
// Lees–Edwards): `thickness` w of the lattice rows at the bottom (0 <= y < w) and at the top
// (L - w <= y < L) are wall particles, the fluid fills the gap h = L - 2w between the wall
// planes y = w and y = L - w. With w >= r_c no fluid pair and no fluid-wall pair crosses the
// periodic y boundary, so the box, the neighbour lists and the fluid-fluid pair loop are those
// of the periodic fluid, unchanged. Wall particles are stored after the fluid particles in the
// same arrays (fluid rows first, then the bottom wall, then the top wall); they are never
// kicked, relaxed or summed: they move rigidly at their wall's velocity (x += U dt, wrapped in x),
// carry the rest density of the lattice (fixed, never evolved: the wall neither compresses nor
// pulls on the fluid at rest) and no polymer (no Q of their own).
//
// No slip (MFZ 1997, section 3.2). For a fluid particle i at distance d_A from the wall plane and
// a wall particle j at distance d_B behind it, the wall particle's velocity is extrapolated
// linearly through the plane, v_j = U - (d_B/d_A)(v_i - U), so that
//     v_ij = beta_ij (v_i - U),   beta_ij = min(beta_max, 1 + d_B / d_A),
// in the viscous force and in the velocity gradient of Eq. 28 that advects Q (a fluid particle
// near the wall sees the gradient of the profile continued into the wall, exactly for a linear
// profile). The pair terms are linear in v_ij: the neighbour pass sees v_i - U (the wall
// particle carries U) and the wall pass adds the (beta_ij - 1) part over the fluid particles
// within r_c of a wall, so the periodic fluid pays nothing.
//
// Polymer stress at the wall. The reversible pair force uses Pi_i/d_i^2 + Pi_j/d_j^2 (Eq. 43):
// a wall particle with no polymer stress would halve the polymer traction on the wall and put a
// spurious body force tau / r_c on the fluid next to it (the discrete divergence of a stress
// jumping to zero at the wall plane). In each fluid-wall pair the wall particle therefore
// carries the extra stress of its fluid partner (a zeroth-order extrapolation of tau into the
// wall, as for the velocity above): a uniform stress then exerts no force on any fluid particle
// and its traction on the wall is exact.
//
// The wall force. The force on the fluid from each wall is the sum of the fluid-wall pair forces
// (pressure, mirrored polymer stress, extrapolated viscous force) of the last pass, in a fixed
// order. The fluid-fluid forces cancel pair by pair (Eq. 43 is antisymmetric), so the fluid
// momentum changes only by the impulse of the two wall forces, and the wall shear stress is the
// x-force per wall length (area in 3D).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "particles/neighbours.h"

namespace qflow::particles {

struct WallParameters {
  double thickness = 0.0;     // w in L0, a whole number of lattice spacings >= r_c; 0: no walls
  double bottom_speed = 0.0;  // x velocity of the bottom wall, L0/lambda_H
  double top_speed = 0.0;     // x velocity of the top wall, L0/lambda_H
  // Cap of the extrapolation factor beta: a fluid particle nearly touching the wall would
  // otherwise see an unbounded wall velocity. MFZ 1997 use 1.5; here the first fluid row, half a
  // spacing from the plane, pairs with wall rows up to r_c - spacing/2 behind it and needs
  // beta up to 2 r_c / spacing (6 at r_c = 3 spacings) for a linear profile to be exact: with
  // 1.5 the wall stress of the linear profile at 10 rows across (r_c = 3 spacings) comes out
  // 28% low, with 8 within 0.5%.
  double beta_max = 8.0;

  bool enabled() const { return thickness > 0.0; }
};

// Start-up planar Couette flow (MODEL.md section 7) in the fluid particles' reduced units
// (length L0 = box side, time lambda_H, rho0 = 1). The flow's groups: Wi = lambda_H U / h,
// Re = rho0 U h / eta_0, beta = eta_s / eta_0; its units y in h, t in lambda_H, u in U, stresses
// in eta_0 U / h. With `gap_particles` lattice rows across the gap and walls of
// ceil(r_c / spacing) rows, the box holds n = gap + 2 wall rows per side, spacing L0/n, so
//     h = gap / n,  U = Wi h,  eta_0 = Wi h^2 / Re,  eta_s = beta eta_0,  C3 = (1 - beta) eta_0
// (the polymer viscosity n kT lambda_H), c_s = U / Mach. The sound speed sets the fluid's
// compressibility (density changes of order Mach^2: 0.2% across the gap at Mach 0.1, 20 rows,
// Re = 0.1, Newtonian; the unidirectional flow itself compresses nothing) and also the stress
// of the particle structure: rows of particles sliding past each other feel a pressure stress
// periodic in their offset, of order c_s^2 times the kernel's aliasing error, against the
// viscous eta_0 U / h, so Re / Mach^2 must stay between about 1 and 10 (measured, 20 rows,
// r_c = 3 spacings, Newtonian: the steady wall stress 0.5% low at Re / Mach^2 = 1, 2.5% at 10,
// and the start-up profile 9% off at 100).
struct StartupCouette {
  int dimension = 2;
  std::size_t gap_particles = 20;  // lattice rows across the gap
  double cutoff_spacings = 3.0;    // r_c in lattice spacings (about 28 neighbours in 2D)
  double weissenberg = 1.0, reynolds = 0.1, beta = 1.0 / 9.0;
  double mach = 0.1;               // U / c_s
  std::size_t dumbbells = 1;       // per fluid particle (0: Newtonian, needs beta = 1)
  double time_step_fraction = 0.5; // dt as a fraction of the stability limit
  std::uint32_t seed = 1;

  std::size_t wall_rows() const;
  std::size_t per_side() const { return gap_particles + 2 * wall_rows(); }
  double spacing() const { return 1.0 / static_cast<double>(per_side()); }
  double gap() const { return static_cast<double>(gap_particles) * spacing(); }  // h
  double wall_speed() const { return weissenberg * gap(); }                      // U
  double viscosity() const { return weissenberg * gap() * gap() / reynolds; }    // eta_0
};

struct FluidParticleParameters;
// The fluid of a start-up Couette flow: walls at rest (bottom) and at U (top), the fluid at rest
// on the exact lattice, stated viscous coefficients (no bulk viscosity), evolved density.
// Throws std::invalid_argument for a Newtonian fluid (no dumbbells) with beta != 1, or beta = 1
// with dumbbells.
FluidParticleParameters startup_couette_fluid(const StartupCouette& c);

// Throws std::invalid_argument naming the parameter: a thickness that is not a whole number of
// lattice spacings (a lattice row would straddle the wall plane: particles overlapping the wall),
// walls thinner than the kernel support r_c, fewer than 2 fluid rows, a shear rate (walls live
// in the plain periodic box), a placement disorder of half a spacing or more (a fluid particle
// could start closer than a quarter spacing to the wall plane), beta_max below 1.
void validate_walls(const WallParameters& w, std::size_t per_side, double cutoff, double shear_rate,
                    double placement_disorder);

class Walls {
 public:
  static constexpr int bottom = 0, top = 1;

  // Without walls (w.thickness = 0) every particle is fluid.
  Walls(const WallParameters& w, std::size_t per_side, int dimension, double length);

  bool enabled() const { return parameters_.enabled(); }
  std::size_t fluid_count() const { return fluid_; }
  std::size_t particle_count() const { return total_; }

  // The lattice site (indices along x, y, z) of particle slot i: without walls the slots run
  // x fastest, then y, then z; with walls x, then z, then y, the rows of y in the order fluid
  // rows, bottom wall rows, top wall rows, so that the fluid particles come first.
  std::array<std::size_t, 3> lattice_site(std::size_t i) const;

  // Which wall particle i belongs to: bottom, top, or -1 for a fluid particle.
  int wall_of(std::size_t i) const {
    if (i < fluid_) return -1;
    return i < fluid_ + (total_ - fluid_) / 2 ? bottom : top;
  }
  double speed(int wall) const { return wall == bottom ? parameters_.bottom_speed : parameters_.top_speed; }
  double plane(int wall) const { return wall == bottom ? plane_[0] : plane_[1]; }  // y of the wall plane
  double gap() const { return plane_[1] - plane_[0]; }                            // h
  double wall_length() const { return wall_length_; }  // L (2D) or L^2 (3D): the force's area

  // beta_ij - 1 for fluid particle at height y_fluid and a particle of `wall` at y_wall
  // (MFZ 1997): min(beta_max, 1 + d_B/d_A) - 1; beta_max - 1 once the fluid particle reaches
  // the plane.
  double extrapolation_excess(int wall, double y_fluid, double y_wall) const;

  // One fluid particle's share of the wall forces of a pass: the forces of its wall partners
  // on it, per wall (bottom x, y, z, top x, y, z), and its global id.
  struct Share {
    std::uint32_t particle;
    std::array<double, 6> force;
  };

  // The wall pass. For every fluid particle i (the first `fluid_rows` of the list, in id order)
  // within r_c of a wall, and every wall particle j in its row (in row order), pair(i, j, wall,
  // beta_ij - 1, force) adds the wall corrections to i's rates and returns in force[3] the
  // whole force of j on i. Summed per particle in that order into its share, and the shares
  // in id order into wall_force(): the fixed order that gives the same bits when the shares
  // of the bricks of a decomposed fluid are summed on one rank (sum_shares). ids: each local
  // particle's global id (null: the local index is the id).
  template <int D, class Pair>
  void apply(const NeighbourList<D>& list, const std::vector<double>& y, double cutoff, std::size_t fluid_rows,
             const std::uint32_t* ids, Pair&& pair) {
    shares_.clear();
    for (std::size_t i = 0; i < fluid_rows; ++i) {
      if (y[i] >= plane_[0] + cutoff && y[i] <= plane_[1] - cutoff) continue;
      Share share{ids ? ids[i] : static_cast<std::uint32_t>(i), {}};
      bool paired = false;
      const std::uint32_t* neighbours = list.begin(i);
      for (std::size_t k = 0; k < list.size(i); ++k) {
        const std::size_t j = neighbours[k];
        const int wall = wall_of(ids ? ids[j] : j);
        if (wall < 0) continue;
        double force[3] = {0.0, 0.0, 0.0};
        pair(i, j, wall, extrapolation_excess(wall, y[i], y[j]), force);
        for (int a = 0; a < 3; ++a) share.force[3 * wall + a] += force[a];
        paired = true;
      }
      if (paired) shares_.push_back(share);
    }
    force_ = sum_shares(shares_);
  }

  // The wall forces of shares in id order (bottom x, y, z, top x, y, z).
  static std::vector<double> sum_shares(const std::vector<Share>& shares) {
    std::vector<double> total(6, 0.0);
    for (const Share& s : shares)
      for (int c = 0; c < 6; ++c) total[c] += s.force[c];
    return total;
  }
  const std::vector<Share>& shares() const { return shares_; }

  // The force on the fluid from a wall (x, y, z) at the last pass, in rho0 L0^(D+1)/lambda_H^2.
  double wall_force(int wall, int a) const { return force_[3 * wall + a]; }
  // Both walls' forces as one array (checkpoints): bottom x, y, z, top x, y, z.
  const std::vector<double>& forces() const { return force_; }
  std::vector<double>& forces() { return force_; }

 private:
  WallParameters parameters_;
  std::size_t per_side_ = 0, layers_ = 0;
  int dimension_ = 2;
  std::size_t fluid_ = 0, total_ = 0;
  std::array<double, 2> plane_ = {0.0, 0.0};
  double wall_length_ = 0.0;
  std::vector<double> force_ = std::vector<double>(6, 0.0);
  std::vector<Share> shares_;  // of the last pass, in id order
};

}  // namespace qflow::particles
