// Solid walls (particles/walls.h): start-up planar Couette flow through the fluid particles
// against the exact series (continuum/startup_reference.h), the steady wall stress and no slip,
// the momentum balance with the wall forces, and the refusal of walls the model cannot run.
// The Newtonian runs use Re = 0.01 at Mach 0.1 (Re / Mach^2 = 1, walls.h: the stress of the
// particle structure stays well below the viscous one); times are in h^2 / nu there, so the
// reference is the Newtonian one (beta = 1) with elasticity number E = 1 and t scaled.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "compare/method.h"
#include "compare/scene.h"
#include "continuum/startup_reference.h"
#include "particles/fluid.h"
#include "particles_support.h"

using namespace qflow::particles;
using qflow::compare::find_method;
using qflow::compare::load_scene;
using qflow::compare::Scene;
using qflow::compare::SceneError;
using qflow::continuum::StartupCouetteReference;

namespace {

// y / h of fluid particle i.
double gap_height(const FluidParticles& f, std::size_t i, const StartupCouette& c) {
  return (f.position(i, 1) - f.parameters().walls.thickness) / c.gap();
}

}  // namespace

#ifndef QFLOW_LONG_TESTS

namespace {

StartupCouette newtonian(std::size_t gap) {
  StartupCouette c;
  c.gap_particles = gap;
  c.beta = 1.0;
  c.dumbbells = 0;
  c.reynolds = 0.01;
  return c;
}

// The diffusion time h^2 / nu of the Newtonian flow, in lambda_H (= Re / Wi).
double diffusion_time(const StartupCouette& c) { return c.reynolds / c.weissenberg; }

// The largest and the rms deviation of u / U over every fluid particle from the exact u(y, t).
std::pair<double, double> profile_error(const FluidParticles& f, const StartupCouette& c,
                                        const StartupCouetteReference& exact, double t_reduced) {
  double largest = 0.0, squares = 0.0;
  for (std::size_t i = 0; i < f.fluid_particles(); ++i) {
    const double e = f.velocity(i, 0) / c.wall_speed() - exact.velocity(gap_height(f, i, c), t_reduced);
    largest = std::max(largest, std::abs(e));
    squares += e * e;
  }
  return {largest, std::sqrt(squares / static_cast<double>(f.fluid_particles()))};
}

// The start-up errors at t = 0.02, 0.05, 0.1, 0.2 h^2/nu (the profile far from linear): the
// largest deviation at each time.
std::vector<double> startup_errors(std::size_t gap) {
  const StartupCouette c = newtonian(gap);
  auto f = FluidParticles::create(startup_couette_fluid(c));
  const StartupCouetteReference exact(1.0, 1.0);
  std::vector<double> errors;
  for (double t : {0.02, 0.05, 0.1, 0.2}) {
    while (f->time() < t * diffusion_time(c) - 1e-9 * f->parameters().dt) f->step();
    errors.push_back(profile_error(*f, c, exact, f->time() / diffusion_time(c)).first);
  }
  return errors;
}

}  // namespace

// 20 rows across the gap: u(y, t) within 2% of U at every fluid particle through the start-up.
// Measured: 0.81%, 0.39%, 0.26%, 0.17% at t = 0.02, 0.05, 0.1, 0.2 h^2/nu.
TEST(Walls, NewtonianStartupFollowsTheExactSeries) {
  const std::vector<double> errors = startup_errors(20);
  for (std::size_t k = 0; k < errors.size(); ++k) EXPECT_LT(errors[k], 0.02) << "time " << k;
}

// The error converges with the rows across the gap, 10, 20, 40: the largest deviation at the
// earliest time (t = 0.02 h^2/nu, the steepest profile) falls as about n^-1.5 to n^-2
// (measured 3.2%, 0.81%, 0.29%); at later times the profile is smooth and the error at 40 rows
// reaches the floor of the compressibility and of the particle structure (about 0.1%).
TEST(Walls, NewtonianStartupConvergesWithResolution) {
  const double coarse = startup_errors(10).front(), medium = startup_errors(20).front(),
               fine = startup_errors(40).front();
  const double rate_coarse = std::log2(coarse / medium), rate_fine = std::log2(medium / fine);
  EXPECT_GT(rate_coarse, 1.5) << coarse << " " << medium;
  EXPECT_GT(rate_fine, 1.2) << medium << " " << fine;
}

