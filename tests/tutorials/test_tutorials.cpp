// The tutorials' claims (tutorials/step-N/README.md): each page states its numbers in a
// "Claims" table, `| id | value ± standard error | ... |`. This test reruns the step's scenes
// (deterministic: the same seeds give the same numbers), checks that every stated number is
// what the code produces now, to the digits the page prints, and checks the physics the page
// draws from them, with tolerances from the estimators' standard errors. A page whose claim no
// longer holds fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <string>

#include "compare/comparison.h"
#include "compare/runner.h"
#include "compare/scene.h"
#include "support/stated_claims.h"
#include "support/variant_records.h"

namespace qflow::compare {
namespace {

namespace fs = std::filesystem;

const fs::path tutorials = fs::path(QFLOW_SOURCE_DIR) / "tutorials";

// Each page's Claims table, and the check of a stated number (support/stated_claims.h).
using qflow::testing::expect_stated;
using qflow::testing::Measured;
using qflow::testing::over_seeds;
using qflow::testing::percent_excess;
using qflow::testing::variant_of;
using qflow::testing::stated_claims;

RunRecord run(const std::string& scene, const std::vector<std::string>& overrides, const std::string& name) {
  const auto directory = fs::temp_directory_path() / ("qflow-tutorial-" + name);
  fs::remove_all(directory);
  RunRecord record = run_scene(load_scene((tutorials / scene).string(), overrides), {directory, 0, true});
  fs::remove_all(directory);
  EXPECT_EQ(record.status, "ok") << scene;
  return record;
}

Measured observable(const RunRecord& r, const std::string& name) {
  const ObservableResult* o = r.observable(name);
  EXPECT_NE(o, nullptr) << name;
  return o ? Measured{o->mean, o->standard_error} : Measured{NAN, NAN};
}

// The standard deviation over time of the ensemble-mean series of an observable in the
// steady window (t > discard), with its standard error from 8 blocks of the window.
Measured series_deviation(const RunRecord& r, const std::string& name, double discard) {
  const Series* s = nullptr;
  for (const auto& series : r.series)
    if (series.name == name) s = &series;
  EXPECT_NE(s, nullptr) << name;
  std::vector<double> window;
  for (std::size_t k = 0; k < s->time.size(); ++k)
    if (s->time[k] > discard) window.push_back(s->value[k]);
  auto deviation = [](const double* x, std::size_t n) {
    double mean = 0.0, squares = 0.0;
    for (std::size_t k = 0; k < n; ++k) mean += x[k] / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) squares += (x[k] - mean) * (x[k] - mean);
    return std::sqrt(squares / static_cast<double>(n - 1));
  };
  const std::size_t blocks = 8, size = window.size() / blocks;
  double sum = 0.0, squares = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const double d = deviation(window.data() + b * size, size);
    sum += d, squares += d * d;
  }
  const double mean = sum / blocks;
  const double spread = std::sqrt((squares / blocks - mean * mean) * blocks / (blocks - 1.0));
  return {deviation(window.data(), window.size()), spread / std::sqrt(static_cast<double>(blocks))};
}

// ---- step 1: dumbbells ------------------------------------------------------------------------

