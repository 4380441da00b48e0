#include "cotrack/sim/sincos_batch.hpp"

#include <cmath>

namespace cotrack {

// In sincos_batch_avx.cpp, the only file compiled with -mavx: nothing of it runs unless
// the CPU has AVX.
void sincos_batch_sleef_avx(const double* theta, double* cos_out, double* sin_out, std::size_t n) noexcept;

bool sincos_kernel_available(SincosKernel kernel) noexcept {
  switch (kernel) {
    case SincosKernel::library: return true;
    case SincosKernel::sleef_avx: return __builtin_cpu_supports("avx");
  }
  return false;
}

SincosKernel default_sincos_kernel() noexcept {
  static const SincosKernel chosen =
      sincos_kernel_available(SincosKernel::sleef_avx) ? SincosKernel::sleef_avx : SincosKernel::library;
  return chosen;
}

void sincos_batch(SincosKernel kernel, const double* theta, double* cos_out, double* sin_out, std::size_t n) noexcept {
  if (kernel == SincosKernel::sleef_avx) {
    sincos_batch_sleef_avx(theta, cos_out, sin_out, n);
    return;
  }
  for (std::size_t r = 0; r < n; ++r) {
    cos_out[r] = std::cos(theta[r]);
    sin_out[r] = std::sin(theta[r]);
  }
}

void sincos_batch(const double* theta, double* cos_out, double* sin_out, std::size_t n) noexcept {
  sincos_batch(default_sincos_kernel(), theta, cos_out, sin_out, n);
}

}  // namespace cotrack
