#include "compare/statistics.h"

#include <fftw3.h>

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace qflow::compare {

namespace {

void require_samples(const std::vector<double>& samples, const char* what) {
  if (samples.size() < 2) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(samples.size()) +
                                " samples; at least 2 are needed");
  }
}

double sample_mean(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};

// The forward and backward plans of one padded length, made once (planning costs more than a
// transform) and kept for the process; FFTW's planner is not thread-safe (its manual, "Thread
// safety"), so the cache is locked, while the new-array execute functions are safe from any
// thread on arrays of fftw_malloc's alignment.
struct Plans {
  fftw_plan forward, backward;
};

// The cache, whose plans (and FFTW's own planning data) are freed at the process's end.
struct PlanCache {
  std::mutex mutex;
  std::map<std::size_t, Plans> plans;
  ~PlanCache() {
    for (auto& [length, p] : plans) fftw_destroy_plan(p.forward), fftw_destroy_plan(p.backward);
    fftw_cleanup();
  }
};

Plans plans_for(std::size_t padded) {
  static PlanCache cache_of_process;
  const std::lock_guard<std::mutex> lock(cache_of_process.mutex);
  auto& cache = cache_of_process.plans;
  if (auto found = cache.find(padded); found != cache.end()) return found->second;
  const std::size_t modes = padded / 2 + 1;
  std::unique_ptr<double, FftwFree> real(fftw_alloc_real(padded));
  std::unique_ptr<fftw_complex, FftwFree> spectrum(fftw_alloc_complex(modes));
  const Plans plans{fftw_plan_dft_r2c_1d(static_cast<int>(padded), real.get(), spectrum.get(), FFTW_ESTIMATE),
                    fftw_plan_dft_c2r_1d(static_cast<int>(padded), spectrum.get(), real.get(), FFTW_ESTIMATE)};
  cache.emplace(padded, plans);
  return plans;
}

}  // namespace

// Wiener-Khinchin: the series zero-padded to a power of two >= 2n (so that the circular
// correlation of the padded series is the linear one), |FFT|^2, inverse FFT. FFTW_ESTIMATE
// plans depend on the size alone, so the result is the same bits in every run. The sums come
// out divided by `divisor` (n for the autocovariance), in one rounding with FFTW's 1/padded.
namespace {
std::vector<double> lagged_products_over(const std::vector<double>& x, double divisor) {
  const std::size_t n = x.size();
  std::size_t padded = 1;
  while (padded < 2 * n) padded *= 2;
  const std::size_t modes = padded / 2 + 1;
  const Plans plans = plans_for(padded);
  std::unique_ptr<double, FftwFree> real(fftw_alloc_real(padded));
  std::unique_ptr<fftw_complex, FftwFree> spectrum(fftw_alloc_complex(modes));
  for (std::size_t i = 0; i < padded; ++i) real.get()[i] = i < n ? x[i] : 0.0;
  fftw_execute_dft_r2c(plans.forward, real.get(), spectrum.get());
  for (std::size_t k = 0; k < modes; ++k) {
    double* z = spectrum.get()[k];
    z[0] = z[0] * z[0] + z[1] * z[1];
    z[1] = 0.0;
  }
  fftw_execute_dft_c2r(plans.backward, spectrum.get(), real.get());  // padded times the circular correlation
  std::vector<double> sums(n);
  const double scale = 1.0 / (static_cast<double>(padded) * divisor);
  for (std::size_t t = 0; t < n; ++t) sums[t] = real.get()[t] * scale;
  return sums;
}
}  // namespace

std::vector<double> lagged_products(const std::vector<double>& x) {
  require_samples(x, "lagged_products");
  return lagged_products_over(x, 1.0);
}

std::vector<double> autocovariance(const std::vector<double>& samples) {
  require_samples(samples, "autocovariance");
  const double mean = sample_mean(samples);
  std::vector<double> deviations(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) deviations[i] = samples[i] - mean;
  return lagged_products_over(deviations, static_cast<double>(samples.size()));
}

std::vector<double> autocorrelation(const std::vector<double>& samples) {
  std::vector<double> rho = autocovariance(samples);
  const double c0 = rho[0];
  for (double& r : rho) r = c0 > 0.0 ? r / c0 : 0.0;
  rho[0] = 1.0;
  return rho;
}