// Steady Couette flow (after 1 h^2/nu, the slowest mode down by e^-pi^2): the wall shear stress,
// block-averaged over [1, 2] h^2/nu at both walls, gives eta within 2% (measured 0.995); the
// profile of the fluid rows, fitted by a line and continued to the wall planes, gives u = 0 and
// u = U there within 1% of U (no slip).
TEST(Walls, SteadyNewtonianCouetteGivesTheViscosityAndNoSlip) {
  const StartupCouette c = newtonian(20);
  const FluidParticleParameters p = startup_couette_fluid(c);
  auto f = FluidParticles::create(p);
  const double stress_unit = c.viscosity() * c.wall_speed() / c.gap();  // eta U / h
  std::vector<double> bottom, top;
  while (f->time() < 2.0 * diffusion_time(c)) {
    f->step();
    if (f->time() > diffusion_time(c) && f->steps_taken() % 10 == 0) {
      bottom.push_back(-f->wall_force(Walls::bottom, 0) / stress_unit);  // the wall holds the fluid back
      top.push_back(f->wall_force(Walls::top, 0) / stress_unit);
    }
  }
  for (const auto& samples : {bottom, top}) {
    const auto [stress, se] = qflow::particles::testing::block_mean(samples, 10);
    EXPECT_NEAR(stress, 1.0, 0.02) << "SE " << se;
  }
  // Least-squares line u = a + b y through every fluid particle.
  double n = 0, sy = 0, su = 0, syy = 0, syu = 0;
  for (std::size_t i = 0; i < f->fluid_particles(); ++i) {
    const double y = gap_height(*f, i, c), u = f->velocity(i, 0) / c.wall_speed();
    n += 1;
    sy += y;
    su += u;
    syy += y * y;
    syu += y * u;
  }
  const double slope = (n * syu - sy * su) / (n * syy - sy * sy), intercept = (su - slope * sy) / n;
  EXPECT_NEAR(intercept, 0.0, 0.01);
  EXPECT_NEAR(intercept + slope, 1.0, 0.01);
}

// In the linear profile u = U y/h every fluid particle, next to a wall too, sees the gradient
// U/h in the Eq. 28 gradient that advects its Q (the wall particles' extrapolated velocity);
// the wall particles themselves have no rates. Measured at 10 rows: mean 0.998 U/h (the
// lattice's normalisation), spread between particles below 1e-5; without the extrapolation
// (beta_max = 1) 0.925 and 12%, with the MFZ cap 1.5 0.956 and 8%.
TEST(Walls, ElongationVectorsNearTheWallSeeTheProfilesGradient) {
  StartupCouette c = newtonian(10);
  auto f = FluidParticles::create(startup_couette_fluid(c));
  for (std::size_t i = 0; i < f->fluid_particles(); ++i)
    f->set_velocity(i, 0, c.wall_speed() * gap_height(*f, i, c));
  f->refresh();
  const FluidMoments m = f->moments();
  const double rate = c.wall_speed() / c.gap();
  EXPECT_NEAR(m.velocity_gradient(1, 0) / rate, 1.0, 5e-3);  // (grad v)_yx = d_y v_x
  EXPECT_LT(m.shear_gradient_spread / rate, 5e-3);
}

