// SLEEF's four-wide sincos. This file alone is compiled with -mavx (CMakeLists.txt), and
// sincos_batch.cpp calls it only when the CPU has AVX.

#include <immintrin.h>
#include <sleef.h>

#include <cstddef>

namespace cotrack {

void sincos_batch_sleef_avx(const double* theta, double* cos_out, double* sin_out, std::size_t n) noexcept {
  std::size_t r = 0;
  for (; r + 4 <= n; r += 4) {
    const Sleef___m256d_2 cs = Sleef_sincosd4_u10(_mm256_loadu_pd(theta + r));
    _mm256_storeu_pd(sin_out + r, cs.x);
    _mm256_storeu_pd(cos_out + r, cs.y);
  }
  if (r < n) {  // the tail, padded with zeros: each lane is computed the same way
    alignas(32) double in[4] = {0, 0, 0, 0}, s[4], c[4];
    for (std::size_t q = 0; r + q < n; ++q) in[q] = theta[r + q];
    const Sleef___m256d_2 cs = Sleef_sincosd4_u10(_mm256_load_pd(in));
    _mm256_store_pd(s, cs.x);
    _mm256_store_pd(c, cs.y);
    for (std::size_t q = 0; r + q < n; ++q) sin_out[r + q] = s[q], cos_out[r + q] = c[q];
  }
}

}  // namespace cotrack
