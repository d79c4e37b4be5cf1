// The `sph` method: the seed paper's isothermal fluid-particle model (MODEL.md section 5;
// particles/fluid.h) driven by a scene. Everything is in the reduced units of MODEL.md
// section 5: the solvent enters through C1 (eta_s = 3 C1 / 5 in rho0 L0 v0) and C5 (P_s =
// C5 rho), the polymer through C3 (stress scale) and C2 (Q in L0 = C2 Q in sqrt(kT/H)).
// Observables carry the names of the ensemble method (extra stress, tension positive,
// tau = C3 (<QQ> - I) averaged over particles and dumbbells), plus the total momentum and
// kinetic energy of the particles, the rms peculiar velocity |v - gdot (y - L0/2) e_x| and
// the particle-to-particle spread of the shear rate (grad v)_yx of Eq. 28 that advects Q;
// the window-averaged v_x profile in y; snapshots for ParaView; exact checkpoints.
#include "compare/methods/sph_method.h"

#include <cmath>
#include <stdexcept>

#include "compare/resources.h"
#include "particles/fluid.h"
#include "polymer/references.h"

namespace qflow::compare {
namespace {

using particles::FluidParticles;
using particles::FluidParticleParameters;

// The lattice side n with n^D = M, or 0 if M is not a perfect power.
std::size_t lattice_side(std::uint64_t particles, int dimension) {
  const double root = std::round(std::pow(static_cast<double>(particles), 1.0 / dimension));
  const auto n = static_cast<std::uint64_t>(root);
  std::uint64_t power = 1;
  for (int a = 0; a < dimension; ++a) power *= n;
  return power == particles ? n : 0;
}

// The scene turned into the fluid's parameters; SceneError for what the model cannot run.
FluidParticleParameters fluid_parameters(const Scene& scene) {
  const int d = scene.dimension;
  FluidParticleParameters p;
  p.dimension = d;
  p.particles_per_side = lattice_side(scene.sph.particles, d);
  if (p.particles_per_side == 0) {
    throw SceneError("scene key 'sph.particles' = " + std::to_string(scene.sph.particles) +
                     ": the particles start on a lattice, so M must be a " +
                     (d == 2 ? "square (2500 = 50^2, 40000 = 200^2)" : "cube (32768 = 32^3)"));
  }
  if (scene.polymer.spring != polymer::SpringLaw::hookean) {
    throw SceneError("scene key 'polymer.spring' = \"fene\": the sph method runs Hookean dumbbells "
                     "(MODEL.md section 5); use polymer.spring = \"hookean\"");
  }
  if (scene.flow.type != FlowType::rest && scene.flow.type != FlowType::shear) {
    throw SceneError("scene key 'flow.type': the sph method runs \"rest\" (periodic box) or \"shear\" "
                     "(Lees–Edwards box); elongation and general gradients are not periodic flows");
  }
  p.placement_disorder = scene.sph.placement_disorder;
  p.cutoff = scene.sph.cutoff;
  p.dumbbell_gradient = scene.sph.dumbbell_gradient == SphDumbbellGradient::imposed
                            ? particles::DumbbellGradient::imposed
                            : particles::DumbbellGradient::local;
  p.density = scene.sph.density == SphDensity::evolved ? particles::DensityForm::evolved
                                                       : particles::DensityForm::summed;
  p.sound_speed_squared = scene.reduced.c5;
  const double eta = 0.6 * scene.reduced.c1;  // C1 = 5 eta_s / (3 rho0 L0 v0)
  p.viscous = scene.sph.viscous == SphViscous::paper
                  ? particles::paper_viscous_coefficients(eta)
                  : particles::stated_viscous_coefficients(d, eta, scene.sph.bulk_viscosity * eta);
  if (p.viscous.a < 0.0) {
    throw SceneError("scene key 'sph.bulk_viscosity' = " + std::to_string(scene.sph.bulk_viscosity) +
                     ": at most (D+2)/D = " + std::to_string((d + 2.0) / d) +
                     " (the coefficient a = (D+2) eta/D - zeta_b must stay >= 0)");
  }
  p.polymer_stress_scale = scene.reduced.c3;
  p.dumbbells = scene.polymer.dumbbells;
  p.integrator = scene.integrator();
  p.shear_rate = scene.flow.type == FlowType::shear ? scene.flow.shear_rate : 0.0;
  p.dt = scene.time.dt;
  p.seed = scene.seed;

  const auto limits = particles::time_step_limits(p);
  if (p.dt > limits.limit()) {
    throw SceneError("scene key 'time.dt' = " + std::to_string(p.dt) + ": the sph method needs dt <= " +
                     std::to_string(limits.limit()) + " lambda_H (set by the " + limits.binding() +
                     ": sound 0.25 r_c/c_s = " + std::to_string(limits.sound) + ", viscous r_c^2/(32 (a+b)) = " +
                     std::to_string(limits.viscous) + ", flow 0.1/shear_rate = " + std::to_string(limits.flow) +
                     ", relaxation 0.1)");
  }
  try {
    particles::validate(p);
  } catch (const std::invalid_argument& error) {
    throw SceneError(std::string("sph method (keys sph.particles, sph.cutoff, polymer.dumbbells, time.dt): ") +
                     error.what());
  }
  return p;
}

class SphMethod final : public Method {
 public:
  SphMethod(const Scene& scene, const FluidParticleParameters& p)
      : scene_(scene), shear_(scene.flow.type == FlowType::shear), fluid_(FluidParticles::create(p)) {
    if (shear_ && scene.flow.shear_rate == 0.0) {
      throw SceneError("scene key 'flow.shear_rate' = 0: eta_p and psi1 need a non-zero shear rate "
                       "(use flow.type = \"rest\" for equilibrium)");
    }
    names_ = shear_ ? std::vector<std::string>{"tau_xy", "n1", "eta_p", "psi1", "q2", "q2_ratio"}
                    : std::vector<std::string>{"tau_xy", "n1", "q2", "q2_ratio"};
    polymer_count_ = names_.size();
    for (const char* name : {"momentum_x", "momentum_y", "kinetic_energy", "peculiar_velocity_rms", "shear_rate_spread"})
      names_.push_back(name);
    kappa_(0, 1) = shear_ ? scene.flow.shear_rate : 0.0;  // kappa = (grad v)^T, v_x = gdot y
  }

