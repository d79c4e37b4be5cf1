#pragma once
// What one run leaves for the comparison and the report: status, observables with their
// standard errors and exact references, dimensionless groups, cost, and time series.
// Filled by the runner (runner.h); read by summary.json/comparison.json writers and the report.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace qflow::compare {

// How far a steady-window average can be trusted (compare/statistics.h): its correlation time
// and every estimator's standard error.
struct WindowStatistics {
  double tau_int = 0.0;                      // integrated autocorrelation time [lambda_H]
  double effective_samples = 0.0;            // samples / (2 tau_int in samples)
  bool converged = false;                    // the window spans >= 50 tau_int
  double stderr_autocorrelation = 0.0, stderr_blocking = 0.0, stderr_blocks = 0.0;
};

// Independent replicas of one run (compare.replicas), combined: the mean of their means, with
// the standard error from their scatter beside the one the runs estimated within themselves.
struct ReplicaStatistics {
  std::size_t count = 0;
  double stderr_replicas = 0.0;              // sd(replica means) / sqrt(R)
  double stderr_within = 0.0;                // sqrt(sum of the runs' stderr^2) / R
  std::vector<double> means;                 // each replica's mean, in replica order
  // stderr_replicas / stderr_within: about 1 when the within-run estimator is calibrated.
  double calibration() const { return stderr_replicas / stderr_within; }
};

// A steady-window average of one observable (reduced units, MODEL.md section 5).
struct ObservableResult {
  std::string name;                  // DESIGN.md names: eta_p, psi1, tau_xy, n1, q2, q2_ratio, ...
  double mean = 0.0;
  double standard_error = 0.0;       // of the mean: statistics.error's estimate, or the replicas'
  std::optional<double> reference;   // exact value, where one is known
  std::optional<WindowStatistics> window = std::nullopt;     // for window averages of a noisy method
  std::optional<ReplicaStatistics> replicas = std::nullopt;  // for a combination of replicas
  // The exact time-dependent reference averaged over the window's samples, where the method
  // knows one (a start-up from equilibrium: the window may still hold part of it; over 3-10
  // lambda_H the Hookean psi_1 is 3.5% below its steady value there). What a window mean is
  // judged by (judged_reference); `reference` stays the steady value.
  std::optional<double> window_reference = std::nullopt;
};

// The exact value a window mean is compared with: the window-averaged reference where there is
// one, else the steady reference.
inline std::optional<double> judged_reference(const ObservableResult& o) {
  return o.window_reference ? o.window_reference : o.reference;
}

// A sampled time series, with the exact curve at the same times where one is known.
struct Series {
  std::string name;
  std::vector<double> time;
  std::vector<double> value;
  std::vector<double> reference;     // empty where no exact curve is known
};

// A profile in space at one time (u(y, t) of start-up Couette flow, say), with the exact
// profile at the same positions where one is known.
struct Profile {
  std::string name;
  double time = 0.0;
  std::vector<double> position;
  std::vector<double> value;
  std::vector<double> reference;     // empty where no exact profile is known
};

// Points in a plane at one time: the connector vectors (Q_x, Q_y) of every particle of an SPH
// run (sph.scatter_times; the seed paper's Fig. 7), with the exact covariance (xx, xy, yy) of
// the Gaussian distribution at that time where one is known.
struct Scatter {
  std::string name;
  double time = 0.0;
  std::vector<double> x, y;
  std::vector<double> reference_covariance;  // xx, xy, yy; empty where unknown
};

// Linear viscoelasticity by Green-Kubo at rest (compare/green_kubo.h): the relaxation modulus
// G(t) = (V / k_B T) <tau_xy(t) tau_xy(0)> at lags 0 .. max_lag, the polymer viscosity as its
// integral, and the storage and loss moduli on a grid of frequencies, each with its standard
// error from blocks of the window and the exact Hookean (Maxwell) curve. Reduced units: t in
// lambda_H, omega in 1/lambda_H, moduli in rho0 v0^2, viscosity in rho0 L0 v0.
struct GreenKuboCurves {
  std::vector<double> lag, modulus, modulus_stderr, modulus_reference;
  double cutoff = 0.0;               // upper limit of the integrals [lambda_H]
  std::size_t blocks = 0;            // blocks of the window the standard errors come from
  double viscosity = 0.0, viscosity_stderr = 0.0, viscosity_reference = 0.0;
  std::vector<double> omega, storage, storage_stderr, storage_reference;
  std::vector<double> loss, loss_stderr, loss_reference;
};

// Over several ranks (`mpirun -n R qflow run`): cpu_s and peak_rss_mb are the sums over the
// ranks, threads each rank's OpenMP threads.
struct Cost {
  double wall_s = 0.0;
  double cpu_s = 0.0;
  std::uint64_t steps = 0;
  int threads = 1;
  double peak_rss_mb = 0.0;
  int ranks = 1;  // the MPI ranks the run was split over
};

struct RunRecord {
  std::string label;                           // e.g. "ensemble shear_rate=1 dumbbells=10000"
  std::string method;
  std::string form;                            // its method's form (compare.<method>.forms), or empty
  std::string directory;                       // where result.h5 and summary.json are
  std::map<std::string, double> parameters;    // what the comparison varied for this run
  std::string status = "ok";                   // "ok", "unstable" or "failed"
  std::optional<std::string> failure_reason;
  std::optional<double> failure_time;
  std::vector<ObservableResult> observables;
  std::map<std::string, double> groups;        // Wi, C2, C3, ...
  Cost cost;
  std::vector<Series> series;
  std::vector<Profile> profiles;
  std::vector<Scatter> scatters;
  std::optional<GreenKuboCurves> green_kubo;   // green_kubo.max_lag > 0 (flow.type = "rest")

  const ObservableResult* observable(const std::string& name) const {
    for (const auto& o : observables)
      if (o.name == name) return &o;
    return nullptr;
  }
};

// One point of a stability map (compare/stability.h).
struct StabilityPoint {
  std::string method;
  double dt = 0.0, weissenberg = 0.0;
  std::string classification;              // "stable", "inaccurate", "unstable" or "refused"
  std::optional<std::string> reason;       // why unstable, inaccurate or refused
  std::optional<double> time;              // when an unstable run stopped [lambda_H]
  std::optional<double> relative_error;    // the largest, of a finished run
  std::string directory;                   // its result.h5 and summary.json
};

struct Comparison {
  std::string scene_name;
  std::string description;
  std::vector<RunRecord> runs;
  double wall_s = 0.0;
  std::vector<StabilityPoint> stability;   // the stability map, when the scene asks for one
  double stability_tolerance = 0.0;
};

}  // namespace qflow::compare
