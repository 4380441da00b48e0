#include "cotrack/control/latch_table.hpp"

namespace cotrack {

LatchTable::LatchTable(std::size_t edges, Columns columns)
    : columns_(columns), broadcast_(edges), k_(edges, kNotHeard) {
  if (columns_ == Columns::message) {
    sent_at_s_.assign(edges, 0.0);
    pose_.assign(edges, Pose{});
    stale_.assign(edges, 0);
  }
}

void LatchTable::carry(std::size_t to, const LatchTable& other, std::size_t from) noexcept {
  broadcast_[to] = other.broadcast_[from];
  k_[to] = other.k_[from];
  if (has_messages() && other.has_messages()) {
    sent_at_s_[to] = other.sent_at_s_[from];
    pose_[to] = other.pose_[from];
    stale_[to] = other.stale_[from];
  }
}

std::size_t LatchTable::memory_bytes() const noexcept {
  return broadcast_.capacity() * sizeof(RobotBroadcast) + k_.capacity() * sizeof(std::int64_t) +
         sent_at_s_.capacity() * sizeof(double) + pose_.capacity() * sizeof(Pose) +
         stale_.capacity() * sizeof(std::uint8_t);
}

}  // namespace cotrack