// The fluid momentum changes only by the impulse of the wall forces: over kick-drift-kick
// steps the impulse of a step is dt (F^n + F^(n+1)) / 2. Oldroyd-B with 4 dumbbells per
// particle (pressure, mirrored polymer stress and extrapolated viscous force all at work),
// 200 steps from the start-up; the difference is round-off of the pair sums, about 1e-16 of the
// pressure forces per particle (the wall's y-force is the fluid's whole pressure, 1e4 times
// its x-force).
TEST(Walls, FluidMomentumChangesByTheImpulseOfTheWallForces) {
  StartupCouette c;
  c.gap_particles = 10;
  c.dumbbells = 4;
  auto f = FluidParticles::create(startup_couette_fluid(c));
  const double dt = f->parameters().dt;
  auto wall_total = [&](int a) { return f->wall_force(Walls::bottom, a) + f->wall_force(Walls::top, a); };
  const Eigen::Vector3d start = f->moments().momentum;
  double impulse[2] = {0.0, 0.0}, scale[2] = {0.0, 0.0};
  for (int n = 0; n < 200; ++n) {
    double before[2] = {wall_total(0), wall_total(1)};
    f->step();
    for (int a = 0; a < 2; ++a) {
      impulse[a] += 0.5 * dt * (before[a] + wall_total(a));
      scale[a] += 0.5 * dt * (std::abs(f->wall_force(Walls::bottom, a)) + std::abs(f->wall_force(Walls::top, a)));
    }
  }
  const Eigen::Vector3d change = f->moments().momentum - start;
  EXPECT_GT(std::abs(impulse[0]), 1e-3 * scale[0]);  // the walls did drive the fluid
  for (int a = 0; a < 2; ++a) EXPECT_NEAR(change[a], impulse[a], 1e-12 * scale[a]) << "component " << a;
}

// The same bits at 1 and 2 threads (the wall pass runs in a fixed order), and a fluid restored
// from a checkpoint continues bit for bit, wall forces included.
TEST(Walls, SameBitsAtAnyThreadCountAndAfterARestore) {
  StartupCouette c;
  c.gap_particles = 10;
  c.dumbbells = 2;
  const FluidParticleParameters p = startup_couette_fluid(c);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    auto f = FluidParticles::create(p);
    for (int n = 0; n < 40; ++n) f->step();
    return f;
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(1);
  for (std::size_t i = 0; i < one->particles(); ++i)
    for (int a = 0; a < 2; ++a) ASSERT_EQ(one->velocity(i, a), two->velocity(i, a)) << i;
  EXPECT_EQ(one->wall_force(Walls::bottom, 0), two->wall_force(Walls::bottom, 0));

  auto restored = FluidParticles::create(p);
  restored->restore(one->checkpoint());
  auto continued = run(1);
  for (int n = 0; n < 40; ++n) {
    continued->step();
    restored->step();
  }
  for (std::size_t i = 0; i < continued->particles(); ++i)
    ASSERT_EQ(continued->velocity(i, 0), restored->velocity(i, 0)) << i;
  EXPECT_EQ(continued->wall_force(Walls::top, 0), restored->wall_force(Walls::top, 0));
}

// Bad input, refused with std::invalid_argument naming the parameter.
TEST(Walls, RefusesWallsTheModelCannotRun) {
  FluidParticleParameters p = startup_couette_fluid(newtonian(10));
  auto refused = [](FluidParticleParameters q, const char* words) {
    try {
      validate(q);
      ADD_FAILURE() << "accepted: " << words;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
    }
  };
  FluidParticleParameters thin = p;  // 2 rows of 1/16 against r_c = 3/16
  thin.walls.thickness = 2.0 / 16.0;
  refused(thin, "thinner than the kernel support");
  FluidParticleParameters straddling = p;  // 3.5 rows
  straddling.walls.thickness = 3.5 / 16.0;
  refused(straddling, "overlapping the wall");
  FluidParticleParameters sheared = p;
  sheared.shear_rate = 1.0;
  refused(sheared, "shear rate");
  FluidParticleParameters jittered = p;
  jittered.placement_disorder = 0.6;
  refused(jittered, "placement disorder");
  FluidParticleParameters closed = p;  // 16 rows, 7 per wall: 2 fluid rows left is the least
  closed.walls.thickness = 7.5 / 16.0;
  refused(closed, "lattice spacings");
  closed.walls.thickness = 8.0 / 16.0;
  refused(closed, "fluid rows");
  EXPECT_NO_THROW(validate(p));
}

