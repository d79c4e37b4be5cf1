#pragma once
// The standard error of a time average. The samples of a run's steady window are correlated in
// time, so the variance of their mean is not sd^2 / n but sd^2 2 tau_int / n, with tau_int the
// integrated autocorrelation time (in samples)
//
//   tau_int = 1/2 + sum_{t >= 1} rho(t),     rho(t) = C(t) / C(0)
//
// (Sokal, "Monte Carlo methods in statistical mechanics", Cargese lectures 1996, Eq. 2.19-2.21;
// for AR(1) with coefficient phi, tau_int = (1 + phi) / (2 (1 - phi))). Three estimators:
//
//  - autocorrelation: rho(t) by FFT (FFTW, zero-padded, O(n log n)) and tau_int summed up to
//    Sokal's self-consistent window, the smallest M with M >= c tau_int(M) (c = 6): the sum
//    then holds all but about e^-c of an exponential tail while its variance,
//    2 (2 M + 1) / n tau_int^2, stays small.
//  - blocking: the Flyvbjerg-Petersen transformation (J. Chem. Phys. 91, 461, 1989), pairs of
//    samples averaged again and again; its standard error rises with the block size to a
//    plateau. The block size taken is the smallest B = 2^k with B^3 > 2 n (sigma_k / sigma_0)^4
//    (Lee, Conduit, Nemec, Lopez Rios, Drummond, Phys. Rev. E 83, 066706, 2011, Eq. 14), where
//    (sigma_k / sigma_0)^2 estimates 2 tau_int.
//  - blocks: B fixed contiguous blocks, sd(block means) / sqrt(B): right only when each block
//    is far longer than tau_int, which nothing checks (kept for comparison and for older runs).
//
// A window is trusted only when it holds many correlation times: `converged` asks for
// tau_int <= n / 50 (at least 25 effective samples) and a Sokal window within the series.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace qflow::compare {

// rho(t) for t = 0 .. n-1, C(t) = (1/n) sum_{i < n - t} (x_i - mean)(x_{i+t} - mean), by FFT.
// A constant series (C(0) = 0) gives rho = 1 at t = 0 and 0 elsewhere.
std::vector<double> autocorrelation(const std::vector<double>& samples);

// C(t) itself, t = 0 .. n-1, the autocovariance of the same definition (Green-Kubo integrands).
std::vector<double> autocovariance(const std::vector<double>& samples);

// S(t) = sum_{i < n - t} x_i x_{i+t}, t = 0 .. n-1, by FFT, the series taken as it is (no mean
// subtracted, no normalisation): autocovariance() is S of the deviations over n.
std::vector<double> lagged_products(const std::vector<double>& x);

struct AutocorrelationEstimate {
  double mean = 0.0;
  double variance = 0.0;            // C(0), the samples' variance (1/n)
  double tau_int = 0.5;             // integrated autocorrelation time [samples]
  std::size_t window = 0;           // Sokal's M [samples]
  bool window_found = false;        // M >= c tau_int(M) was reached inside the series
  double standard_error = 0.0;      // sqrt(C(0) 2 tau_int / n)
};

// Sokal's self-consistent window with c = `window_factor`. Throws std::invalid_argument for
// fewer than 2 samples.
AutocorrelationEstimate integrated_autocorrelation(const std::vector<double>& samples, double window_factor = 6.0);

struct BlockingEstimate {
  double standard_error = 0.0;       // at the chosen level (the last level without a plateau)
  std::size_t block_size = 1;        // 2^level samples per block
  bool plateau = false;              // the Lee et al. criterion was met
  std::vector<double> standard_error_by_level;  // level k: blocks of 2^k samples
};

// Flyvbjerg-Petersen repeated halving, down to 2 blocks. Throws for fewer than 2 samples.
BlockingEstimate blocking_transformation(const std::vector<double>& samples);

struct BlockEstimate {
  double mean = 0.0;
  double standard_error = 0.0;
  std::size_t samples = 0;  // samples used (a remainder at the start of the window is dropped)
  std::size_t blocks = 0;
};

// Throws std::invalid_argument when there are fewer samples than blocks or blocks < 2.
BlockEstimate block_average(const std::vector<double>& samples, std::size_t blocks);

// Which estimator gives an observable's reported standard error (scene key statistics.error).
enum class ErrorEstimator { autocorrelation, blocking, blocks };

// Everything qflow reports about one observable's window: the mean, every estimator's standard
// error, and how far the window can be trusted.
struct MeanEstimate {
  double mean = 0.0;
  double standard_error = 0.0;                 // the chosen estimator's
  double standard_error_autocorrelation = 0.0;
  double standard_error_blocking = 0.0;
  double standard_error_blocks = 0.0;          // statistics.blocks fixed blocks
  double tau_int = 0.5;                        // [samples]
  double effective_samples = 0.0;              // n / (2 tau_int)
  bool converged = false;                      // tau_int <= n / 50 and the Sokal window found
};

// A trusted window spans at least this many integrated autocorrelation times (tau_int <= n / 50).
inline constexpr double kConvergedCorrelationTimes = 50.0;

MeanEstimate estimate_mean(const std::vector<double>& samples, ErrorEstimator estimator, std::size_t blocks);

}  // namespace qflow::compare
