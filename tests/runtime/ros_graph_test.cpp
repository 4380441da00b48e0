// cotrack in ROS 2's graph and TF, seen by a program that knows only ROS 2's type names and
// layouts (tests/runtime/ros_peer/ros_graph_peer.c: its own IDL of rmw_dds_common's
// ParticipantEntitiesInfo and tf2_msgs' TFMessage, no cotrack code), built for Jazzy's 16-byte
// Gid and Humble's 24-byte one. A plant, one node process hosting robots 1–4 and the leader
// run as child processes on a loopback domain of their own; the peer reads what they publish
// on ros_discovery_info, rt/tf and rt/tf_static, and the endpoints DDS itself announces
// (DCPSParticipant, DCPSPublication, DCPSSubscription), which are the truth the GIDs are
// checked against.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "cli/cli_support.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/runtime/cdr.hpp"
#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/tf.hpp"
#include "support/loopback_dds.hpp"
#include "support/source_files.hpp"

namespace cotrack::runtime {
namespace {

using namespace std::chrono_literals;
using cotrack::testing::ChildProcess;
using cotrack::testing::LoopbackDomain;
using cotrack::testing::TempDir;
using cotrack::testing::wait_for;

using cotrack::testing::kPaperYaml;

// ---- What the peer printed ----

struct Endpoint {
  bool is_pub = false;
  std::string topic, type;
};
struct Node {
  std::string ns, name;
  std::vector<std::string> readers, writers;  // GIDs, hex
};
struct Info {
  std::string gid;  // hex
  std::vector<Node> nodes;
};
struct Tf {
  std::string topic, parent, child;
  std::int64_t stamp_ns = 0, received_ns = 0;
  double tx = 0, ty = 0, tz = 0, qx = 0, qy = 0, qz = 0, qw = 0;
};
struct Seen {
  std::map<std::string, std::string> participants;  // GUID → user data
  std::map<std::string, Endpoint> endpoints;         // GUID → endpoint
  std::vector<Info> infos;
  std::vector<Tf> tf;
};

Seen parse(const std::string& out) {
  Seen s;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream in(line);
    std::string what;
    in >> what;
    if (what == "participant") {
      std::string guid, ud;
      in >> guid >> ud;
      s.participants[guid] = ud;
    } else if (what == "pub" || what == "sub") {
      std::string guid;
      Endpoint e;
      e.is_pub = what == "pub";
      in >> guid >> e.topic >> e.type;
      s.endpoints[guid] = e;
    } else if (what == "info") {
      s.infos.push_back({});
      in >> s.infos.back().gid;
    } else if (what == "node" && !s.infos.empty()) {
      Node n;
      in >> n.ns >> n.name;
      s.infos.back().nodes.push_back(n);
    } else if ((what == "reader" || what == "writer") && !s.infos.empty() && !s.infos.back().nodes.empty()) {
      std::string gid;
      in >> gid;
      (what == "reader" ? s.infos.back().nodes.back().readers : s.infos.back().nodes.back().writers).push_back(gid);
    } else if (what == "tf") {
      Tf t;
      long long sec = 0, nsec = 0;
      in >> t.topic >> t.parent >> t.child >> sec >> nsec >> t.tx >> t.ty >> t.tz >> t.qx >> t.qy >> t.qz >> t.qw >>
          t.received_ns;
      t.stamp_ns = sec * 1'000'000'000LL + nsec;
      s.tf.push_back(t);
    }
  }
  return s;
}

/// The endpoint (or participant) GUID a GID stands for: its first 16 bytes; the rest must be
/// zeros (Humble's padding).
std::string guid_of_gid(const std::string& gid_hex, std::size_t gid_bytes) {
  EXPECT_EQ(gid_hex.size(), 2 * gid_bytes) << gid_hex;
  EXPECT_EQ(gid_hex.substr(32), std::string(gid_hex.size() > 32 ? gid_hex.size() - 32 : 0, '0')) << gid_hex;
  return gid_hex.substr(0, 32);
}

std::set<std::string> topics_of(const std::vector<std::string>& gids, const Seen& s, std::size_t gid_bytes) {
  std::set<std::string> out;
  for (const std::string& g : gids) {
    const auto it = s.endpoints.find(guid_of_gid(g, gid_bytes));
    if (it != s.endpoints.end()) out.insert(it->second.topic);
  }
  return out;
}

class RosGraphPeer : public ::testing::TestWithParam<const char*> {
 protected:
  std::string distro() const { return GetParam(); }
  std::string peer() const { return distro() == "humble" ? COTRACK_ROS_GRAPH_PEER_HUMBLE : COTRACK_ROS_GRAPH_PEER_JAZZY; }
  std::size_t gid_bytes() const { return distro() == "humble" ? 24 : 16; }
};

TEST_P(RosGraphPeer, SeesTheFleetAsRosNodesWhoseGidsAreTheirRealEndpointsAndItsTfTree) {
  LoopbackDomain domain;
  TempDir dir;
  const Scenario scenario = load_scenario_file(kPaperYaml);
  const int n = scenario.num_robots();
  ASSERT_EQ(n, 4);
  // Six nodes (the plant, four controllers in one process, the leader); nine child frames
  // (four odom frames on /tf_static, four base_link and the leader's on /tf).
  ChildProcess observer({peer(), domain.arg(), "90", "6", "9"}, dir.path() / "peer.log");
  const Participant self(domain.id());
  OriginListener origin_listener(self);
  const std::vector<std::string> dds{"--domain", domain.arg(), "--ros-distro", distro()};
  auto cli = [&](std::vector<std::string> v) {
    v.insert(v.begin(), COTRACK_CLI);
    v.insert(v.begin() + 3, dds.begin(), dds.end());
    return v;
  };
  ChildProcess plant(cli({"plant", kPaperYaml}), dir.path() / "plant.log");
  ChildProcess nodes(cli({"node", kPaperYaml, "--robots", "1-4", "--duration", "4"}), dir.path() / "nodes.log");
  ChildProcess leader(cli({"leader", kPaperYaml, "--start-delay", "0.5", "--duration", "4"}), dir.path() / "leader.log");
  const std::optional<TimeOrigin> origin = origin_listener.wait(60s);
  ASSERT_TRUE(origin) << leader.log();
  ASSERT_TRUE(observer.wait_exit(120s)) << "the peer is bounded by its own 90 s";
  const std::string out = observer.log();
  ASSERT_EQ(observer.poll(), 0) << out << plant.log() << nodes.log() << leader.log();
  const Seen seen = parse(out);

  // Each cotrack participant's info: its GID is a participant DDS announced, with the
  // enclave rmw sets; its nodes' GIDs are endpoints of that participant, readers as
  // subscriptions and writers as publications.
  std::map<std::pair<std::string, std::string>, const Node*> nodes_seen;
  std::map<std::pair<std::string, std::string>, std::string> participant_of_node;
  std::set<std::string> listed;
  for (const Info& info : seen.infos) {
    const std::string participant = guid_of_gid(info.gid, gid_bytes());
    ASSERT_TRUE(seen.participants.count(participant)) << info.gid;
    if (info.nodes.empty()) continue;  // a participant without nodes (none of cotrack's)
    EXPECT_EQ(seen.participants.at(participant), "enclave=/;");
    for (const Node& node : info.nodes) {
      const auto key = std::make_pair(node.ns, node.name);
      EXPECT_FALSE(nodes_seen.count(key)) << node.ns << " " << node.name << " twice";
      nodes_seen[key] = &node;
      participant_of_node[key] = participant;
      for (const auto* gids : {&node.readers, &node.writers}) {
        for (const std::string& g : *gids) {
          const std::string guid = guid_of_gid(g, gid_bytes());
          const auto it = seen.endpoints.find(guid);
          ASSERT_NE(it, seen.endpoints.end()) << node.name << ": " << g << " is no endpoint DDS announced";
          EXPECT_EQ(it->second.is_pub, gids == &node.writers) << node.name << " " << it->second.topic;
          EXPECT_EQ(guid.substr(0, 24), participant.substr(0, 24)) << "an endpoint of another participant";
          EXPECT_TRUE(listed.insert(guid).second) << it->second.topic << " listed twice";
        }
      }
    }
  }
  std::set<std::pair<std::string, std::string>> expected{{"/", "cotrack_plant"}, {"/", "cotrack_leader"}};
  for (int i = 1; i <= n; ++i) expected.insert({"/robot" + std::to_string(i), "cotrack_node"});
  std::set<std::pair<std::string, std::string>> names;
  for (const auto& [key, node] : nodes_seen) names.insert(key);
  EXPECT_EQ(names, expected);
  ASSERT_EQ(names, expected);
  // The four controllers share their process's participant; plant and leader have their own.
  std::set<std::string> controller_participants;
  for (int i = 1; i <= n; ++i) controller_participants.insert(participant_of_node.at({"/robot" + std::to_string(i), "cotrack_node"}));
  EXPECT_EQ(controller_participants.size(), 1u);
  EXPECT_NE(participant_of_node.at({"/", "cotrack_plant"}), participant_of_node.at({"/", "cotrack_leader"}));

  // Every endpoint of a cotrack participant is some node's (none would show as
  // _CREATED_BY_BARE_DDS_APP_), but for the graph topic's own writer, which is no node's.
  std::set<std::string> cotrack_prefixes;
  for (const auto& [key, p] : participant_of_node) cotrack_prefixes.insert(p.substr(0, 24));
  for (const auto& [guid, e] : seen.endpoints) {
    if (!cotrack_prefixes.count(guid.substr(0, 24)) || e.topic == "ros_discovery_info") continue;
    EXPECT_TRUE(listed.count(guid)) << (e.is_pub ? "writer" : "reader") << " on " << e.topic << " of no node";
  }

  // The endpoints each node owns, by topic.
  const std::size_t g = gid_bytes();
  for (int i = 1; i <= n; ++i) {
    const std::string r = "rt/robot" + std::to_string(i);
    const Node& node = *nodes_seen.at({"/robot" + std::to_string(i), "cotrack_node"});
    const std::set<std::string> writes = topics_of(node.writers, seen, g), reads = topics_of(node.readers, seen, g);
    for (const std::string& t : {r + "/cmd_vel", r + "/cotrack/broadcast", r + "/cotrack/started"})
      EXPECT_TRUE(writes.count(t)) << t;
    EXPECT_TRUE(reads.count(r + "/odom"));
    for (const InNeighbour& nb : scenario.graph.in_neighbours(i))
      EXPECT_TRUE(reads.count(nb.j == 0 ? "rt/leader/cotrack/broadcast" : "rt/robot" + std::to_string(nb.j) + "/cotrack/broadcast"))
          << "robot " << i << " hears " << nb.j;
  }
  const std::set<std::string> robot1_writes = topics_of(nodes_seen.at({"/robot1", "cotrack_node"})->writers, seen, g);
  EXPECT_TRUE(robot1_writes.count("rt/tf_static")) << "the process's static TF, under its first node";
  const Node& plant_node = *nodes_seen.at({"/", "cotrack_plant"});
  const std::set<std::string> plant_writes = topics_of(plant_node.writers, seen, g);
  const std::set<std::string> plant_reads = topics_of(plant_node.readers, seen, g);
  EXPECT_TRUE(plant_writes.count("rt/tf"));
  EXPECT_TRUE(plant_reads.count("rt/cotrack/origin")) << "added after start-up, published again";
  for (int i = 1; i <= n; ++i) {
    EXPECT_TRUE(plant_writes.count("rt/robot" + std::to_string(i) + "/odom"));
    EXPECT_TRUE(plant_reads.count("rt/robot" + std::to_string(i) + "/cmd_vel"));
  }
  const std::set<std::string> leader_writes = topics_of(nodes_seen.at({"/", "cotrack_leader"})->writers, seen, g);
  EXPECT_EQ(leader_writes, (std::set<std::string>{"rt/leader/cotrack/broadcast", "rt/leader/odom", "rt/tf",
                                                   "rt/cotrack/origin"}));
  EXPECT_EQ(seen.endpoints.at(guid_of_gid(nodes_seen.at({"/", "cotrack_leader"})->writers.back(), g)).type,
            "cotrack_msgs::msg::dds_::Origin_");

  // TF: the tree world → robotI/odom (static, from the node: where the base booted, its
  // scenario pose, fixed from its first odometry) → robotI/base_link (the plant, REP 105: from
  // zero where it booted), world → leader/base_link; nothing stamped after it arrived (same
  // machine, one system clock).
  std::map<std::string, std::vector<const Tf*>> by_child;
  for (const Tf& t : seen.tf) {
    by_child[t.child].push_back(&t);
    EXPECT_LE(t.stamp_ns, t.received_ns) << t.topic << " " << t.child << " stamped in the future";
  }
  for (int i = 1; i <= n; ++i) {
    const std::string ns = "robot" + std::to_string(i);
    ASSERT_TRUE(by_child.count(ns + "/odom")) << ns;
    const Pose& p = scenario.robots[static_cast<std::size_t>(i - 1)].initial_pose;
    for (const Tf* t : by_child.at(ns + "/odom")) {
      EXPECT_EQ(t->topic, "rt/tf_static");
      EXPECT_EQ(t->parent, "world");
      // O = P ⊕ p₀⁻¹ with p₀ = 0: the scenario pose P itself, to the bit in the translation.
      EXPECT_EQ(std::make_tuple(t->tx, t->ty, t->tz, t->qx, t->qy), std::make_tuple(p.x, p.y, 0.0, 0.0, 0.0));
      EXPECT_NEAR(t->qz, std::sin(p.theta / 2), 1e-15);
      EXPECT_NEAR(t->qw, std::cos(p.theta / 2), 1e-15);
    }
    ASSERT_TRUE(by_child.count(ns + "/base_link")) << ns;
    const std::vector<const Tf*>& base = by_child.at(ns + "/base_link");
    for (const Tf* t : base) {
      EXPECT_EQ(t->topic, "rt/tf");
      EXPECT_EQ(t->parent, ns + "/odom");
    }
    // Before t = 0 the base stands where it booted: the identity in its odom frame.
    const Tf& first = *base.front();
    if (first.stamp_ns < origin->ns)
      EXPECT_EQ(std::make_tuple(first.tx, first.ty, first.tz, first.qx, first.qy, first.qz, first.qw),
                std::make_tuple(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0));
  }
  ASSERT_TRUE(by_child.count("leader/base_link"));
  const std::int64_t period_ns = std::llround(scenario.controller.period_s * 1e9);
  for (const Tf* t : by_child.at("leader/base_link")) {
    EXPECT_EQ(t->topic, "rt/tf");
    EXPECT_EQ(t->parent, "world");
    EXPECT_EQ((t->stamp_ns - origin->ns) % period_ns, 0) << "stamped t_k";
    if (t->stamp_ns == origin->ns) {
      const Pose& p = scenario.leader.initial_pose();
      EXPECT_EQ(t->tx, p.x);
      EXPECT_EQ(t->ty, p.y);
      EXPECT_NEAR(t->qz, std::sin(p.theta / 2), 1e-15);
      EXPECT_NEAR(t->qw, std::cos(p.theta / 2), 1e-15);
    }
  }

  EXPECT_EQ(leader.wait_exit(60s), 0) << leader.log();
  EXPECT_EQ(nodes.wait_exit(60s), 0) << nodes.log();
  EXPECT_EQ(plant.stop(), 0) << plant.log();
}

INSTANTIATE_TEST_SUITE_P(Distros, RosGraphPeer, ::testing::Values("jazzy", "humble"));

// `cotrack launch` (lockstep sim time, so nothing here depends on the machine's pace) shows its
// own node, /cotrack_launch, with the readers it records and waits with, and passes
// --ros-distro to every process: a Humble peer decodes all seven nodes.
TEST(RosGraphLaunch, TheLaunchIsANodeToo) {
  LoopbackDomain domain;
  TempDir dir;
  ChildProcess observer({COTRACK_ROS_GRAPH_PEER_HUMBLE, domain.arg(), "90", "7", "9"}, dir.path() / "peer.log");
  ChildProcess launch({COTRACK_CLI, "launch", kPaperYaml, "--out", (dir.path() / "out").string(), "--domain", domain.arg(),
                       "--ros-distro", "humble", "--sim-time", "--duration", "4"},
                      dir.path() / "launch.log");
  ASSERT_TRUE(observer.wait_exit(120s));
  const std::string out = observer.log();
  ASSERT_EQ(observer.poll(), 0) << out << launch.log();
  const Seen seen = parse(out);
  const Node* node = nullptr;
  std::set<std::pair<std::string, std::string>> names;
  for (const Info& info : seen.infos)
    for (const Node& n : info.nodes) {
      names.insert({n.ns, n.name});
      if (n.name == "cotrack_launch") node = &n;
    }
  EXPECT_EQ(names.size(), 7u);
  ASSERT_NE(node, nullptr);
  EXPECT_EQ(node->ns, "/");
  EXPECT_TRUE(node->writers.empty());
  const std::set<std::string> reads = topics_of(node->readers, seen, 24);
  for (const std::string& t : {std::string("rt/cotrack/origin"), std::string("rt/clock"), std::string("rt/leader/odom")})
    EXPECT_TRUE(reads.count(t)) << t;
  for (int i = 1; i <= 4; ++i) {
    EXPECT_TRUE(reads.count("rt/robot" + std::to_string(i) + "/odom")) << i;
    EXPECT_TRUE(reads.count("rt/robot" + std::to_string(i) + "/cotrack/started")) << i;
  }
  EXPECT_EQ(launch.wait_exit(120s), 0) << launch.log();
}

// ---- In-process ----

TEST(RosGraph, AGidIsTheGuidPaddedToTheDistrosSize) {
  std::array<std::uint8_t, 16> guid{};
  for (std::size_t i = 0; i < 16; ++i) guid[i] = static_cast<std::uint8_t>(0xa0 + i);
  const wire::Gid jazzy = gid_of(guid, RosDistro::jazzy), humble = gid_of(guid, RosDistro::humble);
  EXPECT_EQ(jazzy.data, std::vector<std::uint8_t>(guid.begin(), guid.end()));
  ASSERT_EQ(humble.data.size(), 24u);
  EXPECT_TRUE(std::equal(guid.begin(), guid.end(), humble.data.begin()));
  EXPECT_EQ(std::vector<std::uint8_t>(humble.data.begin() + 16, humble.data.end()), std::vector<std::uint8_t>(8, 0));
  EXPECT_EQ(parse_ros_distro("humble"), RosDistro::humble);
  EXPECT_EQ(parse_ros_distro("jazzy"), RosDistro::jazzy);
  EXPECT_THROW(parse_ros_distro("iron"), InputError);
  EXPECT_THROW(parse_ros_distro("Jazzy"), InputError);
}

TEST(RosGraph, ListsEachEndpointByTheGuidDdsGaveIt) {
  LoopbackDomain domain;
  const Participant p(domain.id(), RosDistro::humble);
  Writer<wire::Twist> w(p, "rt/x/cmd_vel", QosProfile::publish_default());
  Reader<wire::Odometry> r(p, "rt/x/odom", QosProfile::subscribe_best_effort());
  RosGraph graph(p);
  const std::size_t node = graph.add_node("/x", "cotrack_node");
  graph.add_reader(node, r.handle());
  graph.add_writer(node, w.handle());
  graph.publish();
  const wire::ParticipantEntitiesInfo& info = graph.info();
  EXPECT_EQ(info.gid.data, gid_of(guid_of(p.handle()), RosDistro::humble).data);
  ASSERT_EQ(info.node_entities_info_seq.size(), 1u);
  const wire::NodeEntitiesInfo& n = info.node_entities_info_seq[0];
  EXPECT_EQ(n.node_namespace, "/x");
  EXPECT_EQ(n.node_name, "cotrack_node");
  ASSERT_EQ(n.reader_gid_seq.size(), 1u);
  ASSERT_EQ(n.writer_gid_seq.size(), 1u);
  const std::array<std::uint8_t, 16> rg = guid_of(r.handle()), wg = guid_of(w.handle()), pg = guid_of(p.handle());
  EXPECT_TRUE(std::equal(rg.begin(), rg.end(), n.reader_gid_seq[0].data.begin()));
  EXPECT_TRUE(std::equal(wg.begin(), wg.end(), n.writer_gid_seq[0].data.begin()));
  EXPECT_NE(rg, wg);
  // An endpoint's GUID shares its participant's 12-byte prefix (DDSI-RTPS 9.3.1).
  EXPECT_TRUE(std::equal(pg.begin(), pg.begin() + 12, rg.begin()));
  EXPECT_TRUE(std::equal(pg.begin(), pg.begin() + 12, wg.begin()));
  EXPECT_THROW(guid_of(0), DdsError);
}

TEST(Tf, APlanarTransformIsTheRotationAboutZByTheHeading) {
  for (double theta : {0.0, 0.3, -2.0, 3.0, 7.5}) {
    const wire::TransformStamped t = planar_transform(Pose{1.5, -2.25, theta}, {7, 9}, "world", "robot1/odom");
    EXPECT_EQ(t.header.frame_id, "world");
    EXPECT_EQ(t.child_frame_id, "robot1/odom");
    EXPECT_EQ(t.header.stamp.sec, 7);
    EXPECT_EQ(t.header.stamp.nanosec, 9u);
    EXPECT_EQ(t.transform.translation.x, 1.5);
    EXPECT_EQ(t.transform.translation.y, -2.25);
    EXPECT_EQ(t.transform.translation.z, 0.0);
    // q rotates the x axis onto (cos θ, sin θ): for q = (0, 0, s, c), R·x = (c² − s², 2cs).
    const wire::Quaternion& q = t.transform.rotation;
    EXPECT_EQ(q.x, 0.0);
    EXPECT_EQ(q.y, 0.0);
    EXPECT_NEAR(q.w * q.w + q.z * q.z, 1.0, 1e-15);
    EXPECT_NEAR(q.w * q.w - q.z * q.z, std::cos(theta), 1e-15);
    EXPECT_NEAR(2 * q.w * q.z, std::sin(theta), 1e-15);
  }
  const TopicNames names("tb3_");
  EXPECT_EQ(robot_frames(names, 2).odom, "tb3_2/odom");
  EXPECT_EQ(robot_frames(names, 2).base, "tb3_2/base_link");
  EXPECT_EQ(names.ros_namespace(2), "/tb3_2");
}

TEST(Origin, TravelsAsItsOwnMessageAndAClockOfNeitherKindIsRefused) {
  const wire::Origin sim{{1'700'000'003, 250'000'000}, wire::Origin::kSim};
  const std::vector<std::uint8_t> bytes = wire::encode(sim);
  // XCDR1 little-endian: header 00 01 00 pad, sec, nanosec, the clock byte, then padding to 4.
  ASSERT_EQ(bytes.size(), 4u + 4 + 4 + 1 + 3);
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);
  EXPECT_EQ(bytes[3], 3);
  EXPECT_EQ(bytes[12], wire::Origin::kSim);
  const wire::Decoded<wire::Origin> back = wire::decode<wire::Origin>(bytes.data(), bytes.size());
  ASSERT_TRUE(back.message);
  EXPECT_EQ(back.message->stamp.sec, sim.stamp.sec);
  EXPECT_EQ(back.message->stamp.nanosec, sim.stamp.nanosec);
  EXPECT_EQ(back.message->clock, wire::Origin::kSim);
  std::vector<std::uint8_t> other = bytes;
  other[12] = 2;
  EXPECT_EQ(wire::decode<wire::Origin>(other.data(), other.size()).refusal, wire::Refusal::invalid);
}

TEST(Origin, AnAnnouncementIsHeardWithItsClock) {
  LoopbackDomain domain;
  const Participant p(domain.id());
  OriginListener listener(p);
  const OriginAnnouncer announcer(p, TimeOrigin{42'000'000'000, ClockSource::sim});
  const std::optional<TimeOrigin> heard = listener.wait(10s);
  ASSERT_TRUE(heard);
  EXPECT_EQ(heard->ns, 42'000'000'000);
  EXPECT_EQ(heard->source, ClockSource::sim);
  EXPECT_EQ(listener.ignored(), 0u);
}

}  // namespace
}  // namespace cotrack::runtime
