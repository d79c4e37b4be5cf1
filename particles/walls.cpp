#include "particles/walls.h"

#include "particles/fluid.h"
#include "particles/refusal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace qflow::particles {

namespace {

using detail::number;
using detail::refuse;

// The number of lattice rows in a wall of thickness w, or -1 if w is not a whole number of
// spacings L/n (to 1e-9 of a spacing).
long wall_rows(double thickness, std::size_t per_side) {
  const double rows = thickness * static_cast<double>(per_side);  // L = 1
  const double whole = std::round(rows);
  return std::abs(rows - whole) <= 1e-9 * std::max(1.0, whole) ? static_cast<long>(whole) : -1;
}

}  // namespace

void validate_walls(const WallParameters& w, std::size_t per_side, double cutoff, double shear_rate,
                    double placement_disorder) {
  if (!w.enabled()) {
    if (w.thickness < 0.0 || !std::isfinite(w.thickness))
      refuse("wall thickness = " + number(w.thickness) + " L0: must be >= 0 (0: no walls)");
    return;
  }
  const double spacing = 1.0 / static_cast<double>(per_side);
  const long rows = wall_rows(w.thickness, per_side);
  if (rows < 0) {
    refuse("wall thickness = " + number(w.thickness) + " L0 is not a whole number of lattice spacings (" +
           number(spacing) + " L0 at " + number(static_cast<double>(per_side)) +
           " particles per side): a lattice row would straddle the wall plane, particles overlapping the wall");
  }
  if (w.thickness < cutoff * (1.0 - 1e-12)) {
    refuse("wall thickness = " + number(w.thickness) + " L0 is thinner than the kernel support r_c = " +
           number(cutoff) + " L0: a fluid particle at the wall would miss part of its neighbours (and pairs "
           "would cross the periodic y boundary); use at least " +
           number(std::ceil(cutoff / spacing - 1e-9)) + " lattice rows");
  }
  if (static_cast<long>(per_side) - 2 * rows < 2) {
    refuse("wall thickness = " + number(w.thickness) + " L0 leaves " +
           number(static_cast<double>(static_cast<long>(per_side) - 2 * rows)) +
           " fluid rows between the walls of a box of " + number(static_cast<double>(per_side)) +
           " rows: at least 2 are needed");
  }
  if (shear_rate != 0.0)
    refuse("shear rate = " + number(shear_rate) + " with walls: the walls live in the plain periodic box "
           "(shear rate 0); the wall speeds drive the flow");
  if (!(placement_disorder < 0.5))
    refuse("placement disorder = " + number(placement_disorder) + " spacings with walls: must be below 0.5 "
           "(a fluid particle could start within a quarter spacing of a wall plane)");
  if (!(w.beta_max >= 1.0) || !std::isfinite(w.beta_max))
    refuse("wall beta_max = " + number(w.beta_max) + ": the extrapolation factor cap must be >= 1");
  if (!std::isfinite(w.bottom_speed) || !std::isfinite(w.top_speed)) refuse("wall speeds must be finite");
}

std::size_t StartupCouette::wall_rows() const {
  return static_cast<std::size_t>(std::ceil(cutoff_spacings - 1e-9));
}

FluidParticleParameters startup_couette_fluid(const StartupCouette& c) {
  if ((c.dumbbells == 0) != (c.beta == 1.0))
    refuse("start-up Couette: beta = " + number(c.beta) + " with " + number(static_cast<double>(c.dumbbells)) +
           " dumbbells per particle: a Newtonian fluid (no dumbbells) has beta = 1, a polymer solution beta < 1");
  if (!(c.mach > 0.0) || !(c.reynolds > 0.0) || !(c.weissenberg > 0.0) || !(c.cutoff_spacings > 0.0))
    refuse("start-up Couette: Mach, Re, Wi and the cut-off must be positive");
  FluidParticleParameters p;
  p.dimension = c.dimension;
  p.particles_per_side = c.per_side();
  p.placement_disorder = 0.0;
  p.cutoff = c.cutoff_spacings * c.spacing();
  p.dumbbells = c.dumbbells;
  const double eta = c.viscosity();
  p.viscous = stated_viscous_coefficients(c.dimension, c.beta * eta, 0.0);
  p.polymer_stress_scale = (1.0 - c.beta) * eta;
  p.sound_speed_squared = (c.wall_speed() / c.mach) * (c.wall_speed() / c.mach);
  p.walls.thickness = static_cast<double>(c.wall_rows()) * c.spacing();
  p.walls.top_speed = c.wall_speed();
  p.seed = c.seed;
  p.dt = c.time_step_fraction * time_step_limits(p).limit();
  return p;
}

Walls::Walls(const WallParameters& w, std::size_t per_side, int dimension, double length)
    : parameters_(w), per_side_(per_side), dimension_(dimension) {
  total_ = 1;
  for (int a = 0; a < dimension; ++a) total_ *= per_side;
  layers_ = w.enabled() ? static_cast<std::size_t>(wall_rows(w.thickness, per_side)) : 0;
  fluid_ = total_ / per_side * (per_side - 2 * layers_);
  const double spacing = length / static_cast<double>(per_side);
  plane_ = {static_cast<double>(layers_) * spacing, length - static_cast<double>(layers_) * spacing};
  wall_length_ = dimension == 2 ? length : length * length;
}

std::array<std::size_t, 3> Walls::lattice_site(std::size_t i) const {
  const std::size_t n = per_side_;
  std::array<std::size_t, 3> site = {0, 0, 0};
  if (!enabled()) {
    for (int a = 0; a < dimension_; ++a, i /= n) site[a] = i % n;
    return site;
  }
  site[0] = i % n;
  i /= n;
  if (dimension_ == 3) {
    site[2] = i % n;
    i /= n;
  }
  const std::size_t fluid_rows = n - 2 * layers_;  // slot rows: fluid, bottom wall, top wall
  if (i < fluid_rows) site[1] = layers_ + i;
  else if (i < fluid_rows + layers_) site[1] = i - fluid_rows;
  else site[1] = i;
  return site;
}

double Walls::extrapolation_excess(int wall, double y_fluid, double y_wall) const {
  const double p = plane(wall);
  const double fluid_distance = wall == bottom ? y_fluid - p : p - y_fluid;  // d_A
  const double wall_distance = wall == bottom ? p - y_wall : y_wall - p;     // d_B
  if (!(fluid_distance > 0.0)) return parameters_.beta_max - 1.0;
  return std::min(parameters_.beta_max, 1.0 + wall_distance / fluid_distance) - 1.0;
}

}  // namespace qflow::particles
