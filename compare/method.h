#pragma once
// The one interface every method implements (DESIGN.md "The data path"): built from a scene,
// it advances in steps, reports named observables with their exact references, says when its
// state has become unstable, and writes its state. The runner never special-cases a method.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "compare/hdf5.h"
#include "compare/run_record.h"
#include "compare/scene.h"
#include "ranks/team.h"

namespace qflow::compare {

class Method {
 public:
  virtual ~Method() = default;

  virtual void step() = 0;
  virtual std::uint64_t steps_taken() const = 0;
  virtual double time() const = 0;  // reduced (lambda_H)

  // Names of the observables, fixed for the run; observe() fills their values in that order.
  virtual const std::vector<std::string>& observable_names() const = 0;
  virtual void observe(std::vector<double>& values) const = 0;

  // The exact value of observable k in the steady state, and along the run at time t
  // (nullopt where none is known).
  virtual std::optional<double> steady_reference(std::size_t k) const = 0;
  virtual std::optional<double> reference_at(std::size_t k, double t) const = 0;

  // Why the current state is unstable (non-finite values, FENE extension reached, ...), or
  // nullopt while it is sound. Checked by the runner after every step.
  virtual std::optional<std::string> instability() const = 0;

  // True for a deterministic solver: its window averages carry no statistical error, so the
  // runner reports their standard error as 0 (what varies over the window is the solver's own
  // error, which the comparison with the reference judges). Default: a stochastic method.
  virtual bool noise_free() const { return false; }

  // V / (k_B T) in reduced units, the factor of the Green-Kubo relaxation modulus
  // G(t) = (V / k_B T) <tau_xy(t) tau_xy(0)> (compare/green_kubo.h): N / C3 for N independent
  // dumbbells whose mean extra stress is the observable tau_xy. nullopt for a method without
  // thermal fluctuations of independent dumbbells (a deterministic solver, shared noise): a
  // scene with green_kubo.max_lag > 0 is then refused. Default: nullopt.
  virtual std::optional<double> stress_fluctuation_factor() const { return std::nullopt; }

  // The run's dimensionless numbers (at least Wi), for summary.json.
  virtual std::map<std::string, double> groups() const = 0;

  // The full state (final state, or the last good state of an unstable run).
  virtual void write_state(const hdf5::Group& group) const = 0;

  // Observables of the whole run that are not steady-window averages (the peak of a start-up
  // curve, an rms error against an exact curve), with their standard errors (over
  // realisations, say). The runner appends them to the averaged observables. Default: none.
  virtual std::vector<ObservableResult> run_observables() const { return {}; }

  // Profiles in space recorded during the run (velocity profiles at a few times), for the
  // report. Default: none.
  virtual std::vector<Profile> profiles() const { return {}; }

  // Scatters recorded during the run (Q of every particle at a few times), for the report.
  // Default: none.
  virtual std::vector<Scatter> scatters() const { return {}; }

  // A snapshot of the state for visualisation (positions, velocities, Q: whatever the method
  // has), written every output.snapshot_every steps into its own group; the method also says
  // how ParaView should read it (an XDMF grid in the group's xdmf_grid attribute, which the
  // runner collects into DIR/snapshots.xdmf), or nothing if it has no snapshots.
  virtual void write_snapshot(const hdf5::Group& group) const { (void)group; }
  virtual bool has_snapshots() const { return false; }

  // Checkpoints (output.checkpoint_every): everything the method needs to continue exactly,
  // including the step counter that keys its noise. A method that cannot checkpoint says so,
  // and a scene asking it to is refused before the run.
  virtual bool can_checkpoint() const { return false; }
  virtual void write_checkpoint(const hdf5::Group& group) const { (void)group; }
  virtual void restore_checkpoint(const hdf5::Group& group) { (void)group; }
};

struct MethodInfo {
  std::string name;
  std::string summary;
  // A deterministic solver gives the same numbers for every seed: a comparison runs it once,
  // whatever compare.replicas says.
  bool deterministic = false;
  // polymer.dumbbells when the scene leaves it out: what the method models by default.
  std::uint64_t default_dumbbells = 10000;
  // Checks what the method needs of the scene (throwing SceneError) and builds it, its work
  // split over the team's ranks (DESIGN.md "One run over ranks"); a method that does not
  // split refuses a team of more than one rank. The refusals depend on the scene and the
  // team's size alone, so every rank of a team refuses alike.
  using Builder = std::function<std::unique_ptr<Method>(const Scene&, const ranks::Team&)>;
  Builder make;
  std::unique_ptr<Method> build(const Scene& scene, const ranks::Team& team = ranks::Team::alone()) const {
    return make(scene, team);
  }
  // The work of one of its steps in the scene, in units of one dumbbell's step of the ensemble
  // method (the figures of the benchmarks, to a factor of two): how the scheduler puts the
  // longest runs first (scheduler.h). Never used for anything a run reports.
  std::function<double(const Scene&)> estimated_work;
};

// The builder of a method whose run does not split over ranks, from its builder from the
// scene: on a team of more than one rank it refuses the scene (SceneError naming the key
// 'method'), saying `why` ("the sph method does not split over ranks (yet)") and what to do.
MethodInfo::Builder on_one_rank(const std::string& method, const std::string& why,
                                std::function<std::unique_ptr<Method>(const Scene&)> build);

// Every method, in the order reports list them.
const std::vector<MethodInfo>& registered_methods();
const MethodInfo& find_method(const std::string& name);  // throws SceneError if unknown

// Adds a method defined outside compare/ (a test's: tests/compare/test_method_exercise.cpp)
// after the built-in ones; it is then a choice of `method` and `compare.methods` like them.
// Register before the scenes that name it are read, never while runs are going on: the list
// is not locked, and a registration invalidates the references find_method returned. Throws
// std::invalid_argument for a name already registered, or without a name, builder (make) or
// estimated_work.
void register_method(MethodInfo method);

}  // namespace qflow::compare
