#include "cotrack/sim/channel.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "cotrack/graph/generators.hpp"
#include "cotrack/random/splitmix.hpp"

namespace cotrack {

namespace {

// Chained derive_seed: each id enters through a full SplitMix64 avalanche, so nearby keys
// (k, k + 1; edge 1→2, 2→1) give unrelated draws. The chain's first three links (seed,
// stream, a, b) are the DrawKey (kept as the last link's prefix); the last one is the sample
// index.
std::uint64_t key_of(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b) noexcept {
  std::uint64_t s = derive_seed(seed, static_cast<std::uint64_t>(stream));
  s = derive_seed(s, a);
  return derive_seed(s, b);
}

}  // namespace

DrawKey draw_key(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b) noexcept {
  return {derive_seed_prefix(key_of(seed, stream, a, b))};
}

double channel_uniform(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b,
                       std::int64_t k) noexcept {
  return channel_uniform(draw_key(seed, stream, a, b), k);
}

double channel_normal(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b, std::int64_t k,
                      int which) noexcept {
  return channel_normal(draw_key(seed, stream, a, b), k, which);
}

namespace {

/// bits[r] = draw_bits(keys[r], k, 1 + which) and the ziggurat's fast path on them: out[r]
/// its normal, miss[r] ≠ 0 where the draw needs the slow path (out[r] then unset). Integer
/// work and one rounded multiply, so every clone and lane gives the scalar code's bits. The
/// AVX-512 clone (x86-64-v4) hashes, converts and compares eight lanes at once (the table's
/// look-ups are lane by lane loads; hardware gathers measured slower); the baseline one runs
/// the same loop one lane at a time.
/// Returns the number of misses.
__attribute__((target_clones("arch=x86-64-v4", "default"))) std::uint64_t normals_fast(
    const ZigguratTable& t, const DrawKey* keys, std::uint64_t add, double* __restrict out,
    std::uint64_t* __restrict bits, std::uint64_t* __restrict miss, int n) noexcept {
  std::uint64_t misses = 0;
#pragma omp simd reduction(+ : misses)
  for (int r = 0; r < n; ++r) {
    const std::uint64_t b = splitmix_mix(keys[r].prefix + add);
    bits[r] = b;
    const std::uint64_t i = b & 0xFF;
    const double x = static_cast<double>(static_cast<std::int64_t>(b >> 11)) * 0x1.0p-53 * t.x[i];
    const std::uint64_t m = !(x < t.x[i + 1]);
    miss[r] = m;
    misses += m;
    out[r] = (b & 0x100) ? -x : x;
  }
  return misses;
}

}  // namespace

void channel_normals(const ZigguratTable& table, const DrawKey* keys, std::int64_t k, int which, double* out,
                     std::size_t n) noexcept {
  // draw_bits: derive_seed_from(prefix, 8k + 1 + which) = mix(prefix + (8k + 1 + which)·c').
  const std::uint64_t index =
      static_cast<std::uint64_t>(k) * kDrawsPerSample + 1 + static_cast<std::uint64_t>(which);
  const std::uint64_t add = index * kDeriveSeedStreamFactor;
  constexpr std::size_t kChunk = 64;
  alignas(64) std::uint64_t bits[kChunk];
  alignas(64) std::uint64_t miss[kChunk];
  for (std::size_t base = 0; base < n; base += kChunk) {
    const int m = static_cast<int>(std::min(kChunk, n - base));
    std::uint64_t misses = normals_fast(table, keys + base, add, out + base, bits, miss, m);
    for (int r = 0; misses > 0; ++r)  // a miss is 1.5 % of draws: none in 38 % of chunks
      if (miss[r]) {
        out[base + static_cast<std::size_t>(r)] = ziggurat_normal_slow(table, bits[r]);
        --misses;
      }
  }
}

namespace {

__attribute__((target_clones("arch=x86-64-v4", "default"))) void delivered_fast(
    const DrawKey* keys, std::uint64_t add, std::uint64_t lost_below, std::uint64_t* __restrict delivered,
    int n) noexcept {
#pragma omp simd
  for (int r = 0; r < n; ++r)
    delivered[r] = (splitmix_mix(keys[r].prefix + add) >> 11) >= lost_below ? ~std::uint64_t{0} : 0;
}

}  // namespace

std::uint64_t bernoulli_lost_below(double p) noexcept {
  // p·2^53 is exact (a power-of-two scaling), so m < p·2^53 ⇔ m < ⌈p·2^53⌉ for integers m.
  if (!(p > 0.0)) return 0;
  if (p >= 1.0) return std::uint64_t{1} << 53;
  return static_cast<std::uint64_t>(std::ceil(p * 0x1.0p53));
}

void bernoulli_delivered(const DrawKey* keys, std::int64_t k, std::uint64_t lost_below, std::uint64_t* delivered,
                         std::size_t n) noexcept {
  // draw_bits(key, k, 0) = mix(prefix + 8k·c').
  const std::uint64_t add = static_cast<std::uint64_t>(k) * kDrawsPerSample * kDeriveSeedStreamFactor;
  constexpr std::size_t kChunk = 1 << 20;  // int lanes
  for (std::size_t base = 0; base < n; base += kChunk)
    delivered_fast(keys + base, add, lost_below, delivered + base, static_cast<int>(std::min(kChunk, n - base)));
}

Channel::Channel(NetworkSpec spec, std::uint64_t seed) : spec_(std::move(spec)), seed_(seed) {}

const EdgeLoss* Channel::edge_override(int sender, int receiver) const noexcept {
  for (const EdgeLoss& e : spec_.edge_loss)
    if (e.from == sender && e.to == receiver) return &e;
  return nullptr;
}

EdgeDraws Channel::edge_draws(int sender, int receiver) const noexcept {
  // Only the keys this spec draws from (each costs three key derivations).
  const std::uint64_t key = edge_key(sender, receiver);
  EdgeDraws d;
  d.override_loss = edge_override(sender, receiver);
  if (d.override_loss || spec_.loss_model != LossModel::none) d.loss = draw_key(seed_, DrawStream::loss, key, 0);
  if (!d.override_loss && spec_.loss_model == LossModel::gilbert_elliott)
    d.chain = draw_key(seed_, DrawStream::chain, key, 0);
  if (!spec_.delay_s.constant()) d.delay = draw_key(seed_, DrawStream::delay, key, 0);
  return d;
}

bool Channel::lost(const EdgeDraws& draws, std::int64_t k, GilbertElliottLink& link) const noexcept {
  if (const EdgeLoss* e = draws.override_loss) return channel_uniform(draws.loss, k) < e->probability;
  switch (spec_.loss_model) {
    case LossModel::none:
      return false;
    case LossModel::bernoulli:
      return channel_uniform(draws.loss, k) < spec_.loss_probability;
    case LossModel::gilbert_elliott: {
      const GilbertElliott& ge = spec_.gilbert_elliott;
      for (std::int64_t m = link.k + 1; m <= k; ++m) {  // one transition per message index
        const double u = channel_uniform(draws.chain, m);
        link.bad = link.bad ? !(u < ge.p_bg) : u < ge.p_gb;
      }
      link.k = std::max(link.k, k);
      return channel_uniform(draws.loss, k) < (link.bad ? ge.loss_bad : ge.loss_good);
    }
  }
  return false;
}

Transmission Channel::transmit(const EdgeDraws& draws, std::int64_t k, double sent_at_s,
                               GilbertElliottLink& link) const noexcept {
  Transmission t;
  t.delivered = !lost(draws, k, link);
  const UniformRange& d = spec_.delay_s;
  const double delay = d.constant() ? d.lo : d.lo + (d.hi - d.lo) * channel_uniform(draws.delay, k);
  t.arrival_s = delay == 0.0 ? sent_at_s : sent_at_s + delay;
  return t;
}

Transmission Channel::transmit(int sender, int receiver, std::int64_t k, double sent_at_s,
                               GilbertElliottLink& link) const noexcept {
  return transmit(edge_draws(sender, receiver), k, sent_at_s, link);
}

Transmission Channel::transmit(int sender, int receiver, std::int64_t k, double sent_at_s) {
  if (spec_.loss_model != LossModel::gilbert_elliott) {  // stateless: no per-edge lookup
    GilbertElliottLink unused;
    return transmit(sender, receiver, k, sent_at_s, unused);
  }
  return transmit(sender, receiver, k, sent_at_s, links_[edge_key(sender, receiver)]);
}

Pose measured_pose(const SensingNoise& noise, std::uint64_t seed, int robot, std::int64_t k,
                   const Pose& truth) noexcept {
  if (!noise.any()) return truth;
  return measured_pose(noise, noise_key(seed, robot), k, truth);
}

}  // namespace cotrack