TEST(TutorialStep1, EulerMaruyamaBiasExactUpdateAndTheStressNoise) {
  const auto page = stated_claims(tutorials / "step-1" / "README.md");
  // At rest, dt = 0.2: the exact update samples the equilibrium; Euler-Maruyama's discrete
  // equilibrium is <Q^2>/<Q^2>_eq = 1/(1 - dt/4) (the variance of its AR(1) recursion).
  const Measured exact = observable(run("step-1/rest.toml", {}, "rest-exact"), "q2_ratio");
  const Measured euler = observable(run("step-1/rest.toml", {"polymer.integrator=\"euler\""}, "rest-euler"), "q2_ratio");
  expect_stated(page, "rest.exact.q2_ratio", exact);
  expect_stated(page, "rest.euler.q2_ratio", euler);
  EXPECT_NEAR(exact.value, 1.0, 4.0 * exact.error);
  EXPECT_NEAR(euler.value, 1.0 / (1.0 - 0.2 / 4.0), 4.0 * euler.error);
  EXPECT_GT(euler.value - 1.0, 4.0 * euler.error);  // the bias is seen beyond the noise

  // In shear at Wi = 1: the instantaneous stress of N dumbbells scatters by
  // C3 sqrt(Var(Qx Qy)/N), Var(Qx Qy) = Cxx Cyy + Cxy^2 = 3 + 1 = 4 for the steady Hookean
  // conformation (MODEL.md section 6); the time-averaged eta_p's standard error falls as N^-1/2.
  const double c3 = 4.142e-3;
  std::map<int, Measured> relative_stderr;
  for (int n : {1000, 16000}) {
    const RunRecord r = run("step-1/shear.toml", {"polymer.dumbbells=" + std::to_string(n)}, "shear");
    const Measured scatter = series_deviation(r, "tau_xy", 10.0);
    const Measured scatter_per_unit = {scatter.value / (c3 * 2.0 / std::sqrt(n)), scatter.error / (c3 * 2.0 / std::sqrt(n))};
    expect_stated(page, "shear.n" + std::to_string(n) + ".scatter_ratio", scatter_per_unit);
    EXPECT_NEAR(scatter_per_unit.value, 1.0, 4.0 * scatter_per_unit.error) << "N = " << n;
    const Measured eta = observable(r, "eta_p");
    relative_stderr[n] = {100.0 * eta.error / c3, 0.0};
    EXPECT_NEAR(eta.value, c3, 4.0 * eta.error) << "N = " << n;
  }
  // The autocorrelation standard errors are themselves uncertain by sqrt((2M + 1) / (2n)), 21%
  // here (n = 4000 samples, Sokal's window M of about 6 tau_int = 170 samples): the ratio of two
  // is 4 within 4 x 30%.
  const double ratio = relative_stderr[1000].value / relative_stderr[16000].value;
  std::printf("claim %-28s measured %.6g (relative stderr of eta_p: %.3g%% at N = 1000, %.3g%% at 16000)\n",
              "shear.stderr_ratio", ratio, relative_stderr[1000].value, relative_stderr[16000].value);
  const auto stated_ratio = page.find("shear.stderr_ratio");
  ASSERT_NE(stated_ratio, page.end());
  const qflow::testing::Stated& stated = stated_ratio->second.front();
  EXPECT_LE(std::abs(stated.value - ratio), 0.5 * std::pow(10.0, -stated.decimals) * (1 + 1e-9));
  EXPECT_NEAR(ratio, 4.0, 4.0 * 4.0 * std::sqrt(2.0) * std::sqrt(341.0 / 8000.0));
}

// ---- step 2: grids ----------------------------------------------------------------------------

TEST(TutorialStep2, BcfNoiseIsTheSameOnEveryGridAndConnffessitFallsWithTheCells) {
  const auto page = stated_claims(tutorials / "step-2" / "README.md");
  std::map<std::string, std::map<int, Measured>> noise;
  for (const std::string method : {"bcf", "connffessit"}) {
    for (int cells : {16, 64, 256}) {
      const RunRecord r = run("step-2/startup.toml",
                              {"method=\"" + method + "\"", "couette.cells=" + std::to_string(cells)}, "startup");
      const std::string id = method + ".cells" + std::to_string(cells);
      noise[method][cells] = observable(r, "u_mid_std_startup");
      expect_stated(page, id + ".u_mid_std", noise[method][cells]);
      if (cells == 16) {
        const Measured peak = observable(r, "u_mid_peak");
        expect_stated(page, id + ".u_mid_peak", peak);
        EXPECT_NEAR(peak.value, *r.observable("u_mid_peak")->reference, 4.0 * peak.error) << method;
      }
    }
  }
  auto within = [](Measured a, Measured b) { return std::abs(a.value - b.value) <= 4.0 * std::hypot(a.error, b.error); };
  // BCF: the same fields on every grid, the same noise.
  EXPECT_TRUE(within(noise["bcf"][16], noise["bcf"][64]));
  EXPECT_TRUE(within(noise["bcf"][16], noise["bcf"][256]));
  // CONNFFESSIT: noisier than BCF at equal N, and falling as the root of the cell number.
  EXPECT_GT(noise["connffessit"][16].value - noise["bcf"][16].value,
            4.0 * std::hypot(noise["connffessit"][16].error, noise["bcf"][16].error));
  const Measured a = noise["connffessit"][16], b = noise["connffessit"][256];
  const double ratio = a.value / b.value, ratio_error = ratio * std::hypot(a.error / a.value, b.error / b.value);
  std::printf("connffessit u_mid_std 16 / 256 cells = %.3f +- %.3f (sqrt(16) = 4)\n", ratio, ratio_error);
  EXPECT_NEAR(ratio, 4.0, 4.0 * ratio_error);
  EXPECT_GT(ratio - 1.0, 4.0 * ratio_error);
}