  void step() override {
    fluid_->step();
    accumulate_profile();
  }
  std::uint64_t steps_taken() const override { return fluid_->steps_taken(); }
  double time() const override { return fluid_->time(); }
  const std::vector<std::string>& observable_names() const override { return names_; }

  void observe(std::vector<double>& values) const override {
    const particles::FluidMoments m = fluid_->moments();
    finite_ = m.finite;
    values = polymer_values(m.conformation);
    values.push_back(m.momentum[0]);
    values.push_back(m.momentum[1]);
    values.push_back(m.kinetic_energy);
    values.push_back(std::sqrt(2.0 * m.peculiar_kinetic_energy));  // total mass rho0 L0^D = 1
    values.push_back(m.shear_gradient_spread);
  }

  std::optional<double> steady_reference(std::size_t k) const override { return reference(k, std::nullopt); }
  std::optional<double> reference_at(std::size_t k, double t) const override { return reference(k, t); }

  std::optional<std::string> instability() const override {
    if (!finite_) return std::string("non-finite particle state (NaN or overflow): time step too large?");
    return std::nullopt;
  }

  std::map<std::string, double> groups() const override {
    const auto& p = fluid_->parameters();
    const int d = scene_.dimension;
    const double eta = particles::shear_viscosity(d, p.viscous);
    const double sound_speed = std::sqrt(p.sound_speed_squared);
    const double rate = p.shear_rate;
    const double ball = d == 2 ? M_PI * p.cutoff * p.cutoff : 4.0 / 3.0 * M_PI * std::pow(p.cutoff, 3);
    return {{"Wi", scene_.weissenberg()},
            {"C1", scene_.reduced.c1}, {"C2", scene_.reduced.c2}, {"C3", scene_.reduced.c3},
            {"C4", scene_.reduced.c4}, {"C5", scene_.reduced.c5},
            {"dimension", static_cast<double>(d)},
            {"Reynolds", std::abs(rate) / eta},           // rho0 gdot L0^2 / eta (box)
            {"Mach", 0.5 * std::abs(rate) / sound_speed},  // largest speed gdot L0/2 over c_s
            {"viscous_a", p.viscous.a}, {"viscous_b", p.viscous.b},
            {"shear_viscosity", eta}, {"bulk_viscosity", particles::bulk_viscosity(d, p.viscous)},
            {"viscous_paper_5_3", scene_.sph.viscous == SphViscous::paper ? 1.0 : 0.0},
            {"dumbbell_gradient_imposed", scene_.sph.dumbbell_gradient == SphDumbbellGradient::imposed ? 1.0 : 0.0},
            {"neighbours", ball * static_cast<double>(fluid_->particles())},
            {"dt_limit", particles::time_step_limits(p).limit()},
            {"dumbbells_per_particle", static_cast<double>(p.dumbbells)}};
  }

