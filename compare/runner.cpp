#include "compare/runner.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>

#include "compare/fault_injection.h"
#include "compare/green_kubo.h"
#include "compare/hdf5.h"
#include "compare/method.h"
#include "compare/resources.h"
#include "compare/statistics.h"
#include "compare/summary.h"

namespace qflow::compare {

namespace fs = std::filesystem;

fs::path default_run_directory(const std::string& scene_name) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  const fs::path base = fs::path("runs") / (scene_name + "-" + stamp);
  fs::path candidate = base;
  for (int k = 2; fs::exists(candidate); ++k) candidate = base.string() + "-" + std::to_string(k);
  return candidate;
}

namespace {

// Progress on stderr: a refreshed line on a terminal, a line every few seconds otherwise.
class Progress {
 public:
  Progress(bool enabled, std::uint64_t total_steps, double dt)
      : enabled_(enabled), terminal_(isatty(STDERR_FILENO) != 0), total_(total_steps), dt_(dt),
        start_(Clock::now()), last_(start_) {}

  void update(std::uint64_t step) {
    if (!enabled_) return;
    const auto now = Clock::now();
    const double since_last = std::chrono::duration<double>(now - last_).count();
    if (since_last < (terminal_ ? 0.5 : 5.0)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = elapsed * static_cast<double>(total_ - step) / static_cast<double>(step);
    std::fprintf(stderr, "%sstep %llu/%llu  t = %.4g lambda_H  elapsed %.0f s  ETA %.0f s%s",
                 terminal_ ? "\r" : "", static_cast<unsigned long long>(step),
                 static_cast<unsigned long long>(total_), static_cast<double>(step) * dt_, elapsed,
                 eta, terminal_ ? "   " : "\n");
    printed_ = true;
  }
  ~Progress() {
    if (enabled_ && terminal_ && printed_) std::fputc('\n', stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_, terminal_;
  std::uint64_t total_;
  double dt_;
  Clock::time_point start_, last_;
  bool printed_ = false;
};

// Time series and the samples of the averaging window, one column per observable.
struct Recorder {
  std::vector<std::string> names;
  std::vector<double> series_time;
  std::vector<std::vector<double>> series_value, series_reference;
  std::vector<std::vector<double>> window_samples;

  explicit Recorder(const std::vector<std::string>& observable_names)
      : names(observable_names), series_value(names.size()), series_reference(names.size()),
        window_samples(names.size()) {}

  void add_series_point(double t, const std::vector<double>& values, const Method& method) {
    series_time.push_back(t);
    for (std::size_t k = 0; k < names.size(); ++k) {
      series_value[k].push_back(values[k]);
      series_reference[k].push_back(method.reference_at(k, t).value_or(std::nan("")));
    }
  }
  void add_window_sample(const std::vector<double>& values) {
    for (std::size_t k = 0; k < names.size(); ++k) window_samples[k].push_back(values[k]);
  }
};

// result.h5's group green_kubo: G(t), G'(omega), G''(omega), with standard errors and exact curves.
void write_green_kubo(const hdf5::Group& group, const GreenKuboCurves& c) {
  group.attribute("units", std::string("reduced: lag in lambda_H, omega in 1/lambda_H, moduli in rho0 v0^2, "
                                       "eta_p in rho0 L0 v0"));
  group.attribute("cutoff", c.cutoff);
  group.attribute("blocks", static_cast<std::int64_t>(c.blocks));
  group.attribute("eta_p", c.viscosity);
  group.attribute("eta_p_stderr", c.viscosity_stderr);
  group.attribute("eta_p_reference", c.viscosity_reference);
  for (const auto& [name, values] : {std::pair<const char*, const std::vector<double>*>{"lag", &c.lag},
                                     {"G", &c.modulus}, {"G_stderr", &c.modulus_stderr},
                                     {"G_reference", &c.modulus_reference}, {"omega", &c.omega},
                                     {"storage", &c.storage}, {"storage_stderr", &c.storage_stderr},
                                     {"storage_reference", &c.storage_reference}, {"loss", &c.loss},
                                     {"loss_stderr", &c.loss_stderr}, {"loss_reference", &c.loss_reference}})
    group.write(name, *values);
}

// Writes one HDF5 output of the run (result.h5, a checkpoint, a snapshot) through `fill`, on
// every rank of the team alike, so that each takes part in the gathers the method's writes
// make (the dumbbells of a state): the leader's file under a temporary name, renamed into
// place once complete (a kill at any moment leaves the previous one intact), the other ranks'
// into a scratch file in memory, never on disk.
template <class Fill>
void write_output(const fs::path& path, const ranks::Team& team, Fill fill) {
  const fs::path temporary = path.string() + ".partial";
  {
    const hdf5::File file(team.leader() ? temporary.string() : path.string(),
                          team.leader() ? hdf5::File::Mode::create : hdf5::File::Mode::scratch);
    fill(file.root());
    file.flush();
  }
  if (team.leader()) fs::rename(temporary, path);
}

// result.h5. For an unstable run, `method` holds the last good state (Run::last_good_state).
void write_result_file(const fs::path& path, const ranks::Team& team, const Scene& scene, const RunRecord& record,
                       const Recorder& recorder, const Method& method) {
  write_output(path, team, [&](const hdf5::Group& root) {
    root.attribute("qflow_version", std::string(qflow_version));
    root.attribute("method", record.method);
    root.attribute("status", record.status);
    root.attribute("scene", scene.to_toml());
    if (record.failure_reason) root.attribute("failure_reason", *record.failure_reason);
    if (record.failure_time) root.attribute("failure_time", *record.failure_time);

    const hdf5::Group series = root.group("series");
    series.attribute("units", std::string("reduced (MODEL.md section 5): time in lambda_H"));
    series.write("time", recorder.series_time);
    for (std::size_t k = 0; k < recorder.names.size(); ++k) {
      series.write(recorder.names[k], recorder.series_value[k]);
      series.write(recorder.names[k] + "_reference", recorder.series_reference[k]);
    }
    const hdf5::Group observables = root.group("observables");
    for (const auto& o : record.observables) {
      const hdf5::Group g = observables.group(o.name);
      g.attribute("mean", o.mean);
      g.attribute("stderr", o.standard_error);
      g.attribute("reference", o.reference.value_or(std::nan("")));
    }
    if (record.green_kubo) write_green_kubo(root.group("green_kubo"), *record.green_kubo);
    method.write_state(root.group("state"));  // with its step and time
  });
}

// Snapshots (output.snapshot_every): DIR/snapshots/step-NNNNNNNNN.h5, the method's
// write_snapshot in group "snapshot" and the time at the root; then (the leader)
// DIR/snapshots.xdmf, the temporal collection of every snapshot in that folder built from their xdmf_grid
// attributes (@FILE@ and @GROUP@ standing for the file and group), which ParaView opens.
void write_snapshot(const fs::path& directory, const ranks::Team& team, const Method& method) {
  const fs::path folder = directory / "snapshots";
  if (team.leader()) fs::create_directories(folder);
  char name[40];
  std::snprintf(name, sizeof name, "step-%09llu.h5", static_cast<unsigned long long>(method.steps_taken()));
  write_output(folder / name, team, [&](const hdf5::Group& root) {
    root.attribute("time", method.time());
    method.write_snapshot(root.group("snapshot"));
  });
  if (!team.leader()) return;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".h5") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::ostringstream xdmf;
  xdmf << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
       << "<Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const fs::path& file_path : files) {
    const hdf5::File file(file_path.string(), hdf5::File::Mode::read);
    std::string grid = file.root().open("snapshot").read_string_attribute("xdmf_grid");
    for (const auto& [placeholder, text] : {std::pair<std::string, std::string>{"@FILE@", "snapshots/" + file_path.filename().string()},
                                            {"@GROUP@", "/snapshot"}}) {
      for (std::size_t at = grid.find(placeholder); at != std::string::npos; at = grid.find(placeholder, at + text.size()))
        grid.replace(at, placeholder.size(), text);
    }
    xdmf << "<Grid Name=\"" << file_path.stem().string() << "\" GridType=\"Uniform\"><Time Value=\""
         << file.root().read_double_attribute("time") << "\"/>" << grid << "</Grid>\n";
  }
  xdmf << "</Grid>\n</Domain>\n</Xdmf>\n";
  write_file_atomically(directory / "snapshots.xdmf", xdmf.str());
}

}  // namespace

namespace {

// The first observable that is not a finite number: a state gone bad whatever the method
// checks itself (DESIGN.md "Errors": an unstable run never reports garbage numbers).
std::optional<std::string> non_finite_observable(const std::vector<std::string>& names,
                                                 const std::vector<double>& values) {
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (!std::isfinite(values[k])) return "non-finite observable '" + names[k] + "'";
  }
  return std::nullopt;
}

// The recorder's columns in a checkpoint, and back.
void write_recorder(const hdf5::Group& group, const Recorder& recorder) {
  group.write("series_time", recorder.series_time);
  for (std::size_t k = 0; k < recorder.names.size(); ++k) {
    group.write("series_" + recorder.names[k], recorder.series_value[k]);
    group.write("reference_" + recorder.names[k], recorder.series_reference[k]);
    group.write("window_" + recorder.names[k], recorder.window_samples[k]);
  }
}

void read_recorder(const hdf5::Group& group, Recorder& recorder) {
  recorder.series_time = group.read_doubles("series_time");
  for (std::size_t k = 0; k < recorder.names.size(); ++k) {
    recorder.series_value[k] = group.read_doubles("series_" + recorder.names[k]);
    recorder.series_reference[k] = group.read_doubles("reference_" + recorder.names[k]);
    recorder.window_samples[k] = group.read_doubles("window_" + recorder.names[k]);
  }
}

// The sum over the team's ranks of one rank's figure (CPU seconds, peak memory), in rank order.
double team_total(const ranks::Team& team, double local) {
  double total = 0.0;
  for (double x : team.all_gather({local}, static_cast<std::size_t>(team.size()), 1)) total += x;
  return total;
}

// One run from its first (or restored) step to its end: the time loop, checkpoints, and the
// outputs. The cost of a restarted run adds that of the interrupted part.
//
// Over the ranks of a team (options.team; DESIGN.md "One run over ranks") every rank runs this
// same loop over its share of the method: the method's observations and instabilities are
// the same on every rank, so every rank makes the same decisions (stopping, checkpoints) and
// the same calls in the same order, collectives included. Only the leader writes files.
class Run {
 public:
  Run(const Scene& scene, const RunOptions& options)
      : scene_(scene), options_(options), method_(find_method(scene.method).build(scene, options.team)),
        recorder_(method_->observable_names()) {
    if (scene.output.checkpoint_every > 0 && !method_->can_checkpoint()) {
      throw SceneError("scene key 'output.checkpoint_every' = " +
                       std::to_string(scene.output.checkpoint_every) + ": the method '" +
                       scene.method + "' cannot write checkpoints yet; set it to 0");
    }
    if (scene.green_kubo.max_lag > 0.0) {
      const auto& names = recorder_.names;
      const auto tau = std::find(names.begin(), names.end(), "tau_xy");
      if (!method_->stress_fluctuation_factor() || tau == names.end()) {
        std::ostringstream lag;
        lag << scene.green_kubo.max_lag;
        throw SceneError("scene key 'green_kubo.max_lag' = " + lag.str() + ": the method '" + scene.method + "' has no thermal stress fluctuations of independent "
                         "dumbbells to correlate (Green-Kubo runs the ensemble, and sph with its isothermal model "
                         "and sph.dumbbell_noise = \"independent\"); set it to 0");
      }
      green_kubo_observable_ = static_cast<std::size_t>(tau - names.begin());
    }
    if (scene.output.snapshot_every > 0 && !method_->has_snapshots()) {
      throw SceneError("scene key 'output.snapshot_every' = " + std::to_string(scene.output.snapshot_every) +
                       ": the method '" + scene.method + "' writes no snapshots; set it to 0");
    }
  }