Measured ratio_of(Measured a, Measured b) {
  const double r = a.value / b.value;
  return {r, r * std::hypot(a.error / a.value, b.error / b.value)};
}

// ---- step 3: fluid particles ---------------------------------------------------------------------

// Mean of (value - exact) of a series over t > discard: how far a run sits from its exact curve.
double excess_over_exact(const RunRecord& r, const std::string& name, double discard) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& s : r.series) {
    if (s.name != name) continue;
    EXPECT_EQ(s.reference.size(), s.value.size()) << name << " has no exact curve";
    for (std::size_t k = 0; k < s.time.size() && k < s.reference.size(); ++k)
      if (s.time[k] > discard) sum += s.value[k] - s.reference[k], ++n;
  }
  EXPECT_GT(n, 0u) << name;
  return sum / static_cast<double>(n);
}

TEST(TutorialStep3, TheParticlesGradientStretchesQBeyondTheImposedShear) {
  const auto page = stated_claims(tutorials / "step-3" / "README.md");
  const double rate = 1.25;
  std::map<std::string, std::map<std::string, std::vector<double>>> seen;
  for (const std::string gradient : {"local", "imposed"}) {
    for (int seed : {301, 302, 303}) {
      const RunRecord r = run("step-3/shear.toml",
                              {"sph.dumbbell_gradient=\"" + gradient + "\"", "seed=" + std::to_string(seed)}, "step3");
      auto& mine = seen[gradient];
      mine["q2_excess"].push_back(excess_over_exact(r, "q2_ratio", 3.0));
      mine["eta_p"].push_back(1e3 * observable(r, "eta_p").value);
      mine["gradient_spread"].push_back(observable(r, "shear_rate_spread").value / rate);
      mine["peculiar_velocity"].push_back(observable(r, "peculiar_velocity_rms").value / rate);  // L0 = 1
    }
  }
  std::map<std::string, std::map<std::string, Measured>> m;
  for (const auto& [gradient, observables] : seen)
    for (const auto& [o, values] : observables) {
      m[gradient][o] = over_seeds(values);
      expect_stated(page, gradient + "." + o, m[gradient][o]);
    }
  // The imposed gradient: the dumbbells follow the exact start-up curve; Eq. 28's: they stretch
  // beyond it, by more than 4 standard errors, while the gradient itself scatters by more than
  // the shear rate (the particles' own motion, the same in both runs).
  EXPECT_NEAR(m["imposed"]["q2_excess"].value, 0.0, 4.0 * m["imposed"]["q2_excess"].error);
  EXPECT_GT(m["local"]["q2_excess"].value, 4.0 * m["local"]["q2_excess"].error);
  EXPECT_GT(m["local"]["gradient_spread"].value - 1.0, 4.0 * m["local"]["gradient_spread"].error);
}

// ---- step 4: many dumbbells per particle -------------------------------------------------------