  // The particles and the window-averaged velocity profile (profile_y, profile_v_x and its
  // exact reference profile_v_x_reference, over profile_samples samples).
  void write_state(const hdf5::Group& group) const override {
    write_particles(group);
    const std::vector<Profile> profile = profiles();
    if (profile.empty()) return;
    group.write("profile_y", profile[0].position);
    group.write("profile_v_x", profile[0].value);
    group.write("profile_v_x_reference", profile[0].reference);
    group.attribute("profile_samples", static_cast<std::int64_t>(profile_samples_));
  }

  void write_particles(const hdf5::Group& group) const {
    const std::size_t m = fluid_->particles(), nd = fluid_->parameters().dumbbells;
    const int d = scene_.dimension;
    std::vector<double> r(m * d), v(m * d), rho(m), q(m * nd * d);
    for (std::size_t i = 0; i < m; ++i) {
      rho[i] = fluid_->density(i);
      for (int a = 0; a < d; ++a) {
        r[i * d + a] = fluid_->position(i, a);
        v[i * d + a] = fluid_->velocity(i, a);
      }
      for (std::size_t k = 0; k < nd; ++k)
        for (int a = 0; a < d; ++a) q[(i * nd + k) * d + a] = fluid_->elongation(i, k, a);
    }
    group.write("position", r, m, d);
    group.write("velocity", v, m, d);
    group.write("density", rho);
    group.write("q", q, m * nd, d);
    group.attribute("units", std::string("reduced: position in L0, velocity in L0/lambda_H, density in rho0"));
    group.attribute("q_units", std::string("sqrt(kT/H), row (particle * dumbbells + dumbbell); multiply by C2 for L0"));
    group.attribute("lees_edwards_offset", fluid_->box().offset);
    group.attribute("step", static_cast<std::int64_t>(fluid_->steps_taken()));
    group.attribute("time", fluid_->time());
  }

  // The window-averaged v_x in profile_bins slabs of y against the imposed gdot (y - L0/2).
  std::vector<Profile> profiles() const override {
    if (profile_samples_ == 0) return {};
    Profile profile{"v_x", fluid_->time(), {}, {}, {}};
    for (std::size_t b = 0; b < profile_bins; ++b) {
      const double y = (static_cast<double>(b) + 0.5) / static_cast<double>(profile_bins);
      profile.position.push_back(y);
      profile.value.push_back(profile_sum_[b] / static_cast<double>(profile_samples_));
      profile.reference.push_back(fluid_->parameters().shear_rate * (y - 0.5));
    }
    return {profile};
  }

  // Positions, velocities and Q of every particle, as ParaView reads them (xdmf_grid: the
  // XDMF description of the datasets, with @FILE@ standing for the snapshot's file).
  bool has_snapshots() const override { return true; }
  void write_snapshot(const hdf5::Group& group) const override {
    write_particles(group);
    const std::size_t m = fluid_->particles(), nd = fluid_->parameters().dumbbells;
    const int d = scene_.dimension;
    const std::string points = std::to_string(m);
    auto item = [&](const std::string& name, int columns) {  // an m x columns dataset (m for 1)
      const std::string shape = points + (columns == 1 ? "" : " " + std::to_string(columns));
      return "<DataItem Dimensions=\"" + shape + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" +
             "@FILE@:@GROUP@/" + name + "</DataItem>";
    };
    auto attribute = [&](const std::string& name, const std::string& type, int columns) {
      return "<Attribute Name=\"" + name + "\" AttributeType=\"" + type + "\" Center=\"Node\">" +
             item(name, columns) + "</Attribute>";
    };
    std::string grid = "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + points +
                       "\" NodesPerElement=\"1\"/>" +
                       "<Geometry GeometryType=\"" + (d == 2 ? "XY" : "XYZ") + "\">" + item("position", d) +
                       "</Geometry>" + attribute("velocity", "Vector", d) + attribute("density", "Scalar", 1);
    if (nd == 1) grid += attribute("q", "Vector", d);  // one Q per particle (Model B)
    group.attribute("xdmf_grid", grid);
  }

