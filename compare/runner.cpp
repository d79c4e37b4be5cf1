#include "compare/runner.h"

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>

#include "compare/hdf5.h"
#include "compare/method.h"
#include "compare/resources.h"
#include "compare/statistics.h"
#include "compare/summary.h"

namespace qflow::compare {

namespace fs = std::filesystem;

void write_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.string() + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  fs::rename(temporary, path);
}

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

void write_result_file(const fs::path& path, const Scene& scene, const RunRecord& record,
                       const Recorder& recorder, const Method& method) {
  const fs::path temporary = path.string() + ".partial";
  {
    hdf5::File file(temporary.string());
    const hdf5::Group root = file.root();
    root.attribute("qflow_version", std::string(qflow_version));
    root.attribute("method", record.method);
    root.attribute("status", record.status);
    root.attribute("scene", scene.to_toml());
    if (record.failure_reason) root.attribute("failure_reason", *record.failure_reason);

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
    method.write_state(root.group("state"));
    file.flush();
  }
  fs::rename(temporary, path);
}

}  // namespace

RunRecord run_scene(const Scene& scene, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  reset_peak_rss();
  const MethodInfo& info = find_method(scene.method);
  const std::unique_ptr<Method> method = info.build(scene);  // SceneError: nothing created yet

  RunRecord record;
  record.method = scene.method;
  record.label = scene.method;
  record.directory = options.directory.string();
  record.groups = method->groups();
  record.cost.threads = omp_get_max_threads();

  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  Recorder recorder(method->observable_names());
  std::vector<double> values;
  Progress progress(!options.quiet, scene.time.steps, scene.time.dt);

  method->observe(values);
  recorder.add_series_point(method->time(), values, *method);
  for (std::uint64_t n = 1; n <= scene.time.steps; ++n) {
    method->step();
    const bool sample = n % scene.statistics.sample_every == 0;
    const bool series_point = n % scene.output.series_every == 0 || n == scene.time.steps;
    if (sample || series_point) method->observe(values);
    if (auto reason = method->instability()) {
      record.status = "unstable";
      record.failure_reason = *reason;
      record.failure_time = method->time();
      break;
    }
    if (series_point) recorder.add_series_point(method->time(), values, *method);
    if (sample && method->time() > scene.statistics.discard + 1e-12 * scene.time.dt) {
      recorder.add_window_sample(values);
    }
    progress.update(n);
  }

  record.cost.steps = method->steps_taken();
  record.cost.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  record.cost.cpu_s = process_cpu_seconds() - cpu_start;
  record.cost.peak_rss_mb = peak_rss_mb();

  for (std::size_t k = 0; k < recorder.names.size(); ++k) {
    ObservableResult o;
    o.name = recorder.names[k];
    o.reference = method->steady_reference(k);
    if (record.status == "ok") {
      const BlockEstimate estimate = block_average(recorder.window_samples[k], scene.statistics.blocks);
      o.mean = estimate.mean;
      o.standard_error = estimate.standard_error;
    } else {
      o.mean = o.standard_error = std::nan("");  // an unstable run has no averages to report
    }
    record.observables.push_back(o);
    record.series.push_back({o.name, recorder.series_time, recorder.series_value[k],
                             recorder.series_reference[k]});
  }
  for (auto& o : method->run_observables()) record.observables.push_back(std::move(o));

  fs::create_directories(options.directory);
  write_result_file(options.directory / "result.h5", scene, record, recorder, *method);
  write_file_atomically(options.directory / "summary.json", summary_json(record, scene).dump(2) + "\n");
  return record;
}

}  // namespace qflow::compare
