#pragma once
// cos θ_r and sin θ_r of many angles at once: the one cos/sin per robot and interval of
// the fleet engine (fleet_engine.hpp), of θ_i(t_{k+1}).
//
// The C library evaluates one angle at a time (about 20 ns for cos and sin on the bench
// machine). SLEEF (Debian's libsleef), a vectorised math library, evaluates four doubles
// per AVX instruction stream with a guaranteed error of 1.0 ulp (its _u10 functions), at
// about 4 ns per angle. So on CPUs with AVX the batch goes to SLEEF's Sleef_sincosd4_u10
// (which itself picks its AVX, FMA4 or AVX2 code for the CPU at run time), elsewhere to
// std::cos / std::sin.
//
// Every result depends on its own angle only — not on the batch size or the angle's
// position in it (a short tail is padded to four lanes and computed the same way) — so
// splitting a fleet over threads never changes the bits. The kernel is chosen once per
// process, from the CPU.

#include <cstddef>

namespace cotrack {

enum class SincosKernel {
  library,    ///< std::cos, std::sin, one angle at a time
  sleef_avx,  ///< SLEEF Sleef_sincosd4_u10, four at a time (needs AVX)
};

/// The kernel sincos_batch() uses on this machine.
SincosKernel default_sincos_kernel() noexcept;

/// Whether this CPU can run `kernel`.
bool sincos_kernel_available(SincosKernel kernel) noexcept;

using SincosFunction = void (*)(const double* theta, double* cos_out, double* sin_out, std::size_t n) noexcept;

/// The function that implements `kernel` (it must be available).
SincosFunction sincos_function(SincosKernel kernel) noexcept;

/// Same with a given kernel (it must be available).
inline void sincos_batch(SincosKernel kernel, const double* theta, double* cos_out, double* sin_out,
                         std::size_t n) noexcept {
  sincos_function(kernel)(theta, cos_out, sin_out, n);
}

/// cos_out[r] = cos θ[r], sin_out[r] = sin θ[r], r < n, with the default kernel (looked up
/// once: the engine calls this once per block of robots). The output arrays may not
/// overlap the input.
inline void sincos_batch(const double* theta, double* cos_out, double* sin_out, std::size_t n) noexcept {
  static const SincosFunction f = sincos_function(default_sincos_kernel());
  f(theta, cos_out, sin_out, n);
}

}  // namespace cotrack