  // Checkpoints: the fluid's whole state (FluidCheckpoint) and the profile accumulated so far.
  bool can_checkpoint() const override { return true; }
  void write_checkpoint(const hdf5::Group& group) const override {
    const particles::FluidCheckpoint c = fluid_->checkpoint();
    const hdf5::Group arrays = group.group("arrays");
    for (const auto& [name, values] : c.arrays) arrays.write(name, values);
    group.attribute("step", static_cast<std::int64_t>(c.steps));
    group.attribute("list_builds", static_cast<std::int64_t>(c.list_builds));
    group.attribute("lees_edwards_offset", c.offset);
    group.attribute("time_since_list_build", c.time_since_build);
    group.attribute("list_radius", c.list_radius);
    group.write("profile_sum", profile_sum_);
    group.attribute("profile_samples", static_cast<std::int64_t>(profile_samples_));
  }
  void restore_checkpoint(const hdf5::Group& group) override {
    particles::FluidCheckpoint c;
    const hdf5::Group arrays = group.open("arrays");
    for (const auto& [name, unused] : fluid_->checkpoint().arrays) c.arrays[name] = arrays.read_doubles(name);
    c.steps = static_cast<std::uint64_t>(group.read_int64_attribute("step"));
    c.list_builds = static_cast<std::uint64_t>(group.read_int64_attribute("list_builds"));
    c.offset = group.read_double_attribute("lees_edwards_offset");
    c.time_since_build = group.read_double_attribute("time_since_list_build");
    c.list_radius = group.read_double_attribute("list_radius");
    fluid_->restore(c);
    profile_sum_ = group.read_doubles("profile_sum");
    profile_samples_ = static_cast<std::uint64_t>(group.read_int64_attribute("profile_samples"));
  }

 private:
  static constexpr std::size_t profile_bins = 20;

  // Adds the velocity profile at every sample of the averaging window (statistics.discard,
  // statistics.sample_every), the same instants the runner averages the observables at.
  void accumulate_profile() {
    if (fluid_->steps_taken() % scene_.statistics.sample_every != 0) return;
    if (fluid_->time() <= scene_.statistics.discard + 1e-12 * scene_.time.dt) return;
    const std::vector<double> profile = fluid_->velocity_profile(profile_bins);
    for (std::size_t b = 0; b < profile_bins; ++b) profile_sum_[b] += profile[b];
    ++profile_samples_;
  }

  // tau_xy, n1, [eta_p, psi1,] q2, q2_ratio from <QQ> (kT/H): tau = C3 (<QQ> - I).
  std::vector<double> polymer_values(const Eigen::Matrix3d& conformation) const {
    const double c3 = scene_.reduced.c3, c2 = scene_.reduced.c2, rate = scene_.flow.shear_rate;
    const double tau_xy = c3 * conformation(0, 1);
    const double n1 = c3 * (conformation(0, 0) - conformation(1, 1));
    const double trace = conformation.trace();
    std::vector<double> values{tau_xy, n1};
    if (shear_) {
      values.push_back(tau_xy / rate);
      values.push_back(n1 / (rate * rate));
    }
    values.push_back(c2 * c2 * trace);
    values.push_back(trace / scene_.dimension);  // Hookean <Q^2>_eq = D kT/H
    return values;
  }

  // Exact Hookean values (MODEL.md section 6): steady (t = nullopt) or start-up from
  // equilibrium at time t; y-momentum is conserved at its initial value 0.
  std::optional<double> reference(std::size_t k, std::optional<double> t) const {
    const std::size_t polymer_count = polymer_count_;
    if (k == polymer_count + 1) return 0.0;
    if (k >= polymer_count) return std::nullopt;
    const Eigen::Matrix3d a = polymer::reference::hookean_conformation(scene_.dimension, kappa_, t);
    return polymer_values(a)[k];
  }

  Scene scene_;
  bool shear_;
  Eigen::Matrix3d kappa_ = Eigen::Matrix3d::Zero();
  std::vector<std::string> names_;
  std::size_t polymer_count_ = 0;  // observables before momentum_x
  std::unique_ptr<FluidParticles> fluid_;
  std::vector<double> profile_sum_ = std::vector<double>(profile_bins, 0.0);
  std::uint64_t profile_samples_ = 0;
  mutable bool finite_ = true;
};

}  // namespace

std::unique_ptr<Method> make_sph_method(const Scene& scene) {
  const FluidParticleParameters p = fluid_parameters(scene);
  // State arrays of about 20 (2D) to 32 (3D) doubles per particle, D doubles per dumbbell,
  // and a neighbour list of about 1.3^D times the neighbours inside r_c (4 bytes each).
  const int d = scene.dimension;
  const double ball = d == 2 ? M_PI * p.cutoff * p.cutoff : 4.0 / 3.0 * M_PI * std::pow(p.cutoff, 3);
  const double m = static_cast<double>(p.particles());
  const double list_entries = ball * std::pow(p.list_radius() / p.cutoff, d) * m;
  const double bytes = m * (d == 2 ? 20.0 : 32.0) * 8.0 + m * static_cast<double>(p.dumbbells) * d * 8.0 +
                       list_entries * 4.0;
  require_memory(bytes, "the " + std::to_string(p.particles()) + " SPH particles");
  return std::make_unique<SphMethod>(scene, p);
}

}  // namespace qflow::compare