TEST(TutorialStep4, ParticleStressVarianceFallsAsOneOverNdAndOneQFeelsItsOwnStress) {
  const auto page = stated_claims(tutorials / "step-4" / "README.md");
  // Means over four seeds: the particles' arrangement, and so the mean of their Eq. 28
  // gradients, differs from seed to seed by more than one run's block errors show.
  const std::map<std::string, std::vector<std::string>> cases = {
      {"nd1", {"polymer.dumbbells=1"}},
      {"nd4", {"polymer.dumbbells=4"}},
      {"nd16", {"polymer.dumbbells=16"}},
      {"passive", {"polymer.dumbbells=1", "reduced.C3=1e-3"}}};
  std::map<std::string, Measured> q2, variance;
  std::map<std::string, double> reference;
  for (const auto& [name, overrides] : cases) {
    std::vector<double> q2_seen, variance_seen;
    for (int seed : {401, 402, 403, 404}) {
      auto with_seed = overrides;
      with_seed.push_back("seed=" + std::to_string(seed));
      const RunRecord r = run("step-4/shear.toml", with_seed, "step4");
      q2_seen.push_back(observable(r, "q2_ratio").value);
      variance_seen.push_back(observable(r, "tau_xy_particle_variance").value);
      reference[name] = *r.observable("tau_xy_particle_variance")->reference;
    }
    q2[name] = over_seeds(q2_seen);
    variance[name] = over_seeds(variance_seen);
    expect_stated(page, name + ".q2_ratio", q2[name]);
    expect_stated(page, name + ".stress_variance", variance[name]);
  }
  // Passive dumbbells (C3 = 1e-3) follow Hookean theory at Wi = 1: <Q^2>/<Q^2>_eq = 1 + Wi^2,
  // Var(tau_xy,i / C3) = (A_xx A_yy + A_xy^2) / N_d = 4 (MODEL.md section 6).
  EXPECT_NEAR(q2["passive"].value, 2.0, 4.0 * q2["passive"].error);
  EXPECT_NEAR(variance["passive"].value, reference["passive"], 4.0 * variance["passive"].error);
  // The variance falls as 1/N_d: 4 and 16 dumbbells give the same N_d Var within 4 standard
  // errors. With C3 = eta_s it stays below the passive value: a particle whose stress rises
  // lowers its own shear rate, which pulls the stress back (16 dumbbells, beyond 4 standard
  // errors).
  const Measured per_dumbbell4{4.0 * variance["nd4"].value, 4.0 * variance["nd4"].error};
  const Measured per_dumbbell16{16.0 * variance["nd16"].value, 16.0 * variance["nd16"].error};
  EXPECT_NEAR(per_dumbbell4.value, per_dumbbell16.value, 4.0 * std::hypot(per_dumbbell4.error, per_dumbbell16.error));
  EXPECT_NEAR(reference["nd16"], reference["passive"] / 16.0, 1e-12);
  EXPECT_GT(reference["nd16"] - variance["nd16"].value, 4.0 * variance["nd16"].error);
  // The same feedback lowers the mean <Q^2> at second order in the particle's fluctuation, so
  // as 1/N_d: one Q falls below theory (1 + Wi^2 = 2) beyond 4 standard errors.
  EXPECT_GT(2.0 - q2["nd1"].value, 4.0 * q2["nd1"].error);
}

// ---- step 5: the seed paper's closing claim ------------------------------------------------------

