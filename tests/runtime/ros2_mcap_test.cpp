// runtime/ros2_mcap.hpp (the ros2 profile's schemas, QoS metadata and topic names) and
// runtime/mcap_recorder.hpp (a fleet's topics recorded over loopback DDS): what is recorded
// is read back from the file by this test's own record parser and decoded by wire::decode.

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "cotrack/runtime/cdr.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/mcap_recorder.hpp"
#include "cotrack/runtime/ros2_mcap.hpp"
#include "cotrack/runtime/ros_bindings.hpp"
#include "cotrack/runtime/run_recording.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/run.hpp"
#include "support/loopback_dds.hpp"

namespace cotrack::runtime {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

const std::string kRule = "\n" + std::string(80, '=') + "\nMSG: ";

TEST(Ros2Mcap, OdometrysSchemaIsItsDefinitionThenEachDependencyOnceDepthFirst) {
  const std::string d = ros2msg_definition("nav_msgs/msg/Odometry");
  const std::string expected =
      "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
      "geometry_msgs/TwistWithCovariance twist\n" +
      kRule + "geometry_msgs/PoseWithCovariance\ngeometry_msgs/Pose pose\nfloat64[36] covariance\n" +
      kRule + "geometry_msgs/Pose\ngeometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n" +
      kRule + "geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" +
      kRule + "geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n" +
      kRule + "geometry_msgs/TwistWithCovariance\ngeometry_msgs/Twist twist\nfloat64[36] covariance\n" +
      kRule + "geometry_msgs/Twist\ngeometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n" +
      kRule + "geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n" +
      kRule + "std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" +
      kRule + "builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
  EXPECT_EQ(d, expected);
}

TEST(Ros2Mcap, BroadcastsSchemaIsTheRepositorysMsgFileWithItsDependencies) {
  std::ifstream in(fs::path(COTRACK_SOURCE_DIR) / "msg" / "Broadcast.msg");
  const std::string file((std::istreambuf_iterator<char>(in)), {});
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(ros2msg_definition("cotrack_msgs/msg/Broadcast"),
            file + kRule + "std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + kRule +
                "builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n");
  EXPECT_THROW(ros2msg_definition("sensor_msgs/msg/Imu"), std::invalid_argument);
}

TEST(Ros2Mcap, OfferedQosIsAYamlListOfOneProfileInRosbag2sFormat) {
  const YAML::Node reliable = YAML::Load(offered_qos_profiles_yaml(QosProfile::publish_default()));
  ASSERT_TRUE(reliable.IsSequence());
  ASSERT_EQ(reliable.size(), 1u);
  const YAML::Node p = reliable[0];
  // rmw's enum values (rmw/types.h): keep_last 1, reliable 1, best_effort 2, transient_local 1,
  // volatile 2, automatic 1.
  EXPECT_EQ(p["history"].as<int>(), 1);
  EXPECT_EQ(p["depth"].as<int>(), 10);
  EXPECT_EQ(p["reliability"].as<int>(), 1);
  EXPECT_EQ(p["durability"].as<int>(), 2);
  for (const char* d : {"deadline", "lifespan", "liveliness_lease_duration"}) {
    EXPECT_EQ(p[d]["sec"].as<std::int64_t>(), 9223372036) << d;  // RMW_DURATION_INFINITE
    EXPECT_EQ(p[d]["nsec"].as<std::int64_t>(), 854775807) << d;
  }
  EXPECT_EQ(p["liveliness"].as<int>(), 1);
  EXPECT_FALSE(p["avoid_ros_namespace_conventions"].as<bool>());
  const YAML::Node b = YAML::Load(offered_qos_profiles_yaml(QosProfile::broadcast()))[0];
  EXPECT_EQ(b["reliability"].as<int>(), 2);
  EXPECT_EQ(b["depth"].as<int>(), 1);
  EXPECT_EQ(YAML::Load(offered_qos_profiles_yaml(QosProfile::origin()))[0]["durability"].as<int>(), 1);
}

TEST(Ros2Mcap, TopicsAreRosNames) {
  EXPECT_EQ(ros_topic_of("rt/robot1/odom"), "/robot1/odom");
  EXPECT_EQ(ros_topic_of("rt/cotrack/origin"), "/cotrack/origin");
  EXPECT_EQ(ros_topic_of("plain"), "/plain");
}

/// The messages of an MCAP file, by topic: a pass over its records (chunks opened).
struct ReadBack {
  std::map<std::string, std::vector<Bytes>> by_topic;
  std::map<std::string, std::string> type_of_topic;
  std::map<std::string, std::string> qos_of_topic;
};

std::uint64_t le(const Bytes& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t{b.at(at + static_cast<std::size_t>(i))} << (8 * i);
  return v;
}
std::string str_at(const Bytes& b, std::size_t& at) {
  const auto n = static_cast<std::size_t>(le(b, at, 4));
  std::string s(b.begin() + static_cast<std::ptrdiff_t>(at + 4), b.begin() + static_cast<std::ptrdiff_t>(at + 4 + n));
  at += 4 + n;
  return s;
}

void parse_records(const Bytes& b, std::size_t from, std::size_t to, ReadBack& out,
                   std::map<std::uint16_t, std::string>& topic_of, std::map<std::uint16_t, std::string>& schema_of) {
  for (std::size_t at = from; at < to;) {
    const std::uint8_t op = b.at(at);
    const std::size_t len = static_cast<std::size_t>(le(b, at + 1, 8));
    const std::size_t c = at + 9;
    if (op == 0x0F) return;  // Data End: the summary repeats what was read
    if (op == 0x03) {
      std::size_t p = c + 2;
      schema_of[static_cast<std::uint16_t>(le(b, c, 2))] = str_at(b, p);
    } else if (op == 0x04) {
      std::size_t p = c + 4;
      const std::string topic = str_at(b, p);
      topic_of[static_cast<std::uint16_t>(le(b, c, 2))] = topic;
      out.type_of_topic[topic] = schema_of[static_cast<std::uint16_t>(le(b, c + 2, 2))];
      str_at(b, p);  // encoding
      p += 4;        // the map's length: one entry
      if (str_at(b, p) == "offered_qos_profiles") out.qos_of_topic[topic] = str_at(b, p);
    } else if (op == 0x05) {
      out.by_topic[topic_of.at(static_cast<std::uint16_t>(le(b, c, 2)))].emplace_back(
          b.begin() + static_cast<std::ptrdiff_t>(c + 22), b.begin() + static_cast<std::ptrdiff_t>(c + len));
    } else if (op == 0x06) {
      const std::size_t records = c + 8 + 8 + 8 + 4 + 4 + static_cast<std::size_t>(le(b, c + 28, 4)) + 8;
      parse_records(b, records, c + len, out, topic_of, schema_of);
    }
    at = c + len;
  }
}

ReadBack read_back(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const Bytes b((std::istreambuf_iterator<char>(in)), {});
  ReadBack out;
  std::map<std::uint16_t, std::string> topic_of, schema_of;
  parse_records(b, 8, b.size() - 8, out, topic_of, schema_of);
  return out;
}

// A recorder on loopback DDS records what publishers send, as sent: the odometry and the
// broadcasts of two robots and the leader, the origin published before the recorder existed
// (transient-local), and nothing on topics nobody publishes.
TEST(McapRecorder, RecordsEverySampleAsItWasSent) {
  cotrack::testing::LoopbackDomain domain;
  const Participant p(domain.id());
  const TopicNames names;
  Writer<wire::Origin> origin(p, TopicNames::origin(), QosProfile::origin());
  origin.write({{1700000000, 5}, wire::Origin::kSystem});
  Writer<wire::Ready> started(p, names.started(2), QosProfile::started());
  wire::Ready up;
  up.robot_id = 2;
  up.header.frame_id = "robot2";
  started.write(up);
  const fs::path file = fs::temp_directory_path() / ("cotrack-recorder-" + std::to_string(::getpid()) + ".mcap");
  McapRecorder recorder(domain.id(), {1, 2}, file);
  Writer<wire::Odometry> leader_odom(p, TopicNames::leader_odom(), QosProfile::publish_default());
  Writer<wire::Odometry> odom1(p, names.odom(1), QosProfile::publish_default());
  Writer<wire::Odometry> odom2(p, names.odom(2), QosProfile::publish_default());
  Writer<wire::Broadcast> bc1(p, names.broadcast(1), QosProfile::broadcast());
  const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((recorder.robot_odometry_matched() < 2 || bc1.matched_readers() < 1 || leader_odom.matched_readers() < 1) &&
         std::chrono::steady_clock::now() < limit)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(recorder.robot_odometry_matched(), 2u);

  std::vector<wire::Odometry> sent1, sent2, sent0;
  std::vector<wire::Broadcast> sent_bc;
  for (int k = 0; k < 20; ++k) {
    const wire::Time stamp{100, static_cast<std::uint32_t>(k * 1000)};
    sent0.push_back(odometry_of({0.1 * k, -1.0, 0.01 * k}, {4.0, 0.8}, stamp, "world", "leader"));
    sent1.push_back(odometry_of({1.0 + k, 2.0, 3.5 + k}, {0.5, -0.25}, stamp, "world", "robot1/base_link"));
    sent2.push_back(odometry_of({-1.0 * k, 0.0, -3.0}, {0.0, 0.0}, stamp, "world", "robot2/base_link"));
    sent_bc.push_back(broadcast_msg(1, k, {0.5 * k, 0.25, 1.0 - k}, stamp));
    leader_odom.write(sent0.back());
    odom1.write(sent1.back());
    odom2.write(sent2.back());
    bc1.write(sent_bc.back());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // Best effort on loopback: everything arrives unless a queue overflows (1000 deep here).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  recorder.close();
  EXPECT_EQ(recorder.messages(), 82u);

  const ReadBack r = read_back(file);
  fs::remove(file);
  auto odometry_equal = [](const wire::Odometry& a, const wire::Odometry& b) {
    return a.header.stamp.sec == b.header.stamp.sec && a.header.stamp.nanosec == b.header.stamp.nanosec &&
           a.header.frame_id == b.header.frame_id && a.child_frame_id == b.child_frame_id &&
           a.pose.pose.position.x == b.pose.pose.position.x && a.pose.pose.position.y == b.pose.pose.position.y &&
           a.pose.pose.orientation.z == b.pose.pose.orientation.z && a.pose.pose.orientation.w == b.pose.pose.orientation.w &&
           a.twist.twist.linear.x == b.twist.twist.linear.x && a.twist.twist.angular.z == b.twist.twist.angular.z;
  };
  const std::map<std::string, const std::vector<wire::Odometry>*> odoms{
      {"/leader/odom", &sent0}, {"/robot1/odom", &sent1}, {"/robot2/odom", &sent2}};
  for (const auto& [topic, sent] : odoms) {
    ASSERT_EQ(r.by_topic.count(topic), 1u) << topic;
    const std::vector<Bytes>& got = r.by_topic.at(topic);
    ASSERT_EQ(got.size(), sent->size()) << topic;
    EXPECT_EQ(r.type_of_topic.at(topic), "nav_msgs/msg/Odometry");
    for (std::size_t k = 0; k < got.size(); ++k) {
      // The bytes as they went over the wire: Cyclone's writer sends exactly wire::encode's.
      EXPECT_EQ(got[k], wire::encode((*sent)[k])) << topic << " #" << k;
      const wire::Decoded<wire::Odometry> d = wire::decode<wire::Odometry>(got[k].data(), got[k].size());
      ASSERT_TRUE(d.message) << topic << " #" << k;
      EXPECT_TRUE(odometry_equal(*d.message, (*sent)[k])) << topic << " #" << k;
    }
  }
  const std::vector<Bytes>& bcs = r.by_topic.at("/robot1/cotrack/broadcast");
  ASSERT_EQ(bcs.size(), sent_bc.size());
  EXPECT_EQ(r.type_of_topic.at("/robot1/cotrack/broadcast"), "cotrack_msgs/msg/Broadcast");
  EXPECT_NE(r.qos_of_topic.at("/robot1/cotrack/broadcast").find("reliability: 2"), std::string::npos);
  for (std::size_t k = 0; k < bcs.size(); ++k) {
    const auto d = wire::decode<wire::Broadcast>(bcs[k].data(), bcs[k].size());
    ASSERT_TRUE(d.message);
    EXPECT_EQ(d.message->k, static_cast<std::int64_t>(k));
    EXPECT_EQ(d.message->x, sent_bc[k].x);
    EXPECT_EQ(d.message->theta, sent_bc[k].theta);
  }
  // The origin, written before the recorder subscribed: had from the writer's history.
  ASSERT_EQ(r.by_topic.count("/cotrack/origin"), 1u);
  const auto o = wire::decode<wire::Origin>(r.by_topic.at("/cotrack/origin")[0].data(), r.by_topic.at("/cotrack/origin")[0].size());
  ASSERT_TRUE(o.message);
  EXPECT_EQ(o.message->stamp.sec, 1700000000);
  EXPECT_EQ(o.message->clock, wire::Origin::kSystem);
  // Robot 2's node said it was up before the recorder existed (transient-local, as the origin).
  ASSERT_EQ(r.by_topic.count("/robot2/cotrack/started"), 1u);
  const auto u = wire::decode<wire::Ready>(r.by_topic.at("/robot2/cotrack/started")[0].data(),
                                           r.by_topic.at("/robot2/cotrack/started")[0].size());
  ASSERT_TRUE(u.message);
  EXPECT_EQ(u.message->robot_id, 2);
  // Nobody published cmd_vel or robot 2's broadcasts: no channel for them.
  EXPECT_EQ(r.by_topic.count("/robot1/cmd_vel"), 0u);
  EXPECT_EQ(r.type_of_topic.count("/robot2/cotrack/broadcast"), 0u);
}

/// The topics and message counts of `cotrack run --mcap` on the paper scenario (1 s) with `sets`.
ReadBack recorded_run(const std::vector<std::string>& sets, std::size_t* outputs, RunRecordingOptions options = {},
                      std::vector<std::vector<Pose>>* poses = nullptr) {
  std::vector<std::string> all{"simulation.t_final=1"};
  all.insert(all.end(), sets.begin(), sets.end());
  const Scenario s =
      load_scenario_file((fs::path(COTRACK_SOURCE_DIR) / "scenarios" / "paper.yaml").string(), all);
  const fs::path file = fs::temp_directory_path() / ("cotrack-run-recording-" + std::to_string(::getpid()) + ".mcap");
  RunRecording rec(s, file, options);
  *outputs = 0;
  stream_run(s, [&](const Sample& x) {
    rec.add(x);
    ++*outputs;
    if (poses) poses->emplace_back(x.poses.begin(), x.poses.end());  // a Sample views the run's arrays
  });
  rec.close();
  ReadBack r = read_back(file);
  fs::remove(file);
  return r;
}

// A run records each robot's broadcast only where the simulated robot sent its true pose at
// every t_k: with an event trigger, sensing noise or the continuous law its topic is absent.
TEST(RunRecording, BroadcastsAreLeftOutWhereTheRobotsDidNotSendTheirPoseAtEverySample) {
  std::size_t n = 0;
  const ReadBack periodic = recorded_run({}, &n);
  EXPECT_EQ(n, 26u);  // 0, 0.04, …, 1
  for (const std::string topic : {"/robot1/cotrack/broadcast", "/leader/cotrack/broadcast", "/robot3/odom", "/robot3/cmd_vel"})
    EXPECT_EQ(periodic.by_topic.count(topic) ? periodic.by_topic.at(topic).size() : 0u, n) << topic;
  EXPECT_EQ(periodic.by_topic.at("/cotrack/origin").size(), 1u);
  for (const std::string set : {"controller.trigger={rule: threshold, c0: 0.01}", "sensing.noise=0.01"}) {
    const ReadBack r = recorded_run({set}, &n);
    EXPECT_EQ(r.type_of_topic.count("/robot1/cotrack/broadcast"), 0u) << set;
    EXPECT_EQ(r.by_topic.at("/leader/cotrack/broadcast").size(), n) << set << ": the leader sends every sample";
    EXPECT_EQ(r.by_topic.at("/robot1/odom").size(), n) << set;
  }
  const ReadBack continuous = recorded_run({"controller.law=continuous"}, &n);
  EXPECT_EQ(continuous.type_of_topic.count("/robot1/cotrack/broadcast"), 0u);
  EXPECT_EQ(continuous.type_of_topic.count("/leader/cotrack/broadcast"), 0u);
  EXPECT_EQ(continuous.by_topic.at("/robot1/cmd_vel").size(), n);
}

TEST(RunRecording, CmdVelAsTwistStampedCarriesTheBaseFrameAndTheOutputTime) {
  std::size_t n = 0;
  RunRecordingOptions o;
  o.cmd_vel = CmdVelType::twist_stamped;
  o.robot_prefix = "tb3_";
  const ReadBack r = recorded_run({}, &n, o);
  ASSERT_EQ(r.type_of_topic.at("/tb3_2/cmd_vel"), "geometry_msgs/msg/TwistStamped");
  const std::vector<Bytes>& cmds = r.by_topic.at("/tb3_2/cmd_vel");
  ASSERT_EQ(cmds.size(), n);
  const auto d = wire::decode<wire::TwistStamped>(cmds[5].data(), cmds[5].size());
  ASSERT_TRUE(d.message);
  EXPECT_EQ(d.message->header.frame_id, "tb3_2/base_link");
  EXPECT_EQ(d.message->header.stamp.sec, 0);
  EXPECT_EQ(d.message->header.stamp.nanosec, 200'000'000u);  // output 5: t = 0.2 s
}

/// The one message of `topic` decoded as M.
template <class M>
M decoded(const ReadBack& r, const std::string& topic, std::size_t at) {
  const Bytes& b = r.by_topic.at(topic).at(at);
  const auto d = wire::decode<M>(b.data(), b.size());
  EXPECT_TRUE(d.message) << topic;
  return d.message ? *d.message : M{};
}

double yaw_of(const wire::Quaternion& q) { return yaw_from_quaternion(q).value_or(NAN); }
Pose pose_of(const wire::Pose& p) { return {p.position.x, p.position.y, yaw_of(p.orientation)}; }

// REP 105, the default binding: each robot's odometry is in its own odom frame, from zero where
// it stood at t = 0, and /tf_static says where that frame stands in the world — so that the world
// pose the run computed is, to rounding, the static origin ⊕ the recorded odometry, as a node
// reads a real base (runtime/ros_bindings.hpp).
TEST(RunRecording, OdometryIsInEachRobotsOdomFrameFromZeroAndTfStaticPlacesItInTheWorld) {
  std::size_t n = 0;
  std::vector<std::vector<Pose>> poses;
  const ReadBack r = recorded_run({}, &n, {}, &poses);
  ASSERT_EQ(poses.size(), n);
  ASSERT_EQ(r.by_topic.at("/tf_static").size(), 1u);
  const auto statics = decoded<wire::TFMessage>(r, "/tf_static", 0);
  ASSERT_EQ(statics.transforms.size(), 4u);
  EXPECT_EQ(r.by_topic.at("/tf").size(), 2 * n);  // the leader's and the bases' per output time
  for (int id = 1; id <= 4; ++id) {
    const std::string ns = "robot" + std::to_string(id);
    const wire::TransformStamped& o = statics.transforms[static_cast<std::size_t>(id - 1)];
    EXPECT_EQ(o.header.frame_id, "world");
    ASSERT_EQ(o.child_frame_id, ns + "/odom");
    const Pose origin{o.transform.translation.x, o.transform.translation.y, yaw_of(o.transform.rotation)};
    const Pose& start = poses[0][static_cast<std::size_t>(id)];
    EXPECT_NEAR(origin.x, start.x, 1e-15);
    EXPECT_NEAR(origin.y, start.y, 1e-15);
    EXPECT_NEAR(std::remainder(origin.theta - start.theta, 2 * M_PI), 0.0, 1e-15);
    for (std::size_t k : {std::size_t{0}, std::size_t{5}, n - 1}) {
      const auto odom = decoded<wire::Odometry>(r, "/" + ns + "/odom", k);
      EXPECT_EQ(odom.header.frame_id, ns + "/odom");
      EXPECT_EQ(odom.child_frame_id, ns + "/base_link");
      const Pose q = pose_of(odom.pose.pose);
      if (k == 0) {  // the base booted here
        EXPECT_NEAR(q.x, 0.0, 1e-15);
        EXPECT_NEAR(q.y, 0.0, 1e-15);
        EXPECT_NEAR(q.theta, 0.0, 1e-15);
      }
      const Pose world = compose(origin, q);
      const Pose& truth = poses[k][static_cast<std::size_t>(id)];
      EXPECT_NEAR(world.x, truth.x, 1e-12) << ns << " at output " << k;
      EXPECT_NEAR(world.y, truth.y, 1e-12) << ns << " at output " << k;
      EXPECT_NEAR(std::remainder(world.theta - truth.theta, 2 * M_PI), 0.0, 1e-12) << ns << " at output " << k;
    }
  }
}

// Bindings of the scenario's own: a namespace, a world-frame odometry, motion capture. Each
// robot's topics are what its binding names, of the type it says, in its frame.
TEST(RunRecording, EachRobotsTopicsTypesAndFramesAreItsBindings) {
  std::size_t n = 0;
  std::vector<std::vector<Pose>> poses;
  const ReadBack r = recorded_run({"robots[0].ros.namespace=tb3_0", "robots[0].ros.cmd_vel.type=twist-stamped",
                                   "robots[1].ros.pose.source=world",
                                   "robots[2].ros.pose={source: pose, topic: /vrpn_mocap/r3/pose}"},
                                  &n, {}, &poses);
  EXPECT_EQ(r.type_of_topic.at("/tb3_0/odom"), "nav_msgs/msg/Odometry");
  EXPECT_EQ(r.type_of_topic.at("/tb3_0/cmd_vel"), "geometry_msgs/msg/TwistStamped");
  EXPECT_EQ(decoded<wire::TwistStamped>(r, "/tb3_0/cmd_vel", 3).header.frame_id, "tb3_0/base_link");
  EXPECT_EQ(r.type_of_topic.at("/robot2/cmd_vel"), "geometry_msgs/msg/Twist");
  EXPECT_EQ(r.type_of_topic.count("/robot1/odom"), 0u);
  EXPECT_EQ(r.by_topic.at("/tb3_0/cotrack/broadcast").size(), n);
  // robot 2: world-frame odometry, the run's pose itself; robot 3: PoseStamped in the world.
  const auto w = decoded<wire::Odometry>(r, "/robot2/odom", 7);
  EXPECT_EQ(w.header.frame_id, "world");
  EXPECT_EQ(w.pose.pose.position.x, poses[7][2].x);
  EXPECT_EQ(r.type_of_topic.at("/vrpn_mocap/r3/pose"), "geometry_msgs/msg/PoseStamped");
  const auto m = decoded<wire::PoseStamped>(r, "/vrpn_mocap/r3/pose", 7);
  EXPECT_EQ(m.header.frame_id, "world");
  EXPECT_EQ(m.pose.position.y, poses[7][3].y);
  // Only the odometry frames (tb3_0's and robot 4's) stand on /tf_static.
  const auto statics = decoded<wire::TFMessage>(r, "/tf_static", 0);
  ASSERT_EQ(statics.transforms.size(), 2u);
  EXPECT_EQ(statics.transforms[0].child_frame_id, "tb3_0/odom");
  EXPECT_EQ(statics.transforms[1].child_frame_id, "robot4/odom");
}

TEST(McapRecorder, ARecorderNotClosedLeavesNoFile) {
  cotrack::testing::LoopbackDomain domain;
  const fs::path dir = fs::temp_directory_path() / ("cotrack-recorder-unclosed-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  { McapRecorder recorder(domain.id(), {1}, dir / "x.mcap"); }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cotrack::runtime
