#include "compare/green_kubo.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "compare/statistics.h"

namespace qflow::compare {
namespace {

// int_0^{t_L} g(t) e^(i omega t) dt of the piecewise-linear g through g_k at t_k = k h, exactly:
// on [t0, t1], g = g0 + s (t - t0) with s = (g1 - g0) / h, and
//   int e^(i w t) dt = (E1 - E0) / (i w),  int (t - t0) e^(i w t) dt = h E1 / (i w) - (E1 - E0) / (i w)^2,
// E = e^(i w t). (A trapezoid on the oscillating product would lose (omega h)^2 / 12.)
std::complex<double> fourier_integral(const std::vector<double>& g, double h, double omega) {
  const std::complex<double> iw(0.0, omega);
  std::complex<double> sum = 0.0, e0 = 1.0;
  for (std::size_t k = 0; k + 1 < g.size(); ++k) {
    const std::complex<double> e1 = std::polar(1.0, omega * h * static_cast<double>(k + 1));
    const double slope = (g[k + 1] - g[k]) / h;
    sum += g[k] * (e1 - e0) / iw + slope * (h * e1 / iw - (e1 - e0) / (iw * iw));
    e0 = e1;
  }
  return sum;
}

// Trapezoid int_0^{t_L} g dt on t_k = k h.
double trapezoid(const std::vector<double>& g, double h) {
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < g.size(); ++k) sum += 0.5 * (g[k] + g[k + 1]);
  return sum * h;
}

// Mean and standard error sd / sqrt(B) of B independent block values.
std::pair<double, double> block_mean(const std::vector<double>& values) {
  const double b = static_cast<double>(values.size());
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= b;
  double squares = 0.0;
  for (double v : values) squares += (v - mean) * (v - mean);
  return {mean, std::sqrt(squares / (b - 1.0) / b)};
}

}  // namespace

std::vector<double> green_kubo_frequencies() {
  std::vector<double> omega;
  for (int k = -4; k <= 4; ++k) omega.push_back(std::pow(10.0, k / 4.0));
  return omega;
}

GreenKuboCurves green_kubo(const std::vector<double>& tau_xy, const GreenKuboInput& input) {
  const double h = input.sample_interval;
  const std::size_t blocks = input.blocks;
  const std::size_t lags = static_cast<std::size_t>(std::floor(input.max_lag / h + 1e-9));
  const std::size_t block_samples = blocks > 0 ? tau_xy.size() / blocks : 0;
  if (blocks < 2 || block_samples <= lags || lags < 1) {
    throw std::invalid_argument("green_kubo: " + std::to_string(tau_xy.size()) + " samples in " +
                                std::to_string(blocks) + " blocks for " + std::to_string(lags) +
                                " lags (max_lag / sample interval): need at least 2 blocks, each longer than the lags");
  }
  const std::size_t start = tau_xy.size() - blocks * block_samples;  // the remainder dropped, at the start
  double mean = 0.0;
  for (std::size_t i = start; i < tau_xy.size(); ++i) mean += tau_xy[i];
  mean /= static_cast<double>(blocks * block_samples);

  const std::vector<double> omega = green_kubo_frequencies();
  std::vector<std::vector<double>> modulus(lags + 1), storage(omega.size()), loss(omega.size());
  std::vector<double> viscosity;
  for (std::size_t b = 0; b < blocks; ++b) {
    std::vector<double> deviations(block_samples);
    for (std::size_t i = 0; i < block_samples; ++i) deviations[i] = tau_xy[start + b * block_samples + i] - mean;
    const std::vector<double> sums = lagged_products(deviations);
    std::vector<double> g(lags + 1);
    for (std::size_t t = 0; t <= lags; ++t) {
      g[t] = input.factor * sums[t] / static_cast<double>(block_samples - t);  // Green-Kubo G_b(t)
      modulus[t].push_back(g[t]);
    }
    viscosity.push_back(trapezoid(g, h));  // eta_p = int G dt
    for (std::size_t w = 0; w < omega.size(); ++w) {
      const std::complex<double> transform = omega[w] * fourier_integral(g, h, omega[w]);
      storage[w].push_back(transform.imag());  // G' = omega int G sin(omega t) dt
      loss[w].push_back(transform.real());     // G'' = omega int G cos(omega t) dt
    }
  }

  GreenKuboCurves c;
  c.cutoff = static_cast<double>(lags) * h;
  c.blocks = blocks;
  const double g0 = input.modulus;
  for (std::size_t t = 0; t <= lags; ++t) {
    const auto [g, se] = block_mean(modulus[t]);
    c.lag.push_back(static_cast<double>(t) * h);
    c.modulus.push_back(g);
    c.modulus_stderr.push_back(se);
    c.modulus_reference.push_back(g0 * std::exp(-c.lag.back()));  // Hookean G(t) = n kT e^(-t/lambda_H)
  }
  std::tie(c.viscosity, c.viscosity_stderr) = block_mean(viscosity);
  c.viscosity_reference = g0;  // eta_p = n kT lambda_H (MODEL.md section 6)
  for (std::size_t w = 0; w < omega.size(); ++w) {
    const double wl = omega[w];  // omega lambda_H
    c.omega.push_back(omega[w]);
    std::tie(c.storage.emplace_back(), c.storage_stderr.emplace_back()) = block_mean(storage[w]);
    std::tie(c.loss.emplace_back(), c.loss_stderr.emplace_back()) = block_mean(loss[w]);
    c.storage_reference.push_back(g0 * wl * wl / (1.0 + wl * wl));  // Maxwell G'
    c.loss_reference.push_back(g0 * wl / (1.0 + wl * wl));          // Maxwell G''
  }
  return c;
}

}  // namespace qflow::compare
