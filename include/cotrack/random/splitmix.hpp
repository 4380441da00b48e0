#pragma once
// Random numbers for every layer: the splitmix64 generator, seeds derived from a seed and a
// stream id, a counter-based seed for draws addressed by several ids, and standard normals.
//
// Everything random in cotrack takes a seed and goes through this header, so results depend
// neither on the standard library's distributions nor on the platform, and a draw that is a
// pure function of its ids (hash_seed) gives the same bits whatever the thread count or the
// order in which draws are made.

#include <cstdint>

namespace cotrack {

/// Deterministic 64-bit generator (splitmix64, Steele, Lea and Flood 2014).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, bound), bound ≥ 1 (Lemire's multiply-and-reject, unbiased).
  std::uint64_t below(std::uint64_t bound);
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

/// splitmix64's output function: a bijection of 64-bit words with full avalanche.
inline std::uint64_t splitmix_mix(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// derive_seed (below) in two halves, for callers that derive many streams of one seed:
///     derive_seed(seed, stream) == derive_seed_from(derive_seed_prefix(seed), stream),
/// the prefix being the part that depends on the seed alone (two of the three rounds).
inline std::uint64_t derive_seed_prefix(std::uint64_t seed) noexcept {
  constexpr std::uint64_t gamma = 0x9E3779B97F4A7C15ULL;
  // SplitMix64 a(seed ^ c).next(), then SplitMix64 b(that + stream·c') advanced twice: b's
  // second output is mix(that + stream·c' + 2γ).
  return splitmix_mix((seed ^ 0x6A09E667F3BCC909ULL) + gamma) + 2 * gamma;
}
/// The odd constant that spreads the stream ids in derive_seed.
inline constexpr std::uint64_t kDeriveSeedStreamFactor = 0xD1B54A32D192ED03ULL;
inline std::uint64_t derive_seed_from(std::uint64_t prefix, std::uint64_t stream) noexcept {
  return splitmix_mix(prefix + stream * kDeriveSeedStreamFactor);
}

/// A seed derived from (seed, stream): independent streams for run r of a sweep, etc.:
/// SplitMix64 a(seed ^ 0x6A09E667F3BCC909), SplitMix64 b(a.next() + stream · 0xD1B54A32D192ED03),
/// b.next() dropped, b.next() returned. Inline: the channels draw one per message and
/// sample (sim/channel.hpp), in the fleet engine's innermost loop.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return derive_seed_from(derive_seed_prefix(seed), stream);
}

/// A seed that is a pure function of (seed, a, b, c), e.g. (scenario seed, sender, receiver,
/// sample index k) for a channel: a message's draws come from SplitMix64(hash_seed(...)), so
/// they need no shared generator state and any thread count draws the same bits. Each id is
/// mixed in turn with its own constant, so permuting the ids gives another seed.
std::uint64_t hash_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c);

/// One standard normal draw by the Box–Muller transform, z = √(−2 ln u₁) cos(2π u₂), with
/// u₁ ∈ (0, 1] and u₂ ∈ [0, 1) the next two uniforms of `rng` (std::log, std::sqrt, std::cos).
/// The sine partner is dropped, so a draw consumes exactly two numbers and carries no state
/// beyond the generator's. Its tails end at √(−2 ln 2⁻⁵³) ≈ 8.57.
double standard_normal(SplitMix64& rng);

}  // namespace cotrack
