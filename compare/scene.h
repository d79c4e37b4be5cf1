#pragma once
// A scene: one case, fully described (DESIGN.md "The data path"). Scene files are TOML; every
// key is declared once in scene_schema.cpp with its type, default, allowed range and the
// condition under which it applies, so that parsing, validation, `--set` and `qflow show`
// all follow from one table. A key that does not apply to the scene (fene_b for a Hookean
// spring, SI inputs of a scene in reduced units) is refused rather than silently ignored.
//
// Units. Material parameters are SI (units = "si", the seed paper's Sec. VII B inputs), from
// which the reduced groups C1..C5 of MODEL.md section 5 are derived; or the groups are given
// directly (units = "reduced"). Kinematic keys are always reduced: times in lambda_H, rates in
// 1/lambda_H (so flow.shear_rate is the Weissenberg number), lengths in the box side L0.
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "compare/statistics.h"
#include "polymer/spring.h"
#include "polymer/stepper.h"

namespace qflow::compare {

// A scene that cannot be run; the message names the key, the value and what is allowed.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Units { si, reduced };
enum class FlowType { rest, shear, elongation, gradient, startup_couette };

struct FluidParameters {            // SI; units = "si" only
  double temperature = 300.0;       // T0 [K]
  double viscosity = 1e-3;          // solvent shear viscosity eta_s [Pa s]
  double density = 1e3;             // rho0 [kg/m^3]
  double heat_capacity = 462.0;     // c_p [J/(kg K)] of the ideal-gas solvent EOS
  double box_length = 1e-5;         // L0 [m]
};

struct PolymerParameters {
  polymer::SpringLaw spring = polymer::SpringLaw::hookean;
  double fene_b = 50.0;             // H Q0^2 / kT, FENE only
  double cohen_b = 50.0;            // H Q0^2 / kT, Cohen only
  std::uint64_t dumbbells = 10000;  // ensemble size (per particle / per cell, as the method reads it)
  std::optional<polymer::Integrator> integrator;  // nullopt: the spring's default
  double relaxation_time = 1e-6;    // lambda_H [s]            (SI)
  double bead_radius = 4e-10;       // a [m], zeta = 6 pi eta_s a (SI)
  double number_density = 1e23;     // n0 [1/m^3]              (SI)
};

// The reduced groups of MODEL.md section 5 (Eq. 61-62 of the seed paper). The defaults are
// the seed paper's values (Sec. VII B), used when units = "reduced" leaves a group out.
struct ReducedGroups {
  double c1 = 1.0 / 60.0;  // 5 eta_s / (3 rho0 L0 v0)
  double c2 = 4.69e-3;     // sqrt(kT0 / (H L0^2)): the dumbbell length scale in L0
  double c3 = 4.142e-3;    // n0 kT0 / (rho0 v0^2): the polymer stress scale, = reduced eta_p
  double c4 = 188.3;       // n0 H L0^2 / (rho0 v0^2) = C3 / C2^2 (always derived)
  double c5 = 1386.0;      // c_p T0 / v0^2: the squared reduced sound speed
};

struct FlowParameters {
  FlowType type = FlowType::shear;
  double shear_rate = 1.0;          // v_x = shear_rate (y - L0/2), in 1/lambda_H (= Wi)
  double elongation_rate = 0.1;     // v = rate (x, -y [, 0]) in 1/lambda_H
  std::vector<double> velocity_gradient;  // (grad v)_ab = d_a v_b, row-major D x D
};

struct TimeParameters {
  double dt = 0.01;                 // lambda_H
  std::uint64_t steps = 2000;
};

struct StatisticsParameters {
  double discard = 10.0;            // lambda_H: averages start after this transient
  // The estimator of the reported standard error (compare/statistics.h): the integrated
  // autocorrelation time by default; every estimator's value is reported beside it.
  ErrorEstimator error = ErrorEstimator::autocorrelation;
  std::uint64_t blocks = 20;        // blocks of the fixed-block estimate (error = "blocks")
  std::uint64_t sample_every = 1;   // steps between samples of the observables
};

// Green-Kubo at rest (compare/green_kubo.h; flow.type = "rest", Hookean springs): G(t) of the
// window's tau_xy at lags up to max_lag, eta_p and G', G'' as its integrals to max_lag.
struct GreenKuboParameters {
  double max_lag = 0.0;             // lambda_H; 0: off
  std::uint64_t blocks = 20;        // blocks of the window for the standard errors
};

struct OutputParameters {
  std::uint64_t checkpoint_every = 0;  // steps; 0 = no checkpoints
  std::uint64_t series_every = 10;     // steps between stored time-series points
  std::uint64_t snapshot_every = 0;    // steps between snapshots for ParaView; 0 = none
};

struct CompareParameters {
  std::vector<std::string> methods;            // methods `qflow compare` runs
  std::vector<std::string> cases;              // a suite: "scene[; key=value ...]" per case
  std::vector<std::string> variants;           // "name[; key=value ...]": the comparison per variant
  std::vector<double> shear_rates;             // sweep (empty: the scene's flow.shear_rate)
  std::vector<std::uint64_t> ensemble_dumbbells;  // resolution ladder of the ensemble method
  std::vector<std::uint64_t> sph_particles;       // resolution ladder of the sph method
  std::vector<std::uint64_t> continuum_cells;       // resolution ladder of the continuum method
  std::vector<std::uint64_t> bcf_fields;            // resolution ladder of the bcf method
  std::vector<std::uint64_t> connffessit_dumbbells; // resolution ladder of the connffessit method
  std::uint64_t replicas = 1;  // independent runs (seeds) of every variant, combined (comparison.h)
  // compare.<method>.dt: a method's own time step [lambda_H] (absent or 0: time.dt), its step
  // counts scaled to the same physical times (comparison.cpp, method_time_overrides).
  std::map<std::string, double> time_steps;
  // compare.<method>.set: assignments (key=value) for a method's runs alone (method_overrides).
  std::map<std::string, std::vector<std::string>> method_settings;
  // compare.<method>.max_shear_rate: the highest rate of the sweep a method runs (absent or 0: all).
  std::map<std::string, double> max_shear_rates;
  // compare.<method>.forms: "name; key=value; ..." per form of a method (Model A, Model B, ...):
  // its runs once per form, each drawn in the report as a method of its own (comparison.cpp).
  std::map<std::string, std::vector<std::string>> method_forms;
};

// The stability map `qflow compare` draws (compare/stability.h): every method of
// compare.methods at every time step and Weissenberg number of the lists, each run for
// `duration`, classified stable, inaccurate (relative error beyond `tolerance`) or unstable.
struct StabilityParameters {
  std::vector<double> time_steps;   // time.dt values [lambda_H] (empty: no map)
  std::vector<double> weissenberg;  // Wi values: the shear or elongation rate, or couette.Wi
  double duration = 10.0;           // of each run [lambda_H]
  double tolerance = 0.05;          // relative error above which a stable run is inaccurate
};

// ---- SPH fluid particles (method "sph", particles/fluid.h; keys under [sph]) ----------------
enum class SphDensity { evolved, summed };  // MODEL.md section 5: evolved, or Eq. 1 each step
enum class SphPressure { ideal_gas, relative };  // P = C5 rho (Eq. 64), or C5 (rho - rho0) + p_b
enum class SphViscous { stated, paper };    // MODEL.md section 9: a, b from eta_s and zeta_b; or 5/3
enum class SphDumbbellGradient { local, imposed };  // Q advected by Eq. 28 at each particle, or gdot
enum class SphDumbbellStress { coupled, passive };  // the dumbbells' stress on the particles, or none
enum class SphDumbbellNoise { independent, shared, none };  // per particle, per field (BCF keying), or off
// The energy equation (particles/fluid.h ThermalParameters): the seed paper's isothermal
// system, or the non-isothermal GENERIC model with an ideal-gas solvent (MODEL.md sections 3-4).
enum class SphEnergy { isothermal, ideal_gas };
struct SphParameters {
  std::uint64_t particles = 2500;       // M, on a lattice: a square (2D) or a cube (3D)
  double cutoff = 0.08;                 // r_c / L0 (about 50 neighbours at M = 2500 in 2D)
  SphDensity density = SphDensity::evolved;
  SphPressure pressure = SphPressure::ideal_gas;  // the seed paper's (particles/fluid.h PressureForm)
  double background_pressure = 0.0;     // p_b / (C5 rho0) of pressure = "relative", -1 to 1 (< 0: tension)
  double artificial_stress = 0.0;       // epsilon of Monaghan's artificial stress (particles/fluid.h), 0: off
  SphViscous viscous = SphViscous::stated;
  double bulk_viscosity = 0.0;          // zeta_b / eta_s (viscous = "stated")
  double placement_disorder = 0.1;      // jitter of the initial lattice, in spacings
  SphDumbbellGradient dumbbell_gradient = SphDumbbellGradient::local;
  SphDumbbellStress dumbbell_stress = SphDumbbellStress::coupled;
  SphDumbbellNoise dumbbell_noise = SphDumbbellNoise::independent;
  std::vector<double> scatter_times;    // [lambda_H]: Q of every particle recorded then (Fig. 7)
  // flow.type = "startup-couette": walls of particles (particles/walls.h), the flow's groups
  // from [couette]; the box side follows from the rows across the gap.
  std::uint64_t gap_particles = 20;     // lattice rows across the gap (the resolution)
  double cutoff_spacings = 3.0;         // r_c in lattice spacings
  double mach = 0.1;                    // U / c_s
  std::uint64_t bins = 10;              // y bins across the gap (profiles, u(h/2)); gap_particles / bins even
  // energy = "ideal-gas" (periodic boxes): the thermal model, its keys always in the reduced
  // units of MODEL.md section 5 (like the kinematic keys), temperatures in T0.
  SphEnergy energy = SphEnergy::isothermal;
  double heat_capacity_ratio = 1.11;    // gamma = c_p / c_v = 1 + R / c_v: water's c_v = 4.14e3 J/(kg K), R = 462
  double conductivity = 0.0;            // kappa_T [rho0 v0^3 L0 / T0]
  double polymer_diffusivity = 0.0;     // D_p [L0^2 / lambda_H], Model B (polymer.dumbbells = 1)
  bool thermal_noise = false;           // SDPD fluctuations of momentum and entropy
  double molecules_per_particle = 1.3e10;  // sets k_B = C5 m / N_mol (thermal_noise)
  double temperature_mode = 0.0;        // A_T: initial theta = 1 + A_T cos(k x) at uniform pressure
  double dumbbell_number_mode = 0.0;    // A_N: initial N = 1 + A_N cos(k x) (Model B)
  std::uint64_t mode_number = 1;        // k = 2 pi mode_number / L0
};
// ---- end SPH --------------------------------------------------------------------------------

// ---- Start-up Couette flow (flow.type = "startup-couette"; keys under [couette]) ------------
// Methods continuum, bcf, connffessit (continuum/couette.h). Reduced units of the flow: y in
// the gap h, t in lambda_H, u in the wall speed U, stresses in eta_0 U/h.
struct CouetteScene {
  double beta = 1.0 / 9.0;           // eta_s / (eta_s + eta_p)
  double weissenberg = 1.0;          // Wi = lambda_H U / h
  double reynolds = 0.1;             // Re = rho U h / (eta_s + eta_p)
  std::uint64_t cells = 32;          // grid cells across the gap
  std::uint64_t realisations = 8;    // independent realisations (bcf, connffessit)
  double tolerance = 1e-8;           // relative error tolerance of the continuum time integration
};
// ---- end start-up Couette ---------------------------------------------------------------------

struct Scene {
  std::string name;                 // built-in name or file stem
  std::string description;
  std::string method = "ensemble";
  std::uint32_t seed = 1;
  int dimension = 2;
  Units units = Units::si;
  FluidParameters fluid;
  PolymerParameters polymer;
  ReducedGroups reduced;            // given (units = "reduced") or derived from SI inputs
  FlowParameters flow;
  TimeParameters time;
  StatisticsParameters statistics;
  GreenKuboParameters green_kubo;   // flow.type = "rest" with Hookean springs only
  OutputParameters output;
  CompareParameters compare;
  StabilityParameters stability;
  SphParameters sph;                // method "sph" only
  CouetteScene couette;             // flow.type = "startup-couette" only

