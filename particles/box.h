#pragma once
// The simulation box (MODEL.md section 5, "Lees–Edwards boundary conditions"): a cube of side
// L, periodic in every direction; with a shear rate gdot != 0 the images above (below) the box
// move along x at +gdot L (-gdot L) and are shifted by the accumulated offset
// gdot L t (mod L). A particle leaving through the top re-enters at the bottom shifted back by
// the offset, its v_x reduced by gdot L (and the reverse through the bottom). With gdot = 0
// this is the plain periodic box. x is the flow direction, y the gradient direction.
#include <cmath>

namespace qflow::particles {

struct Box {
  double length = 1.0;      // L, in L0
  double shear_rate = 0.0;  // gdot, in 1/lambda_H (0: periodic box)
  double offset = 0.0;      // x-shift of the image above, in [0, L)

  double boundary_speed() const { return shear_rate * length; }  // gdot L

  // The offset after a time dt (kept in [0, L) so that it never loses precision).
  void advance(double dt) {
    offset += boundary_speed() * dt;
    offset -= length * std::floor(offset / length);
    if (offset >= length) offset -= length;
  }

  // The nearest image of a pair separation r_i - r_j and velocity difference v_i - v_j: the
  // y image first (it moves the x coordinate by the offset and v_x by gdot L), then x and z.
  // Exactly antisymmetric: swapping i and j negates every output bit for bit, which is what
  // makes the pair sums conserve momentum to round-off.
  template <int D>
  void nearest_image(double* dr, double& dvx) const {
    const double half = 0.5 * length;
    const double ky = static_cast<double>(dr[1] > half) - static_cast<double>(dr[1] < -half);
    dr[1] -= ky * length;
    dr[0] -= ky * offset;
    dvx -= ky * boundary_speed();
    // |dr_x| may reach 2L after the shift; times 1/L, not over L: the reciprocal is loop
    // invariant in the pair loops, a division per pair is not.
    dr[0] -= length * std::nearbyint(dr[0] * (1.0 / length));
    if constexpr (D == 3)
      dr[2] -= length * (static_cast<double>(dr[2] > half) - static_cast<double>(dr[2] < -half));
  }
};

}  // namespace qflow::particles