TEST(TutorialStep5, SharedNoiseCarriedByParticlesSmoothsTheStressDivergence) {
  const auto page = stated_claims(tutorials / "step-5" / "README.md");
  // Three fluids at the same particles, fields, steps and seeds: the polymer noise keyed per
  // particle or per field, and the solvent alone (C3 = 1e-6: its polymer force is 1e-5 of the
  // others', the particles' own motion without it).
  const std::map<std::string, std::vector<std::string>> cases = {
      {"independent", {"sph.dumbbell_noise=\"independent\""}},
      {"shared", {"sph.dumbbell_noise=\"shared\""}},
      {"solvent", {"reduced.C3=1e-6"}}};
  std::map<std::string, std::map<std::string, std::vector<double>>> seen;
  for (const auto& [name, overrides] : cases) {
    for (int seed : {501, 502, 503, 504, 505, 506}) {
      auto with_seed = overrides;
      with_seed.push_back("seed=" + std::to_string(seed));
      const RunRecord r = run("step-5/shear.toml", with_seed, "step5");
      for (const char* o : {"peculiar_velocity_rms", "polymer_force_rms", "eta_p"})
        seen[name][o].push_back(observable(r, o).value);
    }
  }
  std::map<std::string, std::map<std::string, Measured>> m;
  for (const auto& [name, observables] : seen)
    for (const auto& [o, values] : observables) m[name][o] = over_seeds(values);
  for (const std::string name : {"independent", "shared"}) {
    expect_stated(page, name + ".polymer_force_rms", m[name]["polymer_force_rms"]);
    expect_stated(page, name + ".eta_p", m[name]["eta_p"]);
  }
  for (const std::string name : {"independent", "shared", "solvent"})
    expect_stated(page, name + ".velocity_rms", m[name]["peculiar_velocity_rms"]);

  // The stress divergence: shared keying is smoother, by more than 4 standard errors.
  const Measured force_ratio = ratio_of(m["independent"]["polymer_force_rms"], m["shared"]["polymer_force_rms"]);
  expect_stated(page, "force_ratio", force_ratio);
  EXPECT_GT(force_ratio.value - 1.0, 4.0 * force_ratio.error);
  // The velocity: the polymer's share of the peculiar velocity variance, v'^2 - v'^2_solvent.
  auto excess = [&](const std::string& name) {
    const Measured v = m[name]["peculiar_velocity_rms"], s = m["solvent"]["peculiar_velocity_rms"];
    return Measured{1e6 * (v.value * v.value - s.value * s.value),
                    1e6 * 2.0 * std::hypot(v.value * v.error, s.value * s.error)};
  };
  expect_stated(page, "independent.polymer_velocity_variance", excess("independent"));
  expect_stated(page, "shared.polymer_velocity_variance", excess("shared"));
  EXPECT_GT(excess("independent").value, 4.0 * excess("independent").error);
  EXPECT_LT(std::abs(excess("shared").value), 4.0 * excess("shared").error);
  // The price of shared keying: the box-mean stress is as noisy as N_f dumbbells, not M N_f.
  EXPECT_GT(m["shared"]["eta_p"].error, 4.0 * m["independent"]["eta_p"].error);

  // Start-up Couette flow between particle walls: the noise of u(h/2) over 8 realisations, and
  // the mean wall shear stress over 2 < t < 3 against the Oldroyd-B solution's (the continuum
  // method on 64 cells over the same window).
  std::map<std::string, Measured> u_noise, wall_stress;
  for (const std::string name : {"independent", "shared"}) {
    const RunRecord r = run("step-5/couette.toml", {"sph.dumbbell_noise=\"" + name + "\""}, "step5-couette");
    u_noise[name] = observable(r, "u_mid_std");
    wall_stress[name] = observable(r, "wall_shear_stress");
    expect_stated(page, "couette." + name + ".u_mid_std", u_noise[name]);
    expect_stated(page, "couette." + name + ".wall_shear_stress", wall_stress[name]);
  }
  const auto directory = fs::temp_directory_path() / "qflow-tutorial-step5-continuum";
  const RunRecord exact = run_scene(load_scene("startup-couette", {"method=\"continuum\"", "couette.cells=64",
                                                                   "time.steps=300", "statistics.discard=2.0",
                                                                   "statistics.blocks=5"}),
                                    {directory, 0, true});
  fs::remove_all(directory);
  const double oldroyd_b = observable(exact, "wall_shear_stress").value;
  std::printf("Oldroyd-B wall shear stress over the window: %.4f\n", oldroyd_b);
  const Measured noise_ratio = ratio_of(u_noise["independent"], u_noise["shared"]);
  expect_stated(page, "couette.noise_ratio", noise_ratio);
  EXPECT_GT(noise_ratio.value - 1.0, 4.0 * noise_ratio.error);
  EXPECT_NEAR(wall_stress["shared"].value, oldroyd_b, 4.0 * wall_stress["shared"].error);
  EXPECT_GT(oldroyd_b - wall_stress["independent"].value, 4.0 * wall_stress["independent"].error);
}

// ---- step 6: why sheared SPH particles move by themselves ---------------------------------------