  void start() {
    std::vector<double> values;
    method_->observe(values);
    recorder_.add_series_point(method_->time(), values, *method_);
  }

  void restore(const hdf5::Group& root) {
    method_->restore_checkpoint(root.open("method"));
    read_recorder(root.open("recorder"), recorder_);
    last_good_step_ = method_->steps_taken();
    prior_wall_s_ = root.read_double_attribute("wall_s");
    prior_cpu_s_ = root.read_double_attribute("cpu_s");  // every rank's, by team_total
  }

  RunRecord finish() {
    const auto wall_start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_seconds();
    RunRecord record;
    record.method = scene_.method;
    record.label = scene_.method;
    record.directory = options_.directory.string();
    record.groups = method_->groups();
    record.cost.threads = omp_get_max_threads();
    record.cost.ranks = team().size();

    std::vector<double> values;
    Progress progress(!options_.quiet, scene_.time.steps, scene_.time.dt);
    for (std::uint64_t n = method_->steps_taken() + 1; n <= scene_.time.steps; ++n) {
      method_->step();
      const bool sample = n % scene_.statistics.sample_every == 0;
      const bool series_point = n % scene_.output.series_every == 0 || n == scene_.time.steps;
      const bool observed = sample || series_point;
      if (observed) {
        method_->observe(values);
        if (n == poisoned_step_) values.assign(values.size(), std::nan(""));
      }
      auto reason = method_->instability();
      if (!reason && observed) reason = non_finite_observable(recorder_.names, values);
      reason = leaders_decision(reason);
      if (reason) {
        record.status = "unstable";
        record.failure_reason = *reason;
        record.failure_time = method_->time();
        break;
      }
      // A step whose observations were checked too: the state the run falls back on.
      if (observed) last_good_step_ = n;
      if (series_point) recorder_.add_series_point(method_->time(), values, *method_);
      if (sample && method_->time() > scene_.statistics.discard + 1e-12 * scene_.time.dt) {
        recorder_.add_window_sample(values);
      }
      if (scene_.output.checkpoint_every > 0 && n % scene_.output.checkpoint_every == 0 &&
          n < scene_.time.steps) {
        write_checkpoint(prior_wall_s_ + seconds_since(wall_start),
                         prior_cpu_s_ + team_total(team(), process_cpu_seconds() - cpu_start));
      }
      if (scene_.output.snapshot_every > 0 && n % scene_.output.snapshot_every == 0) {
        write_snapshot(options_.directory, team(), *method_);
      }
      progress.update(n);
    }

    record.cost.steps = method_->steps_taken();
    record.cost.wall_s = prior_wall_s_ + seconds_since(wall_start);
    record.cost.cpu_s = prior_cpu_s_ + team_total(team(), process_cpu_seconds() - cpu_start);
    record.cost.peak_rss_mb = team_total(team(), peak_rss_mb());
    summarise(record);
    if (team().leader()) fs::create_directories(options_.directory);
    const std::unique_ptr<Method> last_good = record.status == "ok" ? nullptr : last_good_state();
    const Method& final_state = last_good ? *last_good : *method_;
    write_result_file(options_.directory / "result.h5", team(), scene_, record, recorder_, final_state);
    if (team().leader())
      write_file_atomically(options_.directory / "summary.json", summary_json(record, scene_).dump(2) + "\n");
    // A finished run needs no checkpoint; an unstable one keeps its last checkpoint, from
    // which `qflow restart` repeats the way to the instability.
    const fs::path checkpoint = options_.directory / "checkpoint.h5";
    if (record.status == "ok") {
      if (team().leader()) fs::remove(checkpoint);
    } else {
      std::ostringstream where;
      where << "; result.h5 holds the last good state, step " << final_state.steps_taken()
            << " (t = " << final_state.time() << " lambda_H)";
      *record.failure_reason += where.str();
    }
    return record;
  }

