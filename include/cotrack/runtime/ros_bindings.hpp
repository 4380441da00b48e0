#pragma once
// Each robot's ROS 2 binding, resolved: how its node and its base (cotrack plant, or a real
// driver) meet on ROS 2 — its namespace, its cmd_vel topic and type, where its pose comes from
// and in which frame, its body frame, and the world pose of its odometry's origin.
//
// Resolution (resolve_ros_bindings): each key from the robot's own `robots[k].ros`, else the
// file's `runtime.ros`, else the command line's fleet-wide default (`--robot-prefix`,
// `--cmd-vel`, `--ros-distro`), else REP 105's:
//
//   namespace     <prefix>I                        (robot1; absolute in the result: /robot1)
//   cmd_vel       {topic: cmd_vel, type: --cmd-vel} a relative topic is under the namespace,
//   pose          {source: odom, topic: odom}       /… is absolute
//   pose.frame    <ns>/odom (source odom), world (source world or pose)
//   base_frame    <ns>/base_link
//   odom_origin   none: fixed from the first odometry (PoseInput below)
//
// Refused, naming the key's file, line and key: two robots with one namespace, one cmd_vel or
// pose topic, or one odometry frame (each has its own world → odom on /tf_static), and the
// root namespace.
//
// Frames (REP 105): with `pose.source: odom` the base's odometry is nav_msgs/Odometry in its
// own `odom` frame, which starts where the base booted. The world pose of that origin, O, is
// `odom_origin` when given; otherwise it is fixed from the first odometry p₀ at or before t_0,
// when the robot stands at its scenario pose P: O = P ⊕ p₀⁻¹ (so O ⊕ p₀ = P), with the heading
// O.θ = P.θ − p₀.θ exactly. Every pose q the base reports is then the world pose O ⊕ q, its
// heading O.θ + q.θ (unwrapped afterwards as every heading is: runtime/conversions.hpp).
// `pose.source: world` is nav_msgs/Odometry already in the world frame (O is the identity);
// `pose.source: pose` is geometry_msgs/PoseStamped in the world frame (motion capture).
// A message whose frame_id is not `pose.frame` is refused and counted, never used.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cotrack/model/pose.hpp"
#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

enum class PoseSource { odom, world, pose };
const char* pose_source_name(PoseSource s) noexcept;

/// The command line's fleet-wide defaults, below the file's `runtime.ros`.
struct RosDefaults {
  std::string robot_prefix = "robot";
  CmdVelType cmd_vel = CmdVelType::twist;
  RosDistro distro = RosDistro::jazzy;
};

struct RosBinding {
  int robot = 0;
  std::string ros_namespace;  ///< absolute, "/robot1"
  std::string cmd_vel_topic;  ///< the ROS name, absolute: "/robot1/cmd_vel"
  CmdVelType cmd_vel_type = CmdVelType::twist;
  PoseSource pose_source = PoseSource::odom;
  std::string pose_topic;  ///< the ROS name, absolute: "/robot1/odom"
  std::string pose_frame;  ///< the frame_id its pose messages carry: "robot1/odom"
  std::string base_frame;  ///< "robot1/base_link": a TwistStamped's frame, odometry's child
  std::optional<Pose> odom_origin;  ///< given; else fixed from the first odometry
  /// The topics' names as written (relative ones resolve in the namespace; apply_remaps's __ns).
  std::string cmd_vel_name, pose_name;

  /// The DDS topics: "rt" before the ROS name.
  std::string cmd_vel_dds() const { return "rt" + cmd_vel_topic; }
  std::string pose_dds() const { return "rt" + pose_topic; }
};

struct RosBindings {
  RosDistro distro = RosDistro::jazzy;
  std::string robot_prefix = "robot";
  std::vector<RosBinding> robots;  ///< robots[i − 1] is robot i's

  const RosBinding& robot(int i) const { return robots.at(static_cast<std::size_t>(i - 1)); }
  /// The fleet's topic names with every robot bound (runtime/domain.hpp).
  TopicNames topics() const;
};

