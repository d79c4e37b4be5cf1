#pragma once
// Linear viscoelasticity at rest by Green-Kubo (the `green-kubo` comparison case).
//
// The relaxation modulus is the equilibrium autocorrelation of the box's shear stress,
//   G(t) = (V / k_B T) <tau_xy(t) tau_xy(0)>                           (Green-Kubo)
// with the polymer viscosity eta_p = int_0^inf G dt and the storage and loss moduli
//   G'(omega) = omega int_0^inf G(t) sin(omega t) dt,  G''(omega) = omega int_0^inf G(t) cos(omega t) dt.
//
// Hookean dumbbells at rest (MODEL.md sections 2 and 5). In dumbbell units each component of Q
// is an Ornstein-Uhlenbeck process dQ_a = -Q_a/2 dt + dW_a with <Q_a(t) Q_a(0)> = e^(-t/2),
// and Q_x, Q_y are independent, so <Q_xQ_y(t) Q_xQ_y(0)> = e^(-t/2) e^(-t/2) = e^(-t/lambda_H),
// in 2D and in 3D alike (the z component never enters Q_x Q_y). With tau~ = (1/N) sum_i
// Q_x,i Q_y,i (stress in n kT) over N independent dumbbells the cross terms vanish:
// <tau~(t) tau~(0)> = e^(-t/lambda_H) / N, hence with V = N / n,
//   (V / kT) <tau(t) tau(0)> = (N / (n kT)) (n kT)^2 e^(-t/lambda_H) / N = n kT e^(-t/lambda_H).
// In the reduced units of MODEL.md section 5 tau_xy = C3 tau~ and n kT = C3, so
//   G(t) = (N / C3) <tau_xy(t) tau_xy(0)> = C3 e^(-t/lambda_H),   eta_p = C3 lambda_H = C3,
// the steady-shear eta_p of MODEL.md section 6, and G', G'' are the Maxwell forms
//   G' = G0 (omega lambda)^2 / (1 + (omega lambda)^2),  G'' = G0 omega lambda / (1 + (omega lambda)^2),
// G0 = C3. The factor V / (k_B T) = N / C3 is Method::stress_fluctuation_factor().
#include <cstddef>
#include <vector>

#include "compare/run_record.h"

namespace qflow::compare {

struct GreenKuboInput {
  double sample_interval = 0.0;  // time between the samples [lambda_H]
  double factor = 0.0;           // V / (k_B T) in reduced units (N / C3)
  double max_lag = 0.0;          // G(t) at lags 0 .. max_lag, the integrals' cut-off [lambda_H]
  std::size_t blocks = 0;        // equal blocks of the window for the standard errors
  double modulus = 0.0;          // G0 = n kT (C3) of the exact Hookean curve
};

// The frequencies of G'(omega), G''(omega): 10^(k/4), k = -4 .. 4, i.e. 0.1 .. 10 / lambda_H.
std::vector<double> green_kubo_frequencies();

// From the window samples of tau_xy (equally spaced): the samples minus their window mean are
// cut into `blocks` equal blocks (a remainder at the start is dropped); in each block
// G_b(t) = factor S_b(t) / (n_b - t), S_b the lagged products by FFT (statistics.h), unbiased
// given the mean; eta_b = int_0^max_lag G_b (trapezoid); G'_b, G''_b the exact transforms of
// the piecewise-linear G_b up to max_lag. Every quantity is the mean over the blocks with the
// standard error sd / sqrt(B): right when each block is far longer than lambda_H.
// Throws std::invalid_argument, naming the numbers, when a block holds no more samples than
// the lags, or for fewer than 2 blocks.
//
// Biases, all far below the standard errors at the sizes of scenes/green-kubo-rest.toml: the
// window mean subtracted lowers G(t) by about 2 eta_p / T (T the window; its standard error is
// about G0 sqrt(lambda_H / T)); the cut-off drops G0 e^(-max_lag) of eta_p; the trapezoid
// adds about h^2 / 12 of it (h the sample interval).
GreenKuboCurves green_kubo(const std::vector<double>& tau_xy, const GreenKuboInput& input);

}  // namespace qflow::compare