 private:
  const ranks::Team& team() const { return options_.team; }

  // Over ranks, whether the run stops is the leader's call, sent to every rank: a method may
  // hold a particle's values on the leader alone (sph over ranks: particles/fluid/decomposed_fluid.h),
  // and every rank must leave the loop at the same step.
  std::optional<std::string> leaders_decision(const std::optional<std::string>& reason) const {
    if (team().size() == 1) return reason;
    const std::string decision = team().broadcast(reason ? "1" + *reason : std::string("0"));
    if (decision[0] == '0') return std::nullopt;
    return decision.substr(1);
  }

  static double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  // An estimate's correlation time in lambda_H, from the sampling interval.
  WindowStatistics window_statistics(const MeanEstimate& e) const {
    const double interval = scene_.time.dt * static_cast<double>(scene_.statistics.sample_every);
    return {e.tau_int * interval, e.effective_samples, e.converged,
            e.standard_error_autocorrelation, e.standard_error_blocking, e.standard_error_blocks};
  }

  // The exact reference of observable k averaged over the window's `samples` samples, the last
  // multiples of statistics.sample_every up to time.steps (summarise: a finished run), where
  // the method has a time-dependent one at every sample (ObservableResult::window_reference).
  std::optional<double> window_reference(std::size_t k, std::size_t samples) const {
    const std::uint64_t every = scene_.statistics.sample_every, last = scene_.time.steps / every;
    if (samples == 0 || samples > last) return std::nullopt;
    double sum = 0.0;
    for (std::uint64_t j = last - samples + 1; j <= last; ++j) {
      const std::optional<double> r = method_->reference_at(k, static_cast<double>(j * every) * scene_.time.dt);
      if (!r || !std::isfinite(*r)) return std::nullopt;
      sum += *r;
    }
    return sum / static_cast<double>(samples);
  }

