#include "cotrack/runtime/run_recording.hpp"

#include <cmath>
#include <optional>

#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/tf.hpp"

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
    : scenario_(scenario),
      options_(std::move(options)),
      bindings_(resolve_ros_bindings(scenario, {options_.robot_prefix, options_.cmd_vel})),
      mcap_(std::move(file), options_.chunked) {
  const TopicNames names = bindings_.topics();
  const Law law = scenario.controller.law;
  leader_broadcasts_ = law == Law::sampled || law == Law::naive_hold || law == Law::kanayama_sampled;
  // Kanayama's robots hear only the leader and broadcast nothing.
  robot_broadcasts_ = sends_its_pose_at_every_sample(scenario) && !is_kanayama(law);
  origin_ = mcap_.add_topic<wire::Origin>(TopicNames::origin(), QosProfile::origin());
  tf_static_ = mcap_.add_topic<wire::TFMessage>(TopicNames::tf_static(), QosProfile::tf_static());
  tf_ = mcap_.add_topic<wire::TFMessage>(TopicNames::tf(), QosProfile::tf());
  leader_odom_ = mcap_.add_topic<wire::Odometry>(TopicNames::leader_odom(), QosProfile::leader_odometry());
  if (leader_broadcasts_)
    leader_broadcast_ = mcap_.add_topic<wire::Broadcast>(TopicNames::leader_broadcast(), QosProfile::broadcast());
  for (const RobotSpec& r : scenario.robots) {
    const RosBinding& b = bindings_.robot(r.id);
    pose_.push_back(b.pose_source == PoseSource::pose
                        ? mcap_.add_topic<wire::PoseStamped>(b.pose_dds(), QosProfile::publish_default())
                        : mcap_.add_topic<wire::Odometry>(b.pose_dds(), QosProfile::publish_default()));
    cmd_vel_.push_back(b.cmd_vel_type == CmdVelType::twist
                           ? mcap_.add_topic<wire::Twist>(b.cmd_vel_dds(), QosProfile::publish_default())
                           : mcap_.add_topic<wire::TwistStamped>(b.cmd_vel_dds(), QosProfile::publish_default()));
    broadcast_.push_back(robot_broadcasts_
                             ? mcap_.add_topic<wire::Broadcast>(names.broadcast(r.id), QosProfile::broadcast())
                             : 0);
    // Where its odometry starts: as cotrack plant boots a base (runtime/plant.cpp).
    odom_origins_.push_back(b.odom_origin.value_or(r.initial_pose));
  }
}

void RunRecording::add(const Sample& s) {
  const std::int64_t t_ns = nanoseconds_from_seconds(s.t);
  const wire::Time stamp = time_from_nanoseconds(t_ns);
  if (!origin_written_) {
    mcap_.write_message(origin_, t_ns, t_ns, wire::Origin{time_from_nanoseconds(0), wire::Origin::kSim});
    // world → <ns>/odom of every robot whose pose is odometry, as its node publishes it.
    wire::TFMessage statics;
    for (const RosBinding& b : bindings_.robots)
      if (b.pose_source == PoseSource::odom)
        statics.transforms.push_back(
            planar_transform(odom_origins_[static_cast<std::size_t>(b.robot - 1)], stamp, kWorldFrame, b.pose_frame));
    if (!statics.transforms.empty()) mcap_.write_message(tf_static_, t_ns, t_ns, statics);
    origin_written_ = true;
  }
  // The sample index of an output time that is a sampling instant t_k = k·T0.
  std::optional<std::int64_t> k;
  if (leader_broadcasts_) {
    const double T0 = scenario_.controller.period_s;
    const double kk = std::round(s.t / T0);
    if (std::abs(s.t - kk * T0) <= 1e-9 * T0) k = static_cast<std::int64_t>(kk);
  }
  mcap_.write_message(leader_odom_, t_ns, t_ns, odometry_of(s.poses[0], s.inputs[0], stamp, kWorldFrame, "leader"));
  mcap_.write_message(tf_, t_ns, t_ns,
                      wire::TFMessage{{planar_transform(s.poses[0], stamp, kWorldFrame, kLeaderBaseFrame)}});
  if (k) mcap_.write_message(leader_broadcast_, t_ns, t_ns, broadcast_msg(0, *k, s.poses[0], stamp));
  wire::TFMessage bases;  // each base's <pose frame> → <base frame>, as the plant sends them
  for (std::size_t i = 1; i < s.poses.size(); ++i) {
    const std::size_t r = i - 1;
    const RosBinding& b = bindings_.robots[r];
    const Pose pose = b.pose_source == PoseSource::odom ? odom_of(odom_origins_[r], s.poses[i]) : s.poses[i];
    if (b.pose_source == PoseSource::pose)
      mcap_.write_message(pose_[r], t_ns, t_ns, wire::PoseStamped{{stamp, b.pose_frame}, pose_msg_of(pose)});
    else
      mcap_.write_message(pose_[r], t_ns, t_ns, odometry_of(pose, s.inputs[i], stamp, b.pose_frame, b.base_frame));
    bases.transforms.push_back(planar_transform(pose, stamp, b.pose_frame, b.base_frame));
    const wire::Twist twist = twist_of(s.commanded[i]);
    if (b.cmd_vel_type == CmdVelType::twist)
      mcap_.write_message(cmd_vel_[r], t_ns, t_ns, twist);
    else
      mcap_.write_message(cmd_vel_[r], t_ns, t_ns, wire::TwistStamped{{stamp, b.base_frame}, twist});
    if (k && robot_broadcasts_)
      mcap_.write_message(broadcast_[r], t_ns, t_ns,
                          broadcast_msg(scenario_.robots[r].id, *k, s.shifted_poses[i], stamp));
  }
  if (!bases.transforms.empty()) mcap_.write_message(tf_, t_ns, t_ns, bases);
}

}  // namespace cotrack::runtime
