#pragma once
// The channel between a node's broadcast and its neighbours' receipt, and the sensor between
// a robot's true pose and what it measures: the one place where delay, loss and noise act
// (sim/imperfections.hpp has the models).
//
// Every draw is a pure function of (seed, what it is for, sender, receiver, sample index):
//
//     u = U[0,1)( mix(seed, stream, sender · 2^32 + receiver, k) ),
//
// so the general simulator, the fleet engine and the network runtime, which meet the same
// messages in different orders and on different threads, draw the same numbers. The only
// state is the Gilbert–Elliott chain of an edge, advanced message by message in k order
// (GilbertElliottLink).
//
// - delay of message k on edge j → i: d = a + (b − a)·u (d = a when a = b); arrival t_k + d;
// - Bernoulli loss: lost iff u < p;
// - Gilbert–Elliott loss: before message k the edge's state moves good → bad with p_gb, bad →
//   good with p_bg, then the message is lost with loss_good / loss_bad of the new state; the
//   chain starts good. Its stationary loss rate is
//       (p_bg·loss_good + p_gb·loss_bad) / (p_gb + p_bg);
// - sensing noise of robot i at sample k: the measured pose is the true one plus
//   (σ_x n_1, σ_y n_2, σ_θ n_3), n_1, n_2, n_3 independent standard normals, each from one
//   64-bit draw of the robot's key by the ziggurat (random/ziggurat.hpp).

#include <cstddef>
#include <cstdint>
#include <unordered_map>

#include "cotrack/control/delivery_queue.hpp"  // arrived_by: when a transmission has arrived
#include "cotrack/model/pose.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/random/ziggurat.hpp"
#include "cotrack/sim/imperfections.hpp"

namespace cotrack {

/// Independent streams of draws.
enum class DrawStream : std::uint64_t { delay = 1, loss = 2, chain = 3, noise = 4, clock = 5, link = 6 };

/// U[0, 1) for (seed, stream, a, b, k): a pure function.
double channel_uniform(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b, std::int64_t k) noexcept;
/// A standard normal for the same key; `which` ∈ 0..3 picks one of four independent normals of
/// one key and k (the ziggurat on sub-draw 1 + which, below).
double channel_normal(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b, std::int64_t k,
                      int which) noexcept;

/// The part of a draw's key that does not depend on the sample index, for callers that draw
/// for one edge or robot at every k (the fleet engine keeps one per edge and robot):
/// channel_uniform(draw_key(seed, s, a, b), k) == channel_uniform(seed, s, a, b, k), and the
/// same for channel_normal, bit for bit.
struct DrawKey {
  /// derive_seed_prefix of the key's hash h: a draw is derive_seed(h, index), one SplitMix64
  /// round from here (derive_seed_from).
  std::uint64_t prefix = 0;
};
DrawKey draw_key(std::uint64_t seed, DrawStream stream, std::uint64_t a, std::uint64_t b) noexcept;
/// Sample k owns the sub-indices 8k … 8k + 7 of a key: one uniform (0) and the draws of
/// normals 0–3 (1 … 4); no two draws of different k coincide.
inline constexpr std::uint64_t kDrawsPerSample = 8;
/// The 64 random bits of sub-draw `which` of sample k: derive_seed(h, 8k + which).
inline std::uint64_t draw_bits(DrawKey key, std::int64_t k, int which) noexcept {
  return derive_seed_from(key.prefix,
                          static_cast<std::uint64_t>(k) * kDrawsPerSample + static_cast<std::uint64_t>(which));
}
/// U[0, 1) with 53 random bits (inline: one per message in the fleet engine's latch loop).
inline double channel_uniform(DrawKey key, std::int64_t k) noexcept {
  return static_cast<double>(draw_bits(key, k, 0) >> 11) * 0x1.0p-53;
}
/// Normal `which` ∈ 0..3 of sample k: ziggurat_normal(draw_bits(key, k, 1 + which)).
inline double channel_normal(const ZigguratTable& table, DrawKey key, std::int64_t k, int which) noexcept {
  return ziggurat_normal(table, draw_bits(key, k, 1 + which));
}
inline double channel_normal(DrawKey key, std::int64_t k, int which) noexcept {
  return channel_normal(ziggurat_table(), key, k, which);
}
/// out[r] = channel_normal(keys[r], k, which) for r < n, bit for bit: the fleet engine's
/// batch over a block of robots. The draws' bits and the ziggurat's fast path run in a loop
/// the compiler vectorises (integer arithmetic, one rounded multiply: the same bits in every
/// lane and for any n, ChannelNormals.BatchEqualsOneAtATime); the misses then take
/// ziggurat_normal_slow one by one.
void channel_normals(const ZigguratTable& table, const DrawKey* keys, std::int64_t k, int which, double* out,
                     std::size_t n) noexcept;

/// Bernoulli loss in integers: with m the top 53 bits of the loss draw, u = m·2^−53 < p
/// exactly when m < bernoulli_lost_below(p) (⌈p·2^53⌉, 0 for p ≤ 0 or NaN, 2^53 for p ≥ 1).
std::uint64_t bernoulli_lost_below(double p) noexcept;
/// Message k on a run of edges under Bernoulli loss: delivered[r] = all ones when message k
/// on the edge of keys[r] arrives, 0 when it is lost — !(channel_uniform(keys[r], k) < p)
/// with lost_below = bernoulli_lost_below(p), as Channel::transmit decides (the fleet
/// engine's batch: a loop the compiler vectorises, ChannelLoss.BatchDecidesAsTheChannel).
void bernoulli_delivered(const DrawKey* keys, std::int64_t k, std::uint64_t lost_below, std::uint64_t* delivered,
                         std::size_t n) noexcept;

/// The key `a` of the draws on the edge sender → receiver: sender · 2^32 + receiver.
constexpr std::uint64_t edge_key(int sender, int receiver) noexcept {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(sender)) << 32) | static_cast<std::uint32_t>(receiver);
}