  // Averages of the window with their standard errors (statistics.error), the exact
  // references, the series and the method's own whole-run observables.
  void summarise(RunRecord& record) const {
    for (std::size_t k = 0; k < recorder_.names.size(); ++k) {
      ObservableResult o;
      o.name = recorder_.names[k];
      o.reference = method_->steady_reference(k);
      if (record.status == "ok") {
        const MeanEstimate estimate =
            estimate_mean(recorder_.window_samples[k], scene_.statistics.error, scene_.statistics.blocks);
        o.mean = estimate.mean;
        o.standard_error = method_->noise_free() ? 0.0 : estimate.standard_error;
        o.window_reference = window_reference(k, recorder_.window_samples[k].size());
        if (!method_->noise_free()) o.window = window_statistics(estimate);
      } else {
        o.mean = o.standard_error = std::nan("");  // an unstable run has no averages to report
      }
      record.observables.push_back(o);
      record.series.push_back({o.name, recorder_.series_time, recorder_.series_value[k],
                               recorder_.series_reference[k]});
    }
    if (scene_.green_kubo.max_lag > 0.0) add_green_kubo(record);
    for (auto& o : method_->run_observables()) {
      if (record.status != "ok") o.mean = o.standard_error = std::nan("");  // nor whole-run values
      record.observables.push_back(std::move(o));
    }
    record.profiles = method_->profiles();
    record.scatters = method_->scatters();
  }