  // The velocity gradient (grad v)_ab = d_a v_b of the imposed flow, D x D row-major.
  std::vector<double> velocity_gradient() const;
  // The Weissenberg number lambda_H times the flow's rate (shear or elongation).
  double weissenberg() const;
  polymer::Spring spring() const;
  polymer::Integrator integrator() const;

  // Every applicable key with its resolved value, as TOML (what `qflow show` prints).
  std::string to_toml() const;
};

// The built-in scenes, compiled into the binary (scenes/*.toml).
struct BuiltinScene {
  std::string name;
  std::string summary;  // one line
  std::string text;     // TOML
};
const std::vector<BuiltinScene>& builtin_scenes();

// Loads a scene from a .toml path or a built-in name, applies `--set key=value` overrides
// (dotted keys; the value is TOML, or a bare word taken as a string), validates every key
// and derives the reduced groups. Throws SceneError.
Scene load_scene(const std::string& path_or_name, const std::vector<std::string>& overrides = {});
Scene parse_scene(const std::string& toml_text, const std::string& name,
                  const std::vector<std::string>& overrides = {});

// "head; a = 1; b=[2, 3]" -> the head and its assignments as `--set` takes them, "a=1" and
// "b=[2, 3]": a suite's case (compare.cases: the head a scene) and a comparison's variant
// (compare.variants: the head its name).
struct HeadedAssignments {
  std::string head;
  std::vector<std::string> assignments;
};
HeadedAssignments parse_headed_assignments(const std::string& text);

// Every key the schema knows (dotted), for suggestions and documentation.
std::vector<std::string> scene_keys();

// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace qflow::compare
