#include "cotrack/analysis/follower_errors.hpp"

namespace cotrack {

FollowerErrors errors_at(const Sample& s, std::size_t i) {
  const Pose& leader = s.shifted_poses[0];
  return {formation_error(s.shifted_poses[i], leader), error_coordinates(s.shifted_poses[i], leader)};
}

}  // namespace cotrack