namespace {

// The small start-up scene: 10 rows, 2 realisations of 4 dumbbells per particle, 0.12 lambda_H.
const std::vector<std::string> small_scene = {"sph.gap_particles=10", "sph.bins=5", "couette.realisations=2", "polymer.dumbbells=4",
                                              "time.dt=6e-4", "time.steps=200", "statistics.discard=0.06"};

std::string scene_refusal(std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(), small_scene.begin(), small_scene.end());
  try {
    find_method("sph").build(load_scene("startup-couette-sph", overrides));
  } catch (const SceneError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

// The sph method on flow.type = "startup-couette": the grid methods' observables with their
// exact references (u(h/2, t) and the still wall's stress of the Oldroyd-B start-up), the wall
// stress measured from the wall force, and refusals naming the key.
TEST(WallsScene, SphStartupCouetteHasTheGridObservables) {
  const Scene scene = load_scene("startup-couette-sph", small_scene);
  auto method = find_method("sph").build(scene);
  const std::vector<std::string> expected{"u_mid", "wall_shear_stress", "u_mid_std"};
  ASSERT_EQ(method->observable_names(), expected);
  for (int n = 0; n < 200; ++n) method->step();
  std::vector<double> values;
  method->observe(values);
  EXPECT_FALSE(method->instability());
  const StartupCouetteReference exact(scene.couette.beta, scene.couette.weissenberg / scene.couette.reynolds);
  EXPECT_DOUBLE_EQ(*method->reference_at(0, method->time()), exact.velocity(0.5, method->time()));
  EXPECT_DOUBLE_EQ(*method->reference_at(1, method->time()), exact.shear_stress(0.0, method->time()));
  // At t = 0.12 lambda_H: u(h/2) = 0.44 and the wall stress 0.12 (exact); two realisations of
  // 40 particles about mid-gap, 4 dumbbells each: a few hundredths of noise.
  EXPECT_NEAR(values[0], exact.velocity(0.5, method->time()), 0.1);
  EXPECT_NEAR(values[1], exact.shear_stress(0.0, method->time()), 0.1);
  EXPECT_GT(values[2], 0.0);  // the realisations differ
}

TEST(WallsScene, SphStartupCouetteRefusesBadInput) {
  EXPECT_NE(scene_refusal({"time.dt=0.01"}).find("scene key 'time.dt'"), std::string::npos);
  EXPECT_NE(scene_refusal({"sph.bins=3"}).find("scene key 'sph.bins'"), std::string::npos);
  EXPECT_NE(scene_refusal({"sph.bins=10"}).find("an even number of lattice rows per bin"), std::string::npos);
  EXPECT_NE(scene_refusal({"couette.beta=1.0"}).find("couette.beta"), std::string::npos);
  EXPECT_NE(scene_refusal({"sph.cutoff_spacings=1.5", "time.dt=1e-4", "time.steps=2000"}).find("at least 20 are needed"), std::string::npos);
  EXPECT_NE(scene_refusal({"polymer.spring=\"fene\""}).find("Hookean"), std::string::npos);
  EXPECT_THROW(load_scene("startup-couette-sph", {"sph.mach=0"}), SceneError);
  // startup-couette runs sph beside the grid methods: without it in compare.methods the file's
  // sph keys are left out, and one given with --set is refused.
  EXPECT_EQ(load_scene("startup-couette", {"compare.methods=[\"bcf\"]"}).to_toml().find("[sph]"), std::string::npos);
  EXPECT_THROW(load_scene("startup-couette", {"compare.methods=[\"bcf\"]", "sph.gap_particles=10"}), SceneError);
}

// A held-out run, `qflow run startup-couette-sph --set polymer.dumbbells=1`, stops at
// t = 0.768 lambda_H: "fluid particle 10 entered a wall". One Q per particle carries one
// dumbbell's stress, C3 (Q Q - I) with |Q Q - I| of order 1 at Wi = 1: normal stresses that
// fluctuate by about (1 - beta) eta_0 / lambda = 5.3 rho0 L0^2/lambda^2 particle to particle, and
// what holds a fluid particle off the wall is the pressure C5 rho = (U / Mach)^2 = 59 at
// Mach 0.1. At Mach 0.05 the barrier is four times higher (237) and the run goes through (to
// t = 3 lambda_H, README.md); 16 dumbbells per particle cut the fluctuations by 4 instead.
// Checked to t = 0.8: the stop, with its message, at Mach 0.1, and none at Mach 0.05.
TEST(WallsScene, OneQPerParticleNeedsTheHigherPressureBarrierOfMachOneTwentieth) {
  auto stop = [](const std::string& mach) -> std::string {
    const Scene scene = load_scene("startup-couette-sph", {"polymer.dumbbells=1", "sph.mach=" + mach});
    auto method = find_method("sph").build(scene);
    while (method->time() < 0.8) {
      method->step();
      if (const std::optional<std::string> why = method->instability()) return *why;
    }
    return "";
  };
  EXPECT_NE(stop("0.1").find("entered a wall"), std::string::npos);
  EXPECT_EQ(stop("0.05"), "");
}

#else  // QFLOW_LONG_TESTS

// Oldroyd-B start-up of the grid scene (startup-couette: beta = 1/9, Wi = 1, Re = 0.1, E = 10),
// 20 rows across, 16 Hookean dumbbells per fluid particle (Model A), 8 realisations (seeds
// 1-8): u(h/2, t), the mean v_x of the two rows about mid-gap, against the exact start-up at
// t = 0.1, 0.25 (the overshoot), 0.5, 1 and 1.5 lambda_H, within 4 standard errors of the mean
// over the realisations; and the overshoot present: u(h/2) at 0.25 above its value at 1.5 by
// more than 4 combined standard errors.
TEST(WallsLong, OldroydBStartupFollowsTheExactReference) {
  StartupCouette c;
  c.gap_particles = 20;
  c.dumbbells = 16;
  const StartupCouetteReference exact(c.beta, c.weissenberg / c.reynolds);
  const std::vector<double> times = {0.1, 0.25, 0.5, 1.0, 1.5};
  const std::size_t realisations = 8;
  std::vector<std::vector<double>> u(times.size());
  for (std::size_t r = 0; r < realisations; ++r) {
    c.seed = static_cast<std::uint32_t>(r + 1);
    auto f = FluidParticles::create(startup_couette_fluid(c));
    for (std::size_t k = 0; k < times.size(); ++k) {
      while (f->time() < times[k] - 0.5 * f->parameters().dt) f->step();
      double sum = 0.0, count = 0.0;
      for (std::size_t i = 0; i < f->fluid_particles(); ++i) {
        if (std::abs(gap_height(*f, i, c) - 0.5) >= 0.05) continue;
        sum += f->velocity(i, 0);
        count += 1.0;
      }
      u[k].push_back(sum / (count * c.wall_speed()));
    }
  }
  std::vector<double> mean(times.size()), se(times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    double s = 0.0, s2 = 0.0;
    for (double x : u[k]) s += x;
    mean[k] = s / realisations;
    for (double x : u[k]) s2 += (x - mean[k]) * (x - mean[k]);
    se[k] = std::sqrt(s2 / (realisations - 1) / realisations);
    const double reference = exact.velocity(0.5, times[k]);
    std::printf("t = %.2f: u(h/2) = %.4f +- %.4f, exact %.4f\n", times[k], mean[k], se[k], reference);
    EXPECT_NEAR(mean[k], reference, 4.0 * se[k]) << "t = " << times[k] << ": " << mean[k] << " +- " << se[k]
                                                  << ", exact " << reference;
  }
  EXPECT_GT(mean[1] - mean[4], 4.0 * std::hypot(se[1], se[4])) << "no overshoot: " << mean[1] << " " << mean[4];
}

#endif  // QFLOW_LONG_TESTS
