#pragma once
// The compaction of a neighbour-list row to its pairs inside r_c, for the thermal model's
// density pass (fluid/density.h, select_in_range): the entries whose F_ij > 0, in the list's order.
// Written once for any processor (keep_inside_one_at_a_time) and once with AVX-512 (VL) where
// the build has it (keep_inside): four entries per step, compressed into registers
// (vcompresspd, vpcompressd) and written by masked stores, which made the thermal step about
// 3% faster (bench/bench_sph.cpp). tests/particles/test_kernel_neighbours.cpp checks both against the
// definition.
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

namespace qflow::particles {

// Keeps the entries k < count with gradient[k] > 0: their neighbour[k] to kept[0, n) and their
// gradient[k] to gradient[0, n), in place (n <= k: entry k is read before anything overwrites
// it); returns n. Writes nothing at or beyond count. Without a branch: each entry is written just
// after the kept ones, where the next entry overwrites it unless the count advanced.
inline std::size_t keep_inside_one_at_a_time(const std::uint32_t* neighbour, double* gradient, std::size_t count,
                                             std::uint32_t* kept) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double f = gradient[k];
    kept[n] = neighbour[k];
    gradient[n] = f;
    n += f > 0.0;
  }
  return n;
}

// The same result as keep_inside_one_at_a_time.
inline std::size_t keep_inside(const std::uint32_t* neighbour, double* gradient, std::size_t count, std::uint32_t* kept) {
#if defined(__AVX512F__) && defined(__AVX512VL__)
  std::size_t n = 0;
  for (std::size_t k = 0; k < count; k += 4) {
    const auto present = static_cast<__mmask8>(count - k >= 4 ? 0xfu : (1u << (count - k)) - 1u);  // the row's last step
    const __m256d f = _mm256_maskz_loadu_pd(present, gradient + k);
    const __m128i j = _mm_maskz_loadu_epi32(present, neighbour + k);
    const __mmask8 inside = _mm256_mask_cmp_pd_mask(present, f, _mm256_setzero_pd(), _CMP_GT_OQ);
    const auto inside_count = static_cast<unsigned>(__builtin_popcount(inside));
    const auto leading = static_cast<__mmask8>((1u << inside_count) - 1u);  // the first inside_count lanes
    _mm256_mask_storeu_pd(gradient + n, leading, _mm256_maskz_compress_pd(inside, f));
    _mm_mask_storeu_epi32(kept + n, leading, _mm_maskz_compress_epi32(inside, j));
    n += inside_count;
  }
  return n;
#else
  return keep_inside_one_at_a_time(neighbour, gradient, count, kept);
#endif
}

}  // namespace qflow::particles