/// The fleet's ROS 2 distribution: runtime.ros.distro, else the command line's.
RosDistro fleet_distro(const Scenario& scenario, RosDistro command_line);

/// Every robot's binding (see the top of this file). InputError naming the key for a fleet
/// the bindings cannot make; `--robot-prefix` for a prefix that makes no ROS names.
RosBindings resolve_ros_bindings(const Scenario& scenario, const RosDefaults& defaults);

/// `name` (relative, absolute or ~/private) as ROS 2 resolves it in namespace `ns` for node
/// `node` (rcl_expand_topic_name without substitutions): "/ns/name", "/name", "/ns/node/name".
std::string resolve_ros_name(std::string_view name, std::string_view ns, std::string_view node);

/// One `-r FROM:=TO` of `--ros-args` (ROS 2's remapping rule), or `__ns:=/x`.
struct Remap {
  std::string from, to;
};
/// The rules of `--ros-args … [--]` in `args` (every `-r`/`--remap` followed by FROM:=TO);
/// InputError ("--ros-args") for anything else there, or a name ROS 2 would refuse.
std::vector<Remap> parse_ros_args(const std::vector<std::string>& args);
/// Applies `rules` to the bindings of the robots a node hosts, as rcl does to a node's topics:
/// `__ns:=/x` first (one hosted robot only: its namespace, and the relative names under it),
/// then each FROM:=TO whose FROM resolves (in the node's namespace, node name cotrack_node) to
/// the robot's cmd_vel or pose topic: that topic becomes TO resolved alike. The fleet's own
/// cotrack topics (broadcasts) keep the scenario's names, so the other processes still find
/// them. Returns one line per rule that matched no topic (rcl ignores those silently).
std::vector<std::string> apply_remaps(RosBindings& bindings, const std::vector<int>& robots,
                                      const std::vector<Remap>& rules);

/// a ⊕ b: the pose b given in the frame that stands at a, in a's parent frame; θ = a.θ + b.θ.
Pose compose(const Pose& a, const Pose& b) noexcept;
/// p⁻¹, so that p ⊕ p⁻¹ is the identity; θ = −p.θ.
Pose inverse(const Pose& p) noexcept;
/// O = P ⊕ p₀⁻¹, with O.θ = P.θ − p₀.θ exactly (see the top of this file).
Pose odom_origin_from(const Pose& scenario_pose, const Pose& first_odom) noexcept;
/// The pose in the odometry frame whose origin stands at `origin` of the world pose `world`:
/// origin⁻¹ ⊕ world, with θ = world.θ − origin.θ exactly (what a base that booted at `origin`
/// reports: cotrack plant).
Pose odom_of(const Pose& origin, const Pose& world) noexcept;

/// One robot's pose messages made world poses: the frame checked, the origin fixed once.
class PoseInput {
 public:
  PoseInput(const RosBinding& binding, const Pose& scenario_pose);

  /// What became of one message.
  enum class Verdict { used, wrong_frame, no_origin };
  struct Result {
    Verdict verdict = Verdict::used;
    Pose world;  ///< used: the world pose, heading wrapped to (−π, π] (unwrap it afterwards)
  };
  /// A message in `frame` of the planar pose `pose` (yaw wrapped), stamped t_s seconds after
  /// t_0 (≤ 0: at or before it, when the robot stands at its scenario pose).
  Result take(std::string_view frame, const Pose& pose, double t_s);

  const std::optional<Pose>& origin() const noexcept { return origin_; }
  /// The origin given from outside (a restarted node's, from the launch: `--odom-origin`).
  void set_origin(const Pose& origin) { origin_ = origin; }
  std::uint64_t wrong_frames() const noexcept { return wrong_frames_; }
  std::uint64_t without_origin() const noexcept { return without_origin_; }
  const RosBinding& binding() const noexcept { return binding_; }

