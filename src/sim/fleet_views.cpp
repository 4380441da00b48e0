#include "cotrack/sim/fleet_views.hpp"

namespace cotrack {

FleetViews::FleetViews(const Digraph& graph, Gains gains, std::vector<Offset> offsets)
    : gains_(gains) {
  const int n = graph.num_robots();
  offsets_.assign(static_cast<std::size_t>(n) + 1, Offset{});
  for (std::size_t i = 0; i < offsets.size() && i < static_cast<std::size_t>(n); ++i)
    offsets_[i + 1] = offsets[i];
  start_.push_back(0);
  for (int i = 1; i <= n; ++i) {
    for (const InNeighbour& nb : graph.in_neighbours(i)) {
      from_.push_back(static_cast<std::size_t>(nb.j));
      received_.push_back({nb.weight, RobotBroadcast{}});
    }
    start_.push_back(received_.size());
  }
  sent_.resize(static_cast<std::size_t>(n) + 1);
}

void FleetViews::communicate(std::span<const Pose> poses) {
  for (std::size_t i = 0; i < sent_.size(); ++i) sent_[i] = broadcast_of(shift_by_offset(poses[i], offsets_[i]));
  deliver();
}

void FleetViews::deliver() {
  for (std::size_t e = 0; e < received_.size(); ++e) received_[e].from = sent_[from_[e]];
}

void FleetViews::communicate_stacked(std::span<const double> x) {
  for (std::size_t i = 0; i < sent_.size(); ++i)  // offset-shifted (Remark 1)
    sent_[i] = broadcast_of(shift_by_offset({x[3 * i], x[3 * i + 1], x[3 * i + 2]}, offsets_[i]));
  deliver();
}

LocalView FleetViews::view(int i, const LeaderBroadcast& leader) const {
  const auto k = static_cast<std::size_t>(i);
  const std::size_t b = start_[k - 1], e = start_[k];
  return {sent_[k], std::span<const ReceivedBroadcast>(received_).subspan(b, e - b), leader, gains_};
}

}  // namespace cotrack
