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

namespace {
void sincos_library(const double* theta, double* cos_out, double* sin_out, std::size_t n) noexcept {
  for (std::size_t r = 0; r < n; ++r) {
    cos_out[r] = std::cos(theta[r]);
    sin_out[r] = std::sin(theta[r]);
  }
}
}  // namespace

SincosFunction sincos_function(SincosKernel kernel) noexcept {
  return kernel == SincosKernel::sleef_avx ? &sincos_batch_sleef_avx : &sincos_library;
}

}  // namespace cotrack
