#pragma once
// A thin RAII layer over Cyclone DDS's C API: one class per entity, nothing else.
//
//   Participant  joins a DDS domain (the id from --domain or ROS_DOMAIN_ID, see domain.hpp) as
//                a ROS 2 participant of a given distro: USER_DATA `enclave=/;` as rmw sets it,
//                and the distro for its ros_discovery_info (runtime/ros_graph.hpp);
//   Writer<M>    a topic and a data writer of message M (wire.hpp);
//   Reader<M>    a topic and a data reader of M; take() drops and counts invalid messages;
//   WaitSet      blocks, for a bounded time, until one of its readers has data.
//
// M is one of wire::Twist, TwistStamped, Odometry, Clock, Broadcast, Ready, Header; the DDS type
// (e.g. geometry_msgs::msg::dds_::Twist_) and the conversion to and from idlc's C struct are
// chosen by M, in src/runtime, so no generated header leaks out of the runtime.
//
// QoS (QosProfile): the profiles ROS 2 uses, named for their purpose. A reader matches a
// writer when it asks no more than the writer offers (reliability, durability); history
// depth plays no part. So cotrack publishes cmd_vel and odom reliable (ROS 2's default) and
// subscribes best effort, and matches any ROS 2 publisher and subscriber.
//
// Failures to create an entity throw DdsError, a std::runtime_error with Cyclone's reason —
// but an endpoint a secured participant's permissions refuse throws InputError naming the
// enclave's permissions.p7s (the wrong enclave, or a keystore of another graph).
// A participant that cannot start (bad CYCLONEDDS_URI, bad domain, no usable interface)
// throws InputError instead: it is the user's configuration, and the CLI exits 2.

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cotrack::runtime {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code);
  dds_return_t code() const noexcept { return code_; }

 private:
  dds_return_t code_;
};

/// Owns one dds_entity_t (deleted with its children on destruction). Move-only.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) noexcept : handle_(handle) {}
  ~Entity();
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const noexcept { return handle_; }
  explicit operator bool() const noexcept { return handle_ > 0; }

 private:
  dds_entity_t handle_ = 0;
};

/// The ROS 2 distribution whose wire a participant speaks where they differ: only the size of
/// rmw_dds_common's Gid on ros_discovery_info (Jazzy 16 bytes, Humble 24; ros_graph.hpp).
enum class RosDistro { jazzy, humble };

/// A participant's DDS Security (runtime/security/environment.hpp resolves it from ROS 2's
/// ROS_SECURITY_* variables and --enclave): the enclave it announces in USER_DATA and, when
/// secured, the dds.sec.* properties set on its QoS (Cyclone's three plugins, the enclave's
/// files). No properties: an unsecured participant.
struct ParticipantSecurity {
  std::string enclave = "/";
  std::vector<std::pair<std::string, std::string>> properties;
  std::string secure_root;  ///< the enclave's folder (for messages), when secured
  bool secured() const noexcept { return !properties.empty(); }
};

/// A DDS domain participant.
class Participant {
 public:
  /// Joins `domain_id` (0..232) with the configuration of CYCLONEDDS_URI (if set), with the
  /// participant USER_DATA `enclave=/;` that rmw_cyclonedds gives a participant without
  /// security (ROS 2's graph tools read the enclave from it).
  /// InputError (naming CYCLONEDDS_URI or the domain) when DDS cannot start; Cyclone's own
  /// log lines about it are captured into that one message instead of being printed.
  ///
  /// Secured (`security.secured()`): the dds.sec.* properties on its QoS and USER_DATA
  /// `enclave=<enclave>;`; a refusal by DDS Security is an InputError naming the enclave's
  /// folder, with Cyclone's words.
  explicit Participant(std::uint32_t domain_id, RosDistro distro = RosDistro::jazzy,
                       ParticipantSecurity security = {});

  dds_entity_t handle() const noexcept { return entity_.get(); }
  std::uint32_t domain_id() const noexcept { return domain_id_; }
  RosDistro ros_distro() const noexcept { return distro_; }
  /// The enclave in USER_DATA ("/" unless given, as rmw).
  const std::string& enclave() const noexcept { return security_.enclave; }
  bool secured() const noexcept { return security_.secured(); }
  /// The enclave's permissions.p7s (for messages): a Writer or Reader its permissions refuse
  /// is an InputError naming it.
  std::string permissions_file() const;

 private:
  Entity entity_;
  std::uint32_t domain_id_ = 0;
  RosDistro distro_ = RosDistro::jazzy;
  ParticipantSecurity security_;
};

/// An entity a secured participant's permissions refuse (`rc` DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
/// is the user's configuration — the wrong enclave, or a keystore made for another graph:
/// InputError naming its permissions.p7s, e.g. "enclave /cotrack/robot2 may not publish
/// rt/robot3/cmd_vel". Any other rc: nothing.
void refuse_if_not_allowed(dds_return_t rc, const Participant& p, const char* what, const std::string& topic);

struct QosProfile {
  enum class Reliability { best_effort, reliable };
  enum class Durability { volatile_, transient_local };
  Reliability reliability = Reliability::reliable;
  Durability durability = Durability::volatile_;
  int depth = 10;  ///< keep-last depth

