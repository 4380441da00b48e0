#include "cotrack/random/splitmix.hpp"

#include <cmath>
#include <numbers>

namespace cotrack {

namespace {
__extension__ typedef unsigned __int128 u128;  // GCC's 128-bit integer (not ISO C++, hence __extension__)

/// splitmix64's output function: a bijection of 64-bit words with full avalanche.
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
}  // namespace

std::uint64_t SplitMix64::below(std::uint64_t bound) {
  // Lemire, "Fast random integer generation in an interval" (2019).
  u128 m = static_cast<u128>(next()) * bound;
  auto low = static_cast<std::uint64_t>(m);
  if (low < bound) {
    const std::uint64_t threshold = (0 - bound) % bound;
    while (low < threshold) {
      m = static_cast<u128>(next()) * bound;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

std::uint64_t hash_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  // Absorb one id at a time into a running hash. Each id is first offset by its own odd
  // constant (fractional bits of √3, √5, √7) and mixed, so hash_seed(s, a, b, c) and
  // hash_seed(s, b, a, c) differ, and small consecutive ids (robot numbers, k) land far apart.
  std::uint64_t h = mix64(seed + 0x9E3779B97F4A7C15ULL);
  h = mix64(h ^ mix64(a + 0xBB67AE8584CAA73BULL));
  h = mix64(h ^ mix64(b + 0x3C6EF372FE94F82BULL));
  h = mix64(h ^ mix64(c + 0xA54FF53A5F1D36F1ULL));
  return h;
}

double standard_normal(SplitMix64& rng) {
  const double u1 = 1.0 - rng.uniform();  // (0, 1]: the logarithm stays finite
  const double u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace cotrack