  // Green-Kubo (green_kubo.h) from the window's tau_xy: the curves into the record, and eta_p by
  // Green-Kubo as the observable eta_p_green_kubo (NaN for an unstable run, like every average).
  void add_green_kubo(RunRecord& record) const {
    ObservableResult o{"eta_p_green_kubo", std::nan(""), std::nan(""), scene_.reduced.c3};
    if (record.status == "ok") {
      GreenKuboInput input;
      input.sample_interval = scene_.time.dt * static_cast<double>(scene_.statistics.sample_every);
      input.factor = *method_->stress_fluctuation_factor();
      input.max_lag = scene_.green_kubo.max_lag;
      input.blocks = scene_.green_kubo.blocks;
      input.modulus = scene_.reduced.c3;  // G0 = n kT
      record.green_kubo = green_kubo(recorder_.window_samples[*green_kubo_observable_], input);
      o.mean = record.green_kubo->viscosity;
      o.standard_error = record.green_kubo->viscosity_stderr;
    }
    record.observables.push_back(o);
  }

  // The state of the last good step of an unstable run, recomputed: the method is rebuilt,
  // restored from this run's checkpoint if that is not beyond the step, and advanced to it.
  // Every method is deterministic (its noise is keyed by the step), so this is the state the
  // run had, bit for bit, at the cost of at most output.checkpoint_every steps with
  // checkpoints, or of the run so far without.
  std::unique_ptr<Method> last_good_state() const {
    std::unique_ptr<Method> method = find_method(scene_.method).build(scene_, team());
    const fs::path checkpoint = options_.directory / "checkpoint.h5";
    if (method->can_checkpoint() && usable_checkpoint(checkpoint)) {
      const hdf5::File file(checkpoint.string(), hdf5::File::Mode::read);
      method->restore_checkpoint(file.root().open("method"));
    }
    while (method->steps_taken() < last_good_step_) method->step();
    return method;
  }