 private:
  RosBinding binding_;
  Pose scenario_pose_;
  std::optional<Pose> origin_;
  std::uint64_t wrong_frames_ = 0, without_origin_ = 0;
};

/// The odometry origins the nodes publish on /tf_static (world → <odom frame>, transient-local):
/// for a process that joins after t_0 and so cannot fix them itself (`cotrack monitor`).
class OdomOriginListener {
 public:
  explicit OdomOriginListener(const Participant& participant);
  /// Gives each input still without an origin the one heard for its frame, if any.
  void update(std::vector<PoseInput>& inputs);
  dds_entity_t handle() const noexcept { return reader_.handle(); }

 private:
  Reader<wire::TFMessage> reader_;
  std::vector<std::pair<std::string, Pose>> heard_;  // odom frame → its world pose
};

/// A robot's pose as it comes off the wire, whichever the message type.
struct HeardPose {
  std::string frame;
  std::int64_t stamp_ns = 0;
  Pose pose;                  ///< yaw wrapped
  std::optional<Velocity> u;  ///< Odometry's body twist; none from a PoseStamped
};

/// A reader of a robot's pose topic: nav_msgs/Odometry (source odom or world) or
/// geometry_msgs/PoseStamped (source pose), best effort.
class PoseReader {
 public:
  PoseReader(const Participant& participant, const RosBinding& binding, int depth = 10);
  PoseReader(const Participant& participant, const std::string& dds_topic, PoseSource source, int depth = 10);
  /// With a QoS of its own instead of best effort (which matches any publisher): where the
  /// writer must see this reader acknowledge it (OdometryRecorder's leader reader).
  PoseReader(const Participant& participant, const std::string& dds_topic, PoseSource source, const QosProfile& qos);
  ~PoseReader();
  PoseReader(PoseReader&&) noexcept;
  PoseReader& operator=(PoseReader&&) noexcept;
  /// Every message waiting, oldest first (a quaternion that is not a planar rotation dropped).
  std::vector<HeardPose> take();
  bool wait(std::chrono::nanoseconds timeout);
  std::uint32_t matched_writers() const;
  dds_entity_t handle() const noexcept;
  void attach_matched_to(WaitSet& waitset) const;
  /// Wakes `waitset` when a message is waiting.
  void attach_data_to(WaitSet& waitset) const;
  /// Messages dropped as invalid (wire::is_valid).
  std::uint64_t rejected() const noexcept;

 private:
  std::unique_ptr<Reader<wire::Odometry>> odometry_;
  std::unique_ptr<Reader<wire::PoseStamped>> pose_;
};

/// A writer of a robot's pose topic as its base publishes it: nav_msgs/Odometry (source odom
/// or world; pose in pose.frame, twist in base_frame) or geometry_msgs/PoseStamped (source
/// pose, in pose.frame), reliable as ROS 2's default.
class PoseWriter {
 public:
  PoseWriter(const Participant& participant, const RosBinding& binding);
  ~PoseWriter();
  PoseWriter(PoseWriter&&) noexcept;
  PoseWriter& operator=(PoseWriter&&) noexcept;
  /// `pose` in the binding's pose frame, the body twist u (Odometry only), stamped `stamp`.
  void write(const Pose& pose, const Velocity& u, const wire::Time& stamp);
  std::uint32_t matched_readers() const;
  dds_entity_t handle() const noexcept;

 private:
  std::string frame_, child_;
  std::unique_ptr<Writer<wire::Odometry>> odometry_;
  std::unique_ptr<Writer<wire::PoseStamped>> pose_;
};

/// "x,y,θ" or "I=x,y,θ" (θ in radians): a restarted node's odometry origin (`--odom-origin`).
/// InputError ("--odom-origin") otherwise.
std::pair<std::optional<int>, Pose> parse_odom_origin(std::string_view text);
/// The text parse_odom_origin reads back exactly ("%.17g").
std::string odom_origin_text(int robot, const Pose& origin);

}  // namespace cotrack::runtime