TEST(TutorialStep6, TheBackgroundPressureMovesTheShearedParticlesAndStretchesTheirDumbbells) {
  const auto page = stated_claims(tutorials / "step-6" / "README.md");
  // The page's comparison, as `qflow compare tutorials/step-6/shear.toml` runs it: six variants,
  // four replicas each (seeds 601 ...), whose scatter gives every standard error.
  const auto directory = fs::temp_directory_path() / "qflow-tutorial-step6";
  fs::remove_all(directory);
  ComparisonOptions options;
  options.directory = directory, options.threads = 1, options.quiet = true;
  const Comparison c = run_comparison((tutorials / "step-6" / "shear.toml").string(), {}, options);
  const double rate = 1.25, c3 = variant_of(c, "rest").groups.at("C3");
  std::map<std::string, Measured> velocity, gradient_error;
  for (const std::string name : {"rest", "solvent-pb1", "solvent-pb1_7", "solvent-pb0"}) {
    const RunRecord& r = variant_of(c, name);
    EXPECT_EQ(r.status, "ok") << name;
    velocity[name] = observable(r, "peculiar_velocity_rms");
    // With Q = 0 every particle carries tau = -C3 I, a uniform stress: the polymer force is C3
    // times the zeroth-order error sum_j (V_i^2 + V_j^2) grad W_ij per unit mass.
    const Measured f = observable(r, "polymer_force_rms");
    gradient_error[name] = {f.value / c3, f.error / c3};
    const std::string id = name == "rest" ? "rest" : "solvent." + name.substr(name.find('-') + 1);
    expect_stated(page, id + ".velocity_rms", velocity[name]);
    expect_stated(page, id + ".gradient_error", gradient_error[name]);
  }
  // The shear keeps the particles moving and disordered: v' and the zeroth-order error above
  // their values at rest; v' falls with the background, each step beyond 4 standard errors.
  EXPECT_GT(velocity["solvent-pb1"].value - velocity["rest"].value,
            4.0 * std::hypot(velocity["solvent-pb1"].error, velocity["rest"].error));
  EXPECT_GT(gradient_error["solvent-pb1"].value - gradient_error["rest"].value,
            4.0 * std::hypot(gradient_error["solvent-pb1"].error, gradient_error["rest"].error));
  for (const auto& [high, low] : {std::pair{"solvent-pb1", "solvent-pb1_7"}, {"solvent-pb1_7", "solvent-pb0"}})
    EXPECT_GT(velocity[high].value - velocity[low].value, 4.0 * std::hypot(velocity[high].error, velocity[low].error))
        << high << " against " << low;
  // v' ~ p_b^alpha between 1/7 and 1: alpha = ln(v'(1) / v'(1/7)) / ln 7.
  const Measured ratio = ratio_of(velocity["solvent-pb1"], velocity["solvent-pb1_7"]);
  expect_stated(page, "background_exponent", {std::log(ratio.value) / std::log(7.0), ratio.error / ratio.value / std::log(7.0)});

  // Where v'^2 lives at the paper's background (sph_velocity_spectrum.h), and how long the box's
  // shear wave keeps its amplitude: tau_int of its two amplitudes over the four replicas,
  // against the decay time 1 / (nu k^2) of a free wave.
  const RunRecord& paper = variant_of(c, "solvent-pb1");
  expect_stated(page, "solvent.pb1.binned_fraction", observable(paper, "binned_energy_fraction"));
  expect_stated(page, "solvent.pb1.box_mode_fraction", observable(paper, "box_mode_energy_fraction"));
  expect_stated(page, "solvent.pb1.shear_wave_fraction", observable(paper, "shear_wave_energy_fraction"));
  const std::vector<double> taus =
      qflow::testing::replica_tau_ints(directory, "solvent-pb1", {"shear_wave_velocity_cos", "shear_wave_velocity_sin"});
  const Measured correlation = over_seeds(taus);
  expect_stated(page, "solvent.pb1.shear_wave_correlation_time", correlation);
  const double viscous_time = paper.groups.at("shear_wave_viscous_time");
  std::printf("a free shear wave decays in 1 / (nu k^2) = %.4f lambda_H\n", viscous_time);
  EXPECT_GT(viscous_time - correlation.value, 4.0 * correlation.error);

  // The dumbbells, advected by their particle's Eq. 28 gradient: at the paper's background the
  // gradient scatters by nearly the shear rate and <Q^2> comes out high, beyond 4 standard
  // errors (psi_1 too, by 3 of them at this size and window; README.md's 2500 particles resolve
  // it); without a background the scatter falls 26-fold and both are on the exact values.
  std::map<std::string, std::map<std::string, Measured>> m;
  for (const std::string name : {"dumbbells-pb1", "dumbbells-pb0"}) {
    const RunRecord& r = variant_of(c, name);
    const Measured spread = observable(r, "shear_rate_spread");
    m[name]["gradient_spread"] = {spread.value / rate, spread.error / rate};
    m[name]["q2_excess"] = percent_excess(r, "q2_ratio");
    m[name]["psi1_excess"] = percent_excess(r, "psi1");
    for (const auto& [o, value] : m[name]) expect_stated(page, "dumbbells." + name.substr(name.find('-') + 1) + "." + o, value);
  }
  EXPECT_GT(m["dumbbells-pb1"]["q2_excess"].value, 4.0 * m["dumbbells-pb1"]["q2_excess"].error);
  EXPECT_LT(std::abs(m["dumbbells-pb0"]["q2_excess"].value), 4.0 * m["dumbbells-pb0"]["q2_excess"].error);
  EXPECT_LT(std::abs(m["dumbbells-pb0"]["psi1_excess"].value), 4.0 * m["dumbbells-pb0"]["psi1_excess"].error);
  EXPECT_GT(m["dumbbells-pb1"]["gradient_spread"].value - m["dumbbells-pb0"]["gradient_spread"].value,
            4.0 * std::hypot(m["dumbbells-pb1"]["gradient_spread"].error, m["dumbbells-pb0"]["gradient_spread"].error));
  fs::remove_all(directory);
}

}  // namespace
}  // namespace qflow::compare
