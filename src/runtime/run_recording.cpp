#include "cotrack/runtime/run_recording.hpp"

#include <cmath>
#include <optional>

#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"

namespace cotrack::runtime {
namespace {

/// Whether each robot sends, at every t_k, its true shifted pose at t_k (the Sample's): not
/// under an event trigger or clocks of its own (other instants), nor with sensing noise or
/// compensation (the simulator sends a measured or predicted pose, which the Sample lacks).
bool sends_its_pose_at_every_sample(const Scenario& s) {
  const Law law = s.controller.law;
  const bool sampled = law == Law::sampled || law == Law::naive_hold || law == Law::kanayama_sampled;
  return sampled && s.controller.trigger.periodic() && s.imperfections.clocks.ideal() && !s.imperfections.noise.any() &&
         s.imperfections.network.compensation == Compensation::none;
}

}  // namespace

RunRecording::RunRecording(const Scenario& scenario, std::filesystem::path file, RunRecordingOptions options)
    : scenario_(scenario), options_(std::move(options)), mcap_(std::move(file), options_.chunked) {
  const TopicNames names(options_.robot_prefix);
  const Law law = scenario.controller.law;
  leader_broadcasts_ = law == Law::sampled || law == Law::naive_hold || law == Law::kanayama_sampled;
  // Kanayama's robots hear only the leader and broadcast nothing.
  robot_broadcasts_ = sends_its_pose_at_every_sample(scenario) && !is_kanayama(law);
  origin_ = mcap_.add_topic<wire::Origin>(TopicNames::origin(), QosProfile::origin());
  leader_odom_ = mcap_.add_topic<wire::Odometry>(TopicNames::leader_odom(), QosProfile::publish_default());
  if (leader_broadcasts_)
    leader_broadcast_ = mcap_.add_topic<wire::Broadcast>(TopicNames::leader_broadcast(), QosProfile::broadcast());
  for (const RobotSpec& r : scenario.robots) {
    odom_.push_back(mcap_.add_topic<wire::Odometry>(names.odom(r.id), QosProfile::publish_default()));
    cmd_vel_.push_back(options_.cmd_vel == CmdVelType::twist
                           ? mcap_.add_topic<wire::Twist>(names.cmd_vel(r.id), QosProfile::publish_default())
                           : mcap_.add_topic<wire::TwistStamped>(names.cmd_vel(r.id), QosProfile::publish_default()));
    broadcast_.push_back(robot_broadcasts_
                             ? mcap_.add_topic<wire::Broadcast>(names.broadcast(r.id), QosProfile::broadcast())
                             : 0);
    base_frames_.push_back(names.robot_name(r.id) + "/base_link");
  }
}

void RunRecording::add(const Sample& s) {
  const std::int64_t t_ns = nanoseconds_from_seconds(s.t);
  const wire::Time stamp = time_from_nanoseconds(t_ns);
  if (!origin_written_) {
    mcap_.write_message(origin_, t_ns, t_ns, wire::Origin{time_from_nanoseconds(0), wire::Origin::kSim});
    origin_written_ = true;
  }
  // The sample index of an output time that is a sampling instant t_k = k·T0.
  std::optional<std::int64_t> k;
  if (leader_broadcasts_) {
    const double T0 = scenario_.controller.period_s;
    const double kk = std::round(s.t / T0);
    if (std::abs(s.t - kk * T0) <= 1e-9 * T0) k = static_cast<std::int64_t>(kk);
  }
  mcap_.write_message(leader_odom_, t_ns, t_ns, odometry_of(s.poses[0], s.inputs[0], stamp, "world", "leader"));
  if (k) mcap_.write_message(leader_broadcast_, t_ns, t_ns, broadcast_msg(0, *k, s.poses[0], stamp));
  for (std::size_t i = 1; i < s.poses.size(); ++i) {
    const std::size_t r = i - 1;
    mcap_.write_message(odom_[r], t_ns, t_ns, odometry_of(s.poses[i], s.inputs[i], stamp, "world", base_frames_[r]));
    const wire::Twist twist = twist_of(s.commanded[i]);
    if (options_.cmd_vel == CmdVelType::twist)
      mcap_.write_message(cmd_vel_[r], t_ns, t_ns, twist);
    else
      mcap_.write_message(cmd_vel_[r], t_ns, t_ns, wire::TwistStamped{{stamp, base_frames_[r]}, twist});
    if (k && robot_broadcasts_)
      mcap_.write_message(broadcast_[r], t_ns, t_ns,
                          broadcast_msg(scenario_.robots[r].id, *k, s.shifted_poses[i], stamp));
  }
}

}  // namespace cotrack::runtime
