#pragma once
// The adiabatic law's factor per step in the thermal model (particles/fluid/integrator.h,
// expand_adiabatically): theta_new = theta (rho_new / rho_old)^k.
#include <cmath>

namespace qflow::particles {

// y^k for y near 1, the adiabatic law's factor per step (k = (R + eps_p N)/c_v > 0): the
// binomial series sum_n C(k, n) x^n, x = y - 1, to n = 6 where |x| <= 2^-8 and 0 <= k <= 2
// (|C(k, n)| <= 1 there, so the remainder is below |x|^7 / (1 - |x|) < 2^-55.9, under half an
// ulp of y^k), std::pow elsewhere. A step changes a particle's density by far less than 2^-8;
// the series is a few times cheaper than pow, which took 3% of the thermal model's step
// (bench/bench_sph.cpp).
inline double power_near_one(double y, double k) {
  const double x = y - 1.0;
  if (!(std::abs(x) <= 0x1p-8) || !(k >= 0.0 && k <= 2.0)) return std::pow(y, k);
  constexpr double inverse[] = {1.0, 1.0 / 2.0, 1.0 / 3.0, 1.0 / 4.0, 1.0 / 5.0, 1.0 / 6.0};
  double coefficient[7] = {1.0};  // C(k, n) = C(k, n - 1) (k - n + 1) / n
  for (int n = 1; n <= 6; ++n) coefficient[n] = coefficient[n - 1] * (k - (n - 1)) * inverse[n - 1];
  double sum = coefficient[6];
  for (int n = 5; n >= 0; --n) sum = sum * x + coefficient[n];
  return sum;
}

}  // namespace qflow::particles
