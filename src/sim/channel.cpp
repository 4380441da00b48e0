#include "cotrack/sim/channel.hpp"

#include <cmath>
#include <utility>
#include <numbers>

#include "cotrack/graph/generators.hpp"
#include "cotrack/random/splitmix.hpp"

namespace cotrack {

namespace {

// Chained derive_seed: each id enters through a full SplitMix64 avalanche, so nearby keys
// (k, k + 1; edge 1→2, 2→1) give unrelated draws. The chain's first three links (seed,
// stream, a, b) are the DrawKey; the last one is the sample index.
std::uint64_t key_of(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b) noexcept {
  std::uint64_t s = derive_seed(seed, static_cast<std::uint64_t>(stream));
  s = derive_seed(s, a);
  return derive_seed(s, b);
}

double to_unit(std::uint64_t bits) noexcept { return static_cast<double>(bits >> 11) * 0x1.0p-53; }


/// Box–Muller on the pair p of sample k: two independent standard normals (r cos φ, r sin φ).
std::pair<double, double> normal_pair(DrawKey key, std::int64_t k, int pair) noexcept {
  // 1 − u1 ∈ (0, 1], so the log is finite.
  const double u1 = to_unit(draw_bits(key, k, 2 * pair + 1));
  const double u2 = to_unit(draw_bits(key, k, 2 * pair + 2));
  const double r = std::sqrt(-2.0 * std::log(1.0 - u1)), phi = 2.0 * std::numbers::pi * u2;
  return {r * std::cos(phi), r * std::sin(phi)};
}


}  // namespace

DrawKey draw_key(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b) noexcept {
  return {key_of(seed, stream, a, b)};
}

double channel_normal(DrawKey key, std::int64_t k, int which) noexcept {
  const auto [a, b] = normal_pair(key, k, which / 2);  // which ∈ 0..3
  return which % 2 == 0 ? a : b;
}

double channel_uniform(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b,
                       std::int64_t k) noexcept {
  return channel_uniform(draw_key(seed, stream, a, b), k);
}

double channel_normal(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b, std::int64_t k,
                      int which) noexcept {
  return channel_normal(draw_key(seed, stream, a, b), k, which);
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

Pose measured_pose(const SensingNoise& noise, DrawKey key, std::int64_t k, const Pose& truth) noexcept {
  // Normals 0, 1 (x, y) from one Box–Muller pair, 2 (θ) from the next: what
  // channel_normal(key, k, 0..2) gives, with one log and one cos/sin fewer.
  Pose m = truth;
  if (noise.sigma_x > 0 || noise.sigma_y > 0) {
    const auto [nx, ny] = normal_pair(key, k, 0);
    if (noise.sigma_x > 0) m.x += noise.sigma_x * nx;
    if (noise.sigma_y > 0) m.y += noise.sigma_y * ny;
  }
  if (noise.sigma_theta > 0) m.theta += noise.sigma_theta * normal_pair(key, k, 1).first;
  return m;
}

Pose measured_pose(const SensingNoise& noise, std::uint64_t seed, int robot, std::int64_t k,
                   const Pose& truth) noexcept {
  if (!noise.any()) return truth;
  return measured_pose(noise, noise_key(seed, robot), k, truth);
}

}  // namespace cotrack