  // Whether the checkpoint at `path` is this run's and not beyond its last good step: as the
  // leader, which wrote it, sees it, on every rank.
  bool usable_checkpoint(const fs::path& path) const {
    bool usable = false;
    if (team().leader() && fs::exists(path)) {
      const hdf5::File file(path.string(), hdf5::File::Mode::read);
      const hdf5::Group root = file.root();
      usable = root.read_string_attribute("scene") == scene_.to_toml() &&
               static_cast<std::uint64_t>(root.read_int64_attribute("step")) <= last_good_step_;
    }
    return team().sum(usable ? 1 : 0) > 0;
  }

  // DIR/checkpoint.h5, written under a temporary name and renamed: a kill at any moment
  // leaves the previous checkpoint intact. The injected kills (fault_injection.h) strike the
  // leader, which writes it; the launcher then ends the other ranks.
  void write_checkpoint(double wall_s, double cpu_s) const {
    if (team().leader()) fs::create_directories(options_.directory);
    write_output(options_.directory / "checkpoint.h5", team(), [&](const hdf5::Group& root) {
      root.attribute("qflow_version", std::string(qflow_version));
      root.attribute("scene", scene_.to_toml());
      root.attribute("scene_name", scene_.name);
      root.attribute("step", static_cast<std::int64_t>(method_->steps_taken()));
      root.attribute("wall_s", wall_s);
      root.attribute("cpu_s", cpu_s);
      method_->write_checkpoint(root.group("method"));
      write_recorder(root.group("recorder"), recorder_);
      if (team().leader()) fault_injection::during_checkpoint_write(method_->steps_taken());
    });
    if (team().leader()) fault_injection::after_checkpoint(method_->steps_taken());
  }

  Scene scene_;
  RunOptions options_;
  std::unique_ptr<Method> method_;
  Recorder recorder_;
  double prior_wall_s_ = 0.0, prior_cpu_s_ = 0.0;
  std::uint64_t last_good_step_ = 0;  // the last step checked sound, observations included
  std::optional<std::size_t> green_kubo_observable_;  // tau_xy's column, with green_kubo.max_lag > 0
  std::optional<std::uint64_t> poisoned_step_ = fault_injection::poisoned_step();
};

}  // namespace

// Runs `run` (the time loop and the outputs). On a team of several ranks an error on one rank
// (a file it cannot write, memory) would leave the others waiting in a collective: it ends the
// whole job (MPI_Abort, exit status 1) once this rank has said why.
RunRecord on_every_rank(const ranks::Team& team, const std::function<RunRecord()>& run) {
  if (team.size() == 1) return run();
  try {
    return run();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "qflow: run failed on rank %d of %d: %s\n", team.rank(), team.size(), error.what());
    ranks::abort_job(1);
  }
}

RunRecord run_scene(const Scene& scene, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  reset_peak_rss();
  RunOptions agreed = options;
  agreed.directory = options.team.broadcast(options.directory.string());  // the leader's (a default one has the time)
  Run run(scene, agreed);  // SceneError: nothing created yet, on every rank alike (MethodInfo::build)
  return on_every_rank(agreed.team, [&] {
    run.start();
    return run.finish();
  });
}

RunRecord restart_run(const fs::path& directory, const RunOptions& options) {
  const fs::path path = directory / "checkpoint.h5";
  if (!fs::exists(path)) {
    throw SceneError("no checkpoint to restart from: '" + path.string() +
                     "' does not exist (a run writes one every output.checkpoint_every steps)");
  }
  if (options.threads > 0) omp_set_num_threads(options.threads);
  reset_peak_rss();
  const hdf5::File file(path.string(), hdf5::File::Mode::read);
  const hdf5::Group root = file.root();
  const Scene scene = parse_scene(root.read_string_attribute("scene"), root.read_string_attribute("scene_name"));
  RunOptions continued = options;
  continued.directory = directory;
  Run run(scene, continued);  // every rank reads the checkpoint and takes its share
  return on_every_rank(continued.team, [&] {
    run.restore(root);
    return run.finish();
  });
}

}  // namespace qflow::compare