  /// Broadcasts (cotrack_msgs/Broadcast): best effort, volatile, keep-last 1 — a late or lost
  /// sample is replaced by the next one, never retransmitted.
  static QosProfile broadcast() { return {Reliability::best_effort, Durability::volatile_, 1}; }
  /// cmd_vel, odom and /clock published: ROS 2's default, reliable, volatile, keep-last 10.
  static QosProfile publish_default() { return {Reliability::reliable, Durability::volatile_, 10}; }
  /// The leader's odometry (rt/leader/odom), published, and read by the launch's recorder:
  /// reliable, transient-local, keep-last 10. A volatile subscriber (ROS 2's default) still
  /// matches; a transient-local one that matches after a write still receives it, which the
  /// leader's handshake at t_0 needs (runtime/leader_process.hpp).
  static QosProfile leader_odometry() { return {Reliability::reliable, Durability::transient_local, 10}; }
  /// cmd_vel and odom subscribed: best effort, volatile, keep-last 10 (matches any publisher).
  static QosProfile subscribe_best_effort(int depth = 10) {
    return {Reliability::best_effort, Durability::volatile_, depth};
  }
  /// /clock subscribed, as ROS 2 does: best effort, keep-last 1.
  static QosProfile clock_subscribe() { return {Reliability::best_effort, Durability::volatile_, 1}; }
  /// A node's Ready for a lockstep simulator (rt/<prefix>I/cotrack/ready), published and
  /// subscribed: reliable, volatile, keep-last 1 — only the newest matters, and it must arrive.
  static QosProfile ready() { return {Reliability::reliable, Durability::volatile_, 1}; }
  /// The leader's time origin (rt/cotrack/origin), published and subscribed: reliable,
  /// transient-local, keep-last 1, so a process that joins late still receives it.
  static QosProfile origin() { return {Reliability::reliable, Durability::transient_local, 1}; }
  /// A process's start-up announcement to its launch (rt/<prefix>I/cotrack/started):
  /// reliable, transient-local, keep-last 1, so a launch that subscribes late still hears it.
  static QosProfile started() { return {Reliability::reliable, Durability::transient_local, 1}; }
  /// ros_discovery_info, as rmw_dds_common's context: reliable, transient-local, keep-last 1.
  static QosProfile discovery() { return {Reliability::reliable, Durability::transient_local, 1}; }
  /// rt/tf published, as tf2_ros's DynamicBroadcasterQoS: reliable, volatile, keep-last 100.
  static QosProfile tf() { return {Reliability::reliable, Durability::volatile_, 100}; }
  /// rt/tf_static published, as tf2_ros's StaticBroadcasterQoS: reliable, transient-local,
  /// keep-last 1 (so each publisher sends all its static transforms in one message).
  static QosProfile tf_static() { return {Reliability::reliable, Durability::transient_local, 1}; }
};

/// A received message with what DDS says about it.
template <class M>
struct Received {
  M message;
  std::int64_t source_timestamp_ns = 0;  ///< the writer's clock when it wrote (DDS sample info)
  std::int64_t taken_at_ns = 0;          ///< this machine's system clock when take() returned it
  /// The writer's publication handle (DDS sample info; runtime/foreign_writers.hpp tells writers apart by it).
  std::uint64_t publication_handle = 0;
};

/// A topic and a writer of M on it.
template <class M>
class Writer {
 public:
  Writer(const Participant& participant, const std::string& topic, const QosProfile& qos);
  /// Publishes m (DdsError on failure).
  void write(const M& m);
  /// Readers matched so far (as DDS discovery knows them).
  std::uint32_t matched_readers() const;
  /// Waits at most `timeout` until every reliable reader matched has acknowledged everything
  /// written (true), as DDS's wait_for_acknowledgments. A reader acknowledges only a writer it
  /// has matched itself, so this is the writer's one sign that its readers' side of the match
  /// is done too: matched_readers() counts only its own side.
  bool wait_for_acks(std::chrono::nanoseconds timeout) const;
  const std::string& topic() const noexcept { return topic_name_; }
  dds_entity_t handle() const noexcept { return writer_.get(); }

 private:
  std::string topic_name_;
  Entity topic_;
  Entity writer_;
};

/// A topic and a reader of M on it.
template <class M>
class Reader {
 public:
  Reader(const Participant& participant, const std::string& topic, const QosProfile& qos);
  /// Every sample waiting, oldest first, decoded from its bytes by wire::decode (cdr.hpp).
  /// Samples it refuses — not XCDR1, malformed, or failing wire::is_valid — are dropped and
  /// counted (rejected()).
  std::vector<Received<M>> take();
  /// Blocks until a sample is waiting or `timeout` passes; true if one is. A timeout of zero
  /// or less only looks (a deadline already past is not an error).
  bool wait(std::chrono::nanoseconds timeout);
  std::uint32_t matched_writers() const;
  std::uint64_t accepted() const noexcept { return accepted_; }
  std::uint64_t rejected() const noexcept { return rejected_; }
  const std::string& topic() const noexcept { return topic_name_; }
  dds_entity_t handle() const noexcept { return reader_.get(); }
  /// A read condition that is triggered while samples are waiting (for WaitSet).
  dds_entity_t condition() const noexcept { return condition_.get(); }

 private:
  std::string topic_name_;
  Entity topic_;
  Entity reader_;
  Entity condition_;
  Entity waitset_;  // for wait()
  std::uint64_t accepted_ = 0;
  std::uint64_t rejected_ = 0;
};

/// Waits for data on any of several readers.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  template <class M>
  void attach(const Reader<M>& reader) { attach_condition(reader.condition()); }
  /// Wakes wait() when `reader` matches or loses a writer (its subscription-matched status;
  /// reading matched_writers() resets it), so that discovery is waited for, not polled.
  template <class M>
  void attach_matched(const Reader<M>& reader) { attach_matched_status(reader.handle()); }
  /// Blocks until one attached reader has data or `timeout` passes; true if one has. A
  /// timeout of zero or less only looks.
  bool wait(std::chrono::nanoseconds timeout);

 private:
  void attach_condition(dds_entity_t condition);
  void attach_matched_status(dds_entity_t reader);
  Entity waitset_;
};

}  // namespace cotrack::runtime