/// One edge's Gilbert–Elliott state: the last message index it was advanced to.
struct GilbertElliottLink {
  std::int64_t k = -1;
  bool bad = false;
};

/// What became of one message on one edge.
struct Transmission {
  bool delivered = true;
  double arrival_s = 0.0;
};

/// The draws of one edge, their keys computed once: what Channel::transmit does for that
/// edge, bit for bit, at the cost of one key derivation per draw instead of four (the fleet
/// engine's per-edge loop).
struct EdgeDraws {
  DrawKey loss;            ///< DrawStream::loss
  DrawKey chain;           ///< DrawStream::chain (Gilbert–Elliott)
  DrawKey delay;           ///< DrawStream::delay
  const EdgeLoss* override_loss = nullptr;  ///< the spec's per-edge loss of this edge, if any
};

class Channel {
 public:
  Channel(NetworkSpec spec, std::uint64_t seed);

  /// Message k of `sender`, sent at t, to `receiver`. Per edge, call in increasing k (the
  /// Gilbert–Elliott chain advances through every index in between).
  Transmission transmit(int sender, int receiver, std::int64_t k, double sent_at_s);
  /// Same, with the edge's chain state held by the caller (the fleet engine keeps one per edge).
  Transmission transmit(int sender, int receiver, std::int64_t k, double sent_at_s,
                        GilbertElliottLink& link) const noexcept;

  /// The keys of the edge sender → receiver, for transmit(draws, …).
  EdgeDraws edge_draws(int sender, int receiver) const noexcept;
  /// Same as transmit(sender, receiver, k, sent_at_s, link), from the edge's keys.
  Transmission transmit(const EdgeDraws& draws, std::int64_t k, double sent_at_s,
                        GilbertElliottLink& link) const noexcept;

  const NetworkSpec& spec() const noexcept { return spec_; }
  std::uint64_t seed() const noexcept { return seed_; }

 private:
  bool lost(const EdgeDraws& draws, std::int64_t k, GilbertElliottLink& link) const noexcept;
  const EdgeLoss* edge_override(int sender, int receiver) const noexcept;

  NetworkSpec spec_;
  std::uint64_t seed_;
  std::unordered_map<std::uint64_t, GilbertElliottLink> links_;
};

/// Robot i's measured pose at its sample k: `truth` plus the sensing noise (truth itself,
/// bit for bit, when the noise is off).
Pose measured_pose(const SensingNoise& noise, std::uint64_t seed, int robot, std::int64_t k, const Pose& truth) noexcept;
/// The key of robot i's sensing noise, for measured_pose(noise, key, …).
inline DrawKey noise_key(std::uint64_t seed, int robot) noexcept {
  return draw_key(seed, DrawStream::noise, static_cast<std::uint64_t>(robot), 0);
}
/// Same as measured_pose(noise, seed, robot, k, truth), from the robot's key and the
/// ziggurat's table (inline: the fleet engine's per-robot loop). x, y and θ take normals
/// 0, 1 and 2 of sample k; a σ of 0 adds nothing (and draws nothing).
inline Pose measured_pose(const SensingNoise& noise, const ZigguratTable& table, DrawKey robot_key, std::int64_t k,
                          const Pose& truth) noexcept {
  Pose m = truth;
  if (noise.sigma_x > 0) m.x += noise.sigma_x * channel_normal(table, robot_key, k, 0);
  if (noise.sigma_y > 0) m.y += noise.sigma_y * channel_normal(table, robot_key, k, 1);
  if (noise.sigma_theta > 0) m.theta += noise.sigma_theta * channel_normal(table, robot_key, k, 2);
  return m;
}
inline Pose measured_pose(const SensingNoise& noise, DrawKey robot_key, std::int64_t k, const Pose& truth) noexcept {
  return measured_pose(noise, ziggurat_table(), robot_key, k, truth);
}

}  // namespace cotrack