AutocorrelationEstimate integrated_autocorrelation(const std::vector<double>& samples, double window_factor) {
  require_samples(samples, "integrated autocorrelation time");
  const std::vector<double> covariance = autocovariance(samples);
  AutocorrelationEstimate e;
  const std::size_t n = samples.size();
  e.mean = sample_mean(samples);
  e.variance = covariance[0];
  if (!(e.variance > 0.0)) {  // a constant series: no fluctuation, nothing correlated
    e.window_found = true;
    return e;
  }
  double tau = 0.5;
  std::size_t m = 1;
  for (; m < n; ++m) {
    tau += covariance[m] / e.variance;
    if (static_cast<double>(m) >= window_factor * tau) {
      e.window_found = true;
      break;
    }
  }
  e.window = std::min(m, n - 1);
  // An anticorrelated series can sum below zero; its mean is then better known than that of
  // independent samples, but not better than one sample's worth of the whole series.
  e.tau_int = std::max(tau, 0.5 / static_cast<double>(n));
  e.standard_error = std::sqrt(e.variance * 2.0 * e.tau_int / static_cast<double>(n));
  return e;
}

BlockingEstimate blocking_transformation(const std::vector<double>& samples) {
  require_samples(samples, "blocking transformation");
  const double n0 = static_cast<double>(samples.size());
  BlockingEstimate e;
  std::vector<double> x = samples;
  double variance0 = 0.0;
  for (std::size_t level = 0, size = 1; x.size() >= 2; ++level, size *= 2) {
    // sigma_k^2 = c0 / (n' - 1): the variance of the mean if the n' blocks were independent.
    const double mean = sample_mean(x);
    double squares = 0.0;
    for (double v : x) squares += (v - mean) * (v - mean);
    const double blocks = static_cast<double>(x.size());
    const double variance_of_mean = squares / blocks / (blocks - 1.0);
    const double se = std::sqrt(variance_of_mean);
    e.standard_error_by_level.push_back(se);
    if (level == 0) variance0 = variance_of_mean;
    const double ratio2 = variance0 > 0.0 ? variance_of_mean / variance0 : 1.0;
    if (!e.plateau && std::pow(static_cast<double>(size), 3) > 2.0 * n0 * ratio2 * ratio2) {
      e.plateau = true;
      e.standard_error = se;
      e.block_size = size;
    }
    std::vector<double> halved(x.size() / 2);
    for (std::size_t i = 0; i < halved.size(); ++i) halved[i] = 0.5 * (x[2 * i] + x[2 * i + 1]);
    x = std::move(halved);
  }
  if (!e.plateau) {  // the series is too short for the criterion: the largest blocks there are
    e.standard_error = e.standard_error_by_level.back();
    e.block_size = std::size_t{1} << (e.standard_error_by_level.size() - 1);
  }
  return e;
}

BlockEstimate block_average(const std::vector<double>& samples, std::size_t blocks) {
  if (blocks < 2 || samples.size() < blocks) {
    throw std::invalid_argument("block average: " + std::to_string(samples.size()) +
                                " samples cannot fill " + std::to_string(blocks) + " blocks");
  }
  const std::size_t length = samples.size() / blocks;
  const std::size_t first = samples.size() - length * blocks;  // drop the oldest remainder
  std::vector<double> means(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < length; ++i) sum += samples[first + b * length + i];
    means[b] = sum / static_cast<double>(length);
  }
  double mean = 0.0;
  for (double m : means) mean += m;
  mean /= static_cast<double>(blocks);
  double squares = 0.0;
  for (double m : means) squares += (m - mean) * (m - mean);
  const double variance_of_block_means = squares / static_cast<double>(blocks - 1);
  return {mean, std::sqrt(variance_of_block_means / static_cast<double>(blocks)), length * blocks,
          blocks};
}

MeanEstimate estimate_mean(const std::vector<double>& samples, ErrorEstimator estimator, std::size_t blocks) {
  const AutocorrelationEstimate correlation = integrated_autocorrelation(samples);
  const BlockingEstimate blocking = blocking_transformation(samples);
  const BlockEstimate fixed = block_average(samples, blocks);
  MeanEstimate e;
  e.mean = estimator == ErrorEstimator::blocks ? fixed.mean : correlation.mean;
  e.standard_error_autocorrelation = correlation.standard_error;
  e.standard_error_blocking = blocking.standard_error;
  e.standard_error_blocks = fixed.standard_error;
  e.standard_error = estimator == ErrorEstimator::autocorrelation ? correlation.standard_error
                     : estimator == ErrorEstimator::blocking      ? blocking.standard_error
                                                                  : fixed.standard_error;
  e.tau_int = correlation.tau_int;
  const double n = static_cast<double>(samples.size());
  e.effective_samples = n / (2.0 * correlation.tau_int);
  e.converged = correlation.window_found && correlation.tau_int <= n / kConvergedCorrelationTimes;
  return e;
}

}  // namespace qflow::compare
