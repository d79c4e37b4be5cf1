// The scene schema. Each key is declared once: its dotted path, its meaning and units, when it
// applies, how it is read and checked, and how it is printed. Defaults are the initialisers
// of the Scene structs (scene.h). Keys are resolved in the order declared here, so a key's
// condition may depend on any key declared before it.
#include "compare/scene_schema.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "compare/method.h"
#include "compare/scene_key_kinds.h"

namespace qflow::compare::schema {
namespace {

constexpr double boltzmann = 1.380649e-23;  // k_B [J/K], exact in the 2019 SI

#define QFLOW_FIELD(member) [](Scene& s) -> auto& { return s.member; }

const Condition si{"units = \"si\"", [](const Scene& s) { return s.units == Units::si; }};
const Condition reduced{"units = \"reduced\"", [](const Scene& s) { return s.units == Units::reduced; }};
const Condition fene{"polymer.spring = \"fene\"",
                     [](const Scene& s) { return s.polymer.spring == polymer::SpringLaw::fene; }};
const Condition cohen{"polymer.spring = \"cohen\"",
                      [](const Scene& s) { return s.polymer.spring == polymer::SpringLaw::cohen; }};
const Condition shear{"flow.type = \"shear\"", [](const Scene& s) { return s.flow.type == FlowType::shear; }};
const Condition elongation{"flow.type = \"elongation\"",
                           [](const Scene& s) { return s.flow.type == FlowType::elongation; }};
const Condition gradient{"flow.type = \"gradient\"",
                         [](const Scene& s) { return s.flow.type == FlowType::gradient; }};
const Condition startup_couette{"flow.type = \"startup-couette\"",
                                [](const Scene& s) { return s.flow.type == FlowType::startup_couette; }};
const Condition hookean_rest{"flow.type = \"rest\" and polymer.spring = \"hookean\"", [](const Scene& s) {
  return s.flow.type == FlowType::rest && s.polymer.spring == polymer::SpringLaw::hookean;
}};
const Condition green_kubo_on{"green_kubo.max_lag > 0 (at rest, Hookean springs)", [](const Scene& s) {
  return s.flow.type == FlowType::rest && s.polymer.spring == polymer::SpringLaw::hookean && s.green_kubo.max_lag > 0.0;
}};

// The [sph] keys apply when the scene runs the sph method or compares it (they are declared
// after compare.methods, so both are known).
bool scene_uses_method(const Scene& s, const std::string& method) {
  return s.method == method ||
         std::find(s.compare.methods.begin(), s.compare.methods.end(), method) != s.compare.methods.end();
}
bool scene_uses_sph(const Scene& s) { return scene_uses_method(s, "sph"); }

Condition uses_method(const std::string& method) {
  return {"method = \"" + method + "\" or compare.methods lists \"" + method + "\"",
          [method](const Scene& s) { return scene_uses_method(s, method); }};
}

// A method's own settings in a comparison (comparison.cpp, method_overrides), read after
// compare.methods, on which they depend: compare.<method>.dt, its time step, and
// compare.<method>.set, assignments for its runs alone; compare.<method>.max_shear_rate, where
// its part of the sweep ends; compare.<method>.forms, its forms.
void add_method_settings_keys(std::vector<Key>& k, const std::string& method) {
  k.push_back(real_key("compare." + method + ".dt",
                       "time step of the " + method + " runs of a comparison [lambda_H] (0: time.dt); time.steps and "
                       "the sample, series, checkpoint and snapshot intervals are scaled by time.dt / this, so that "
                       "every method covers the same physical times",
                       [method](Scene& s) -> auto& { return s.compare.time_steps[method]; }, non_negative(),
                       uses_method(method)));
  k.push_back(text_list_key("compare." + method + ".set",
                            "assignments key=value (as --set) for the " + method + " runs of a comparison alone, "
                            "after the scene's and before the sweep's and the ladder's (time keys: compare." +
                                method + ".dt)",
                            [method](Scene& s) -> auto& { return s.compare.method_settings[method]; },
                            uses_method(method)));
  k.push_back(real_key("compare." + method + ".max_shear_rate",
                       "the highest shear rate of the comparison's sweep the " + method + " runs run at, in "
                       "1/lambda_H (0: every rate)",
                       [method](Scene& s) -> auto& { return s.compare.max_shear_rates[method]; }, non_negative(),
                       {"flow.type = \"shear\" and compare.methods lists \"" + method + "\"",
                        [method](const Scene& s) { return s.flow.type == FlowType::shear && scene_uses_method(s, method); }}));
  k.push_back(text_list_key("compare." + method + ".forms",
                            "forms of the " + method + " method, each \"name; key=value; ...\": its runs once per form "
                            "with those assignments (after compare." + method + ".set), in folders " + method +
                                "-NAME..., each drawn in the report as a method of its own (empty: one form)",
                            [method](Scene& s) -> auto& { return s.compare.method_forms[method]; },
                            uses_method(method)));
}
const Condition weissenberg_flow{
    "flow.type = \"shear\", \"elongation\" or \"startup-couette\"", [](const Scene& s) {
      return s.flow.type == FlowType::shear || s.flow.type == FlowType::elongation ||
             s.flow.type == FlowType::startup_couette;
    }};
const Condition uses_sph{"method = \"sph\" or compare.methods lists \"sph\"", scene_uses_sph};
const Condition uses_sph_walls{
    "the sph method with flow.type = \"startup-couette\"",
    [](const Scene& s) { return scene_uses_sph(s) && s.flow.type == FlowType::startup_couette; }};
const Condition uses_sph_stated_viscosity{
    "sph.viscous = \"stated\" (with the sph method)",
    [](const Scene& s) { return scene_uses_sph(s) && s.sph.viscous == SphViscous::stated; }};
const Condition uses_sph_relative_pressure{
    "sph.pressure = \"relative\" (with the sph method)",
    [](const Scene& s) { return scene_uses_sph(s) && s.sph.pressure == SphPressure::relative; }};
// The thermal model (sph.energy) runs in the periodic box, at rest or in Lees–Edwards shear.
bool scene_uses_sph_ideal_gas(const Scene& s) {
  return scene_uses_sph(s) && s.flow.type != FlowType::startup_couette && s.sph.energy == SphEnergy::ideal_gas;
}
const Condition uses_sph_isothermal{
    "sph.energy = \"isothermal\" (with the sph method)",
    [](const Scene& s) { return scene_uses_sph(s) && !scene_uses_sph_ideal_gas(s); }};
const Condition uses_sph_box{
    "the sph method in a periodic box (flow.type not \"startup-couette\")",
    [](const Scene& s) { return scene_uses_sph(s) && s.flow.type != FlowType::startup_couette; }};
const Condition uses_sph_ideal_gas{"sph.energy = \"ideal-gas\" (with the sph method)", scene_uses_sph_ideal_gas};
const Condition uses_sph_ideal_gas_model_b{
    "sph.energy = \"ideal-gas\" and polymer.dumbbells = 1 (Model B: one Q and a dumbbell number per particle)",
    [](const Scene& s) { return scene_uses_sph_ideal_gas(s) && s.polymer.dumbbells == 1; }};
const Condition uses_sph_thermal_noise{
    "sph.thermal_noise = true (with sph.energy = \"ideal-gas\")",
    [](const Scene& s) { return scene_uses_sph_ideal_gas(s) && s.sph.thermal_noise; }};

// The scene itself: what it is for, the method `qflow run` uses, the seed, D and the units.
void add_scene_keys(std::vector<Key>& k) {
  k.push_back(text_key("description", "one line saying what the scene is for", QFLOW_FIELD(description)));
  k.push_back(method_key("method", "the method `qflow run` uses", QFLOW_FIELD(method)));
  k.push_back(count_key("seed", "seed of every random stream (noise.h)", QFLOW_FIELD(seed), 0, 0xffffffffull));
  k.push_back(count_key("dimension", "space dimension D", QFLOW_FIELD(dimension), 2, 3));
  k.push_back(choice_key("units", "how material parameters are given: SI inputs or the reduced groups",
                         QFLOW_FIELD(units), Choices<Units>{{"si", Units::si}, {"reduced", Units::reduced}}));
}

// The material: the SI inputs of the solvent (fluid.*) and the dumbbells (polymer.*), or the
// reduced groups (reduced.*) directly.
void add_material_keys(std::vector<Key>& k) {
  k.push_back(real_key("fluid.temperature", "T0 [K]", QFLOW_FIELD(fluid.temperature), positive(), si));
  k.push_back(real_key("fluid.viscosity", "solvent shear viscosity eta_s [Pa s]", QFLOW_FIELD(fluid.viscosity), positive(), si));
  k.push_back(real_key("fluid.density", "mass density rho0 [kg/m^3]", QFLOW_FIELD(fluid.density), positive(), si));
  k.push_back(real_key("fluid.heat_capacity", "c_p of the ideal-gas solvent, P_s = c_p rho T [J/(kg K)]",
                       QFLOW_FIELD(fluid.heat_capacity), positive(), si));
  k.push_back(real_key("fluid.box_length", "box side L0, the length unit [m]", QFLOW_FIELD(fluid.box_length), positive(), si));

  k.push_back(choice_key("polymer.spring", "spring law", QFLOW_FIELD(polymer.spring),
                         Choices<polymer::SpringLaw>{{"hookean", polymer::SpringLaw::hookean},
                                                     {"fene", polymer::SpringLaw::fene},
                                                     {"cohen", polymer::SpringLaw::cohen}}));
  k.push_back(real_key("polymer.fene_b", "FENE extensibility b = H Q0^2 / kT", QFLOW_FIELD(polymer.fene_b), positive(), fene));
  k.push_back(real_key("polymer.cohen_b", "extensibility b = H Q0^2 / kT of Cohen's Pade spring (polymer/spring.h)",
                       QFLOW_FIELD(polymer.cohen_b), positive(), cohen));
  k.push_back(count_key("polymer.dumbbells", "ensemble size: dumbbells, per particle or per cell, or configuration fields "
                        "(default: the method's own, one Q per particle for sph)",
                        QFLOW_FIELD(polymer.dumbbells), 1, 0xffffffffull));
  k.back().default_from_earlier_keys = [](Scene& s) { s.polymer.dumbbells = find_method(s.method).default_dumbbells; };
  using OptionalIntegrator = std::optional<polymer::Integrator>;
  k.push_back(choice_key("polymer.integrator", "dumbbell SDE stepper (stepper.h); auto = exact for Hookean, semi-implicit for FENE and Cohen",
                         QFLOW_FIELD(polymer.integrator),
                         Choices<OptionalIntegrator>{{"auto", std::nullopt},
                                                     {"exact", polymer::Integrator::exact_linear},
                                                     {"semi-implicit", polymer::Integrator::semi_implicit},
                                                     {"euler", polymer::Integrator::euler_maruyama}}));
  k.push_back(real_key("polymer.relaxation_time", "lambda_H = zeta / 4H, the time unit [s]", QFLOW_FIELD(polymer.relaxation_time), positive(), si));
  k.push_back(real_key("polymer.bead_radius", "bead radius a, friction zeta = 6 pi eta_s a [m]", QFLOW_FIELD(polymer.bead_radius), positive(), si));
  k.push_back(real_key("polymer.number_density", "dumbbell number density n0 [1/m^3]", QFLOW_FIELD(polymer.number_density), positive(), si));

  k.push_back(real_key("reduced.C1", "5 eta_s / (3 rho0 L0 v0)", QFLOW_FIELD(reduced.c1), non_negative(), reduced));
  k.push_back(real_key("reduced.C2", "sqrt(kT0 / (H L0^2)): dumbbell length scale in L0", QFLOW_FIELD(reduced.c2), positive(), reduced));
  k.push_back(real_key("reduced.C3", "n0 kT0 / (rho0 v0^2): polymer stress scale (= reduced eta_p)", QFLOW_FIELD(reduced.c3), positive(), reduced));
  k.push_back(real_key("reduced.C5", "c_p T0 / v0^2: squared reduced sound speed", QFLOW_FIELD(reduced.c5), positive(), reduced));
}

// The imposed flow (flow.*).
void add_flow_keys(std::vector<Key>& k) {
  k.push_back(choice_key("flow.type", "the imposed homogeneous flow, or start-up Couette flow between walls", QFLOW_FIELD(flow.type),
                         Choices<FlowType>{{"rest", FlowType::rest}, {"shear", FlowType::shear},
                                           {"elongation", FlowType::elongation}, {"gradient", FlowType::gradient},
                                           {"startup-couette", FlowType::startup_couette}}));
  k.push_back(real_key("flow.shear_rate", "v_x = rate (y - L0/2), in 1/lambda_H (the Weissenberg number)",
                       QFLOW_FIELD(flow.shear_rate), any_finite(), shear));
  k.push_back(real_key("flow.elongation_rate", "planar elongation v = rate (x, -y), in 1/lambda_H",
                       QFLOW_FIELD(flow.elongation_rate), any_finite(), elongation));
  k.push_back(real_list_key("flow.velocity_gradient", "(grad v)_ab = d_a v_b, row-major D x D, in 1/lambda_H",
                            QFLOW_FIELD(flow.velocity_gradient), any_finite(), gradient));
}

// The run: time step and length, the averages and their errors, Green-Kubo, the output.
void add_run_keys(std::vector<Key>& k) {
  k.push_back(real_key("time.dt", "time step [lambda_H]", QFLOW_FIELD(time.dt), positive()));
  k.push_back(count_key("time.steps", "number of time steps", QFLOW_FIELD(time.steps), 1, 0xffffffffull));

  k.push_back(real_key("statistics.discard", "transient left out of the averages [lambda_H]", QFLOW_FIELD(statistics.discard), non_negative()));
  k.push_back(choice_key("statistics.error", "estimator of the reported standard error (compare/statistics.h): the "
                         "integrated autocorrelation time (Sokal's window), Flyvbjerg-Petersen blocking at its "
                         "plateau, or statistics.blocks fixed blocks",
                         QFLOW_FIELD(statistics.error),
                         Choices<ErrorEstimator>{{"autocorrelation", ErrorEstimator::autocorrelation},
                                                 {"blocking", ErrorEstimator::blocking},
                                                 {"blocks", ErrorEstimator::blocks}}));
  k.push_back(count_key("statistics.blocks", "blocks of the fixed-block standard error (stderr_blocks; the reported one with statistics.error = \"blocks\")",
                        QFLOW_FIELD(statistics.blocks), 2, 100000));
  k.push_back(count_key("statistics.sample_every", "steps between samples of the observables", QFLOW_FIELD(statistics.sample_every), 1, 0xffffffffull));

  k.push_back(real_key("green_kubo.max_lag", "Green-Kubo at rest (compare/green_kubo.h): G(t) = (V/kT) <tau_xy(t) tau_xy(0)> "
                       "at lags up to this, and the cut-off of eta_p = int G dt and of G', G'' [lambda_H]; 0: off",
                       QFLOW_FIELD(green_kubo.max_lag), non_negative(), hookean_rest));
  k.push_back(count_key("green_kubo.blocks", "blocks of the window the Green-Kubo standard errors come from (sd / sqrt(B)); "
                        "each at least 2 green_kubo.max_lag long",
                        QFLOW_FIELD(green_kubo.blocks), 2, 100000, green_kubo_on));

  k.push_back(count_key("output.checkpoint_every", "steps between checkpoints (0: none)", QFLOW_FIELD(output.checkpoint_every), 0, 0xffffffffull));
  k.push_back(count_key("output.series_every", "steps between stored time-series points", QFLOW_FIELD(output.series_every), 1, 0xffffffffull));
  k.push_back(count_key("output.snapshot_every", "steps between particle snapshots, DIR/snapshots.xdmf for ParaView (0: none)", QFLOW_FIELD(output.snapshot_every), 0, 0xffffffffull));
}

// The comparison (compare.*) and the stability map (compare/stability.h).
void add_comparison_keys(std::vector<Key>& k) {
  k.push_back(method_list_key("compare.methods", "the methods `qflow compare` runs", QFLOW_FIELD(compare.methods)));
  k.push_back(text_list_key("compare.cases", "a suite: the scenes `qflow compare` runs, one comparison each, "
                            "each a scene name or file optionally followed by \"; key=value\" assignments",
                            QFLOW_FIELD(compare.cases)));
  k.push_back(text_list_key("compare.variants", "variants of the comparison, each \"name; key=value; ...\": every run "
                            "of the sweeps and ladders once per variant, with its assignments, in folders NAME/ "
                            "(empty: the scene as it is)",
                            QFLOW_FIELD(compare.variants)));
  k.push_back(real_list_key("compare.shear_rates", "shear rates the comparison sweeps, in 1/lambda_H (empty: flow.shear_rate)",
                            QFLOW_FIELD(compare.shear_rates), any_finite(), shear));
  k.push_back(count_key("compare.replicas", "independent runs of every variant of the comparison, each its own seed; "
                        "combined into a mean with the standard error of their scatter",
                        QFLOW_FIELD(compare.replicas), 1, 100000));
  k.push_back(count_list_key("compare.ensemble.dumbbells", "resolution ladder of the ensemble method (empty: polymer.dumbbells)",
                             QFLOW_FIELD(compare.ensemble_dumbbells), 1, 0xffffffffull));
  add_method_settings_keys(k, "ensemble");

  // The stability map's own keys.
  k.push_back(real_list_key("stability.time_steps", "time steps of the stability map, in lambda_H (empty: no map)",
                            QFLOW_FIELD(stability.time_steps), positive()));
  k.push_back(real_list_key("stability.Wi", "Weissenberg numbers of the stability map: the shear or elongation rate in 1/lambda_H, or couette.Wi",
                            QFLOW_FIELD(stability.weissenberg), positive(), weissenberg_flow));
  k.push_back(real_key("stability.duration", "length of each run of the stability map [lambda_H]",
                       QFLOW_FIELD(stability.duration), positive()));
  k.push_back(real_key("stability.tolerance", "relative error above which a stable run of the map counts as inaccurate",
                       QFLOW_FIELD(stability.tolerance), positive()));
}

// SPH fluid particles (method "sph"): the periodic box and the walls of start-up Couette flow.
void add_sph_particle_keys(std::vector<Key>& k) {
  k.push_back(count_key("sph.particles", "fluid particles M, on a lattice: a square (2D) or a cube (3D)",
                        QFLOW_FIELD(sph.particles), 27, 0xffffffffull, uses_sph));
  k.push_back(real_key("sph.cutoff", "Lucy kernel cut-off r_c [L0]; at most L0/3, >= 20 neighbours inside",
                       QFLOW_FIELD(sph.cutoff), {0.0, 1.0 / 3.0, true, false}, uses_sph));
  k.push_back(choice_key("sph.density", "density: evolved by continuity, or summed (Eq. 1) every step",
                         QFLOW_FIELD(sph.density),
                         Choices<SphDensity>{{"evolved", SphDensity::evolved}, {"summed", SphDensity::summed}},
                         uses_sph));
  k.push_back(choice_key("sph.pressure", "solvent pressure: the seed paper's ideal gas P = C5 rho, or relative, "
                         "P = C5 (rho - rho0) + sph.background_pressure C5 rho0 (needs sph.density = \"summed\")",
                         QFLOW_FIELD(sph.pressure),
                         Choices<SphPressure>{{"ideal-gas", SphPressure::ideal_gas}, {"relative", SphPressure::relative}},
                         uses_sph));
  k.push_back(real_key("sph.background_pressure", "background pressure of sph.pressure = \"relative\", in C5 rho0 "
                       "(1: the ideal gas's value at rho0; negative: a fluid under tension, where SPH "
                       "meets the tensile instability, see sph.artificial_stress)", QFLOW_FIELD(sph.background_pressure),
                       {-1.0, 1.0, false, false}, uses_sph_relative_pressure));
  k.push_back(choice_key("sph.dumbbell_gradient", "velocity gradient advecting Q: each particle's own (Eq. 28, "
                         "the seed paper's model) or the imposed shear rate (a diagnostic)",
                         QFLOW_FIELD(sph.dumbbell_gradient),
                         Choices<SphDumbbellGradient>{{"local", SphDumbbellGradient::local},
                                                      {"imposed", SphDumbbellGradient::imposed}},
                         uses_sph));
  k.push_back(choice_key("sph.dumbbell_stress", "the dumbbells' stress on the particles: coupled (Eq. 43, the "
                         "seed paper's model) or passive (a diagnostic: the fluid moves as the Newtonian solvent "
                         "and the dumbbells, advected by it, act on nothing; isothermal model only)",
                         QFLOW_FIELD(sph.dumbbell_stress),
                         Choices<SphDumbbellStress>{{"coupled", SphDumbbellStress::coupled},
                                                    {"passive", SphDumbbellStress::passive}},
                         uses_sph));
  k.push_back(choice_key("sph.dumbbell_noise", "noise of the dumbbells: each particle's own (the seed paper's "
                         "model), or dumbbell k the same at every particle (configuration fields, BCF keying), "
                         "or none (no noise: every Q starts at 0 and relaxes deterministically)",
                         QFLOW_FIELD(sph.dumbbell_noise),
                         Choices<SphDumbbellNoise>{{"independent", SphDumbbellNoise::independent},
                                                   {"shared", SphDumbbellNoise::shared},
                                                   {"none", SphDumbbellNoise::none}},
                         uses_sph));
  k.push_back(choice_key("sph.viscous", "viscous pair coefficients a, b: from the stated shear and bulk viscosity "
                         "in D dimensions, or the paper's a = b = 5 eta_s/3 (MODEL.md section 9)",
                         QFLOW_FIELD(sph.viscous),
                         Choices<SphViscous>{{"stated", SphViscous::stated}, {"paper", SphViscous::paper}}, uses_sph));
  k.push_back(real_key("sph.bulk_viscosity", "bulk viscosity zeta_b / eta_s of the solvent",
                       QFLOW_FIELD(sph.bulk_viscosity), non_negative(), uses_sph_stated_viscosity));
  k.push_back(real_key("sph.placement_disorder", "jitter of the initial lattice sites, in lattice spacings",
                       QFLOW_FIELD(sph.placement_disorder), {0.0, 1.0, false, true}, uses_sph));
  k.push_back(real_list_key("sph.scatter_times", "times [lambda_H] at which Q of every particle is recorded "
                            "(result.h5 state/q_scatter; the report's Q_x-Q_y scatter, Fig. 7 of the seed paper)",
                            QFLOW_FIELD(sph.scatter_times), non_negative(), uses_sph));
  k.push_back(count_key("sph.gap_particles", "start-up Couette: lattice rows of fluid particles across the gap",
                        QFLOW_FIELD(sph.gap_particles), 2, 100000, uses_sph_walls));
  k.push_back(real_key("sph.cutoff_spacings", "start-up Couette: kernel cut-off r_c in lattice spacings (the walls "
                       "are ceil(r_c) rows thick)", QFLOW_FIELD(sph.cutoff_spacings), {0.0, 10.0, true, false},
                       uses_sph_walls));
  k.push_back(real_key("sph.mach", "start-up Couette: Mach number U / c_s of the moving wall",
                       QFLOW_FIELD(sph.mach), {0.0, 1.0, true, false}, uses_sph_walls));
  k.push_back(count_key("sph.bins", "start-up Couette: y bins across the gap for the profiles and u(h/2); sph.gap_particles / sph.bins even",
                        QFLOW_FIELD(sph.bins), 2, 100000, uses_sph_walls));
}

// The thermal model (particles/fluid.h ThermalParameters): always in the reduced units of
// MODEL.md section 5 (L0, lambda_H, rho0, T0), like the kinematic keys, whatever `units`.
void add_sph_thermal_keys(std::vector<Key>& k) {
  k.push_back(choice_key("sph.energy", "energy equation: the seed paper's isothermal system, or the non-isothermal "
                         "GENERIC model with an ideal-gas solvent P_s = C5 rho theta (MODEL.md sections 3-4; "
                         "needs sph.density = \"summed\")",
                         QFLOW_FIELD(sph.energy),
                         Choices<SphEnergy>{{"isothermal", SphEnergy::isothermal}, {"ideal-gas", SphEnergy::ideal_gas}},
                         uses_sph_box));
  k.push_back(real_key("sph.heat_capacity_ratio", "gamma = c_p / c_v of the ideal-gas solvent, c_v = C5 / (gamma - 1) "
                       "[v0^2 / T0]; 1.11 is water's c_v = 4.14e3 J/(kg K) with the seed paper's R = 462 J/(kg K)",
                       QFLOW_FIELD(sph.heat_capacity_ratio), {1.0, infinity, true, false}, uses_sph_ideal_gas));
  k.push_back(real_key("sph.conductivity", "heat conductivity kappa_T [rho0 v0^3 L0 / T0]; the entropy mode decays at "
                       "kappa_T k^2 / (rho0 c_p)", QFLOW_FIELD(sph.conductivity), non_negative(), uses_sph_ideal_gas));
  k.push_back(real_key("sph.polymer_diffusivity", "dumbbell diffusivity D_p = k_B T0 / zeta of the dumbbell-number "
                       "exchange (MODEL.md section 4) [L0^2 / lambda_H]; a mode decays at D_p k^2",
                       QFLOW_FIELD(sph.polymer_diffusivity), non_negative(), uses_sph_ideal_gas_model_b));
  k.push_back(bool_key("sph.thermal_noise", "SDPD thermal noise of momentum and entropy (Espanol and Revenga 2003); "
                       "off as in the seed paper", QFLOW_FIELD(sph.thermal_noise), uses_sph_ideal_gas));
  k.push_back(real_key("sph.molecules_per_particle", "solvent molecules per particle N_mol, the size of the thermal "
                       "noise: k_B = C5 m / N_mol (the seed paper's N_s / M = 1.3e10)",
                       QFLOW_FIELD(sph.molecules_per_particle), positive(), uses_sph_thermal_noise));
  k.push_back(real_key("sph.temperature_mode", "amplitude A_T of the initial temperature theta = 1 + A_T cos(k x) "
                       "at uniform pressure (the entropy mode), k = 2 pi sph.mode_number / L0",
                       QFLOW_FIELD(sph.temperature_mode), {-1.0, 1.0, true, true}, uses_sph_ideal_gas));
  k.push_back(real_key("sph.dumbbell_number_mode", "amplitude A_N of the initial dumbbell number N = 1 + A_N cos(k x) "
                       "(relative to the mean), k = 2 pi sph.mode_number / L0",
                       QFLOW_FIELD(sph.dumbbell_number_mode), {-1.0, 1.0, true, true}, uses_sph_ideal_gas_model_b));
  k.push_back(count_key("sph.mode_number", "wavenumber of the initial modes and of the observables temperature_mode "
                        "and dumbbell_number_mode: k = 2 pi sph.mode_number / L0",
                        QFLOW_FIELD(sph.mode_number), 1, 1000000, uses_sph_ideal_gas));
}

// The [sph] table and its ladder.
void add_sph_keys(std::vector<Key>& k) {
  add_sph_particle_keys(k);
  add_sph_thermal_keys(k);
  // After sph.energy, which decides whether it applies.
  k.push_back(real_key("sph.artificial_stress", "epsilon of Monaghan's artificial stress (JCP 159, 290, 2000): a "
                       "repulsion (W(r)/W(dp))^4 eps |tension| / d^2 between close pairs where Pi is tensile, "
                       "against the tensile instability; 0: off (the seed paper's model)",
                       QFLOW_FIELD(sph.artificial_stress), non_negative(), uses_sph_isothermal));
  k.push_back(count_list_key("compare.sph.particles", "resolution ladder of the sph method (empty: sph.particles)",
                             QFLOW_FIELD(compare.sph_particles), 27, 0xffffffffull, uses_sph));
  add_method_settings_keys(k, "sph");
}

// Start-up Couette flow (flow.type = "startup-couette"): the [couette] table and the ladders of
// the grid methods (continuum/couette.h; reduced units y/h, t/lambda_H, u/U).
void add_couette_keys(std::vector<Key>& k) {
  k.push_back(real_key("couette.beta", "viscosity ratio beta = eta_s / (eta_s + eta_p)",
                       QFLOW_FIELD(couette.beta), {0.0, 1.0, true, false}, startup_couette));
  k.push_back(real_key("couette.Wi", "Weissenberg number Wi = lambda_H U / h (U the wall speed, h the gap)",
                       QFLOW_FIELD(couette.weissenberg), positive(), startup_couette));
  k.push_back(real_key("couette.Re", "Reynolds number Re = rho U h / (eta_s + eta_p); Wi/Re is the elasticity number",
                       QFLOW_FIELD(couette.reynolds), positive(), startup_couette));
  k.push_back(count_key("couette.cells", "grid cells across the gap (dumbbells and stresses at cell centres)",
                        QFLOW_FIELD(couette.cells), 2, 1000000, startup_couette));
  k.push_back(count_key("couette.realisations", "independent realisations of the bcf and connffessit runs (standard errors)",
                        QFLOW_FIELD(couette.realisations), 2, 100000, startup_couette));
  k.push_back(real_key("couette.tolerance", "relative error tolerance of the continuum method's time integration (ARKODE)",
                       QFLOW_FIELD(couette.tolerance), {0.0, 1e-2, true, false}, startup_couette));
  k.push_back(count_list_key("compare.continuum.cells", "resolution ladder of the continuum method (empty: couette.cells)",
                             QFLOW_FIELD(compare.continuum_cells), 2, 1000000, startup_couette));
  add_method_settings_keys(k, "continuum");
  k.push_back(count_list_key("compare.bcf.fields", "resolution ladder of the bcf method: configuration fields (empty: polymer.dumbbells)",
                             QFLOW_FIELD(compare.bcf_fields), 1, 0xffffffffull, startup_couette));
  add_method_settings_keys(k, "bcf");
  k.push_back(count_list_key("compare.connffessit.dumbbells", "resolution ladder of the connffessit method: dumbbells per cell (empty: polymer.dumbbells)",
                             QFLOW_FIELD(compare.connffessit_dumbbells), 1, 0xffffffffull, startup_couette));
  add_method_settings_keys(k, "connffessit");
}

// Every key, in the order they are resolved and printed.
const std::vector<Key>& all_keys() {
  static const std::vector<Key> table = [] {
    std::vector<Key> k;
    add_scene_keys(k);
    add_material_keys(k);
    add_flow_keys(k);
    add_run_keys(k);
    add_comparison_keys(k);
    add_sph_keys(k);
    add_couette_keys(k);
    return k;
  }();
  return table;
}

#undef QFLOW_FIELD

// Reduced groups from the SI inputs (MODEL.md section 5; Eq. 61-62 of the seed paper).
ReducedGroups derive_groups(const FluidParameters& f, const PolymerParameters& p) {
  const double friction = 6.0 * M_PI * f.viscosity * p.bead_radius;  // zeta, Stokes
  const double spring_constant = friction / (4.0 * p.relaxation_time);  // H = zeta / (4 lambda_H)
  const double velocity_unit = f.box_length / p.relaxation_time;       // v0 = L0 / lambda_H
  const double kt = boltzmann * f.temperature;
  ReducedGroups g;
  g.c1 = 5.0 * f.viscosity / (3.0 * f.density * f.box_length * velocity_unit);
  g.c2 = std::sqrt(kt / (spring_constant * f.box_length * f.box_length));
  g.c3 = p.number_density * kt / (f.density * velocity_unit * velocity_unit);
  g.c4 = p.number_density * spring_constant * f.box_length * f.box_length /
         (f.density * velocity_unit * velocity_unit);
  g.c5 = f.heat_capacity * f.temperature / (velocity_unit * velocity_unit);
  return g;
}

// sph.pressure = "relative" takes the isothermal model and the summed density (particles/fluid.h).
void check_relative_pressure(const Scene& s) {
  if (s.sph.energy == SphEnergy::ideal_gas)
    throw SceneError("scene key 'sph.pressure' = \"relative\": the thermal model (sph.energy = \"ideal-gas\") "
                     "takes its pressure from its equation of state, (C5 + C3 N) rho theta (Eq. 50); a "
                     "background is not a choice there. Use sph.pressure = \"ideal-gas\"");
  if (s.sph.density == SphDensity::evolved)
    throw SceneError("scene key 'sph.density' = \"evolved\": sph.pressure = \"relative\" needs sph.density = "
                     "\"summed\". With the evolved density the relative form is unstable: its restoring force "
                     "then comes from the continuity density alone, which the kick-drift-kick steps as "
                     "forward Euler, and nothing resists the particles' clumping (README.md, \"A quiet fluid\")");
}

// Relations between keys, checked once every key is read.
void check_relations(const Scene& s) {
  const std::size_t d = s.dimension;
  if (s.flow.type == FlowType::gradient && s.flow.velocity_gradient.size() != d * d) {
    throw SceneError("scene key 'flow.velocity_gradient' has " +
                     std::to_string(s.flow.velocity_gradient.size()) + " entries: a " +
                     std::to_string(d) + "D gradient needs " + std::to_string(d * d) + " (row-major D x D)");
  }
  if (s.spring().finitely_extensible() && s.polymer.integrator == polymer::Integrator::exact_linear) {
    throw SceneError("scene key 'polymer.integrator' = \"exact\" needs polymer.spring = \"hookean\" (the " +
                     std::string(polymer::display_name(s.polymer.spring)) +
                     " SDE is not linear): use \"semi-implicit\" or \"euler\"");
  }
  if (scene_uses_sph_ideal_gas(s) && s.sph.density == SphDensity::evolved) {
    throw SceneError("scene key 'sph.density' = \"evolved\": sph.energy = \"ideal-gas\" needs sph.density = "
                     "\"summed\". The thermal model conserves the total energy exactly only with the density of "
                     "Eq. 1 (the continuity equation is not its time derivative; MODEL.md section 5)");
  }
  if (scene_uses_sph(s) && s.sph.pressure == SphPressure::relative) check_relative_pressure(s);
  const double duration = s.time.dt * static_cast<double>(s.time.steps);
  const double window = duration - s.statistics.discard;
  const double samples = window / (s.time.dt * static_cast<double>(s.statistics.sample_every));
  if (!(window > 0.0) || samples < static_cast<double>(s.statistics.blocks)) {
    std::ostringstream text;
    text << "the averaging window holds too few samples: time.dt * time.steps = " << duration
         << " lambda_H, statistics.discard = " << s.statistics.discard << ", so "
         << std::max(0.0, std::floor(samples)) << " samples for statistics.blocks = "
         << s.statistics.blocks << " blocks; run longer or discard less";
    throw SceneError(text.str());
  }
  if (s.green_kubo.max_lag > 0.0) {
    const double interval = s.time.dt * static_cast<double>(s.statistics.sample_every);
    const double block = window / static_cast<double>(s.green_kubo.blocks);
    if (s.green_kubo.max_lag < interval || block < 2.0 * s.green_kubo.max_lag) {
      std::ostringstream text;
      text << "scene key 'green_kubo.max_lag' = " << s.green_kubo.max_lag << ": it must be at least the sample "
           << "interval time.dt * statistics.sample_every = " << interval << " and at most half a block of the "
           << "window, (" << window << " lambda_H) / green_kubo.blocks = " << block
           << " lambda_H; run longer, use fewer blocks or a shorter lag";
      throw SceneError(text.str());
    }
  }
  const std::uint64_t max_step = 0xffffffffull;
  if (s.time.steps > max_step) throw SceneError("scene key 'time.steps' must be at most 2^32 - 1");
}

}  // namespace

bool is_key(const std::string& path) {
  for (const auto& key : all_keys())
    if (key.path == path) return true;
  return false;
}

std::vector<std::string> keys() {
  std::vector<std::string> names;
  for (const auto& key : all_keys()) names.push_back(key.path);
  return names;
}

// The keys a suite (compare.cases) reads: its cases are scenes of their own.
bool is_suite_key(const std::string& path) { return path == "description" || path == "compare.cases"; }

std::vector<std::string> resolve(const toml::table& root, Scene& scene, const std::set<std::string>& may_not_apply) {
  std::vector<std::string> given;
  for (const auto& key : all_keys()) {
    const toml::node* node = root.at_path(key.path).node();
    const bool applies = !key.applies || key.applies(scene);
    if (node == nullptr) {
      if (applies && key.default_from_earlier_keys) key.default_from_earlier_keys(scene);
      continue;
    }
    if (!applies && may_not_apply.count(key.path) > 0) continue;
    if (!applies) {
      throw SceneError("scene key '" + key.path + "' applies only when " + key.condition +
                       "; remove it or set that first");
    }
    key.read(*node, scene);
    given.push_back(key.path);
  }
  if (!scene.compare.cases.empty()) {
    for (const auto& path : given) {
      if (!is_suite_key(path)) {
        throw SceneError("scene key '" + path + "': a suite (compare.cases) takes only description and "
                         "compare.cases; set '" + path + "' in its cases (\"scene; " + path + " = ...\")");
      }
    }
  }
  if (scene.units == Units::si) {
    scene.reduced = derive_groups(scene.fluid, scene.polymer);
  } else {
    scene.reduced.c4 = scene.reduced.c3 / (scene.reduced.c2 * scene.reduced.c2);
  }
  if (scene.compare.methods.empty()) scene.compare.methods = {scene.method};
  check_relations(scene);
  return given;
}

std::string to_toml(const Scene& scene) {
  std::ostringstream text;
  text << "# scene '" << scene.name << "', every applicable key resolved (qflow show)\n";
  std::string section;
  const bool suite = !scene.compare.cases.empty();
  for (const auto& key : all_keys()) {
    if (key.applies && !key.applies(scene)) continue;
    if (suite && !is_suite_key(key.path)) continue;
    const std::size_t dot = key.path.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : key.path.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? key.path : key.path.substr(dot + 1);
    if (parent != section) {
      text << "\n[" << parent << "]\n";
      section = parent;
    }
    text << leaf << " = " << key.print(scene) << "  # " << key.help << "\n";
  }
  return text.str();
}

}  // namespace qflow::compare::schema
