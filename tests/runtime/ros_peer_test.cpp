// cmd_vel between cotrack and a program that knows only ROS 2's type name and layout
// (tests/runtime/ros_peer: its own IDL, compiled apart, no cotrack code), both ways, with the
// peer sending XTypes type information and without it (as rmw_cyclonedds). cotrack's types
// carry none (idlc -t), so these four cases cover how Cyclone 0.10 matches ROS 2 endpoints.

#include <gtest/gtest.h>

#include <sstream>

#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cli/cli_support.hpp"
#include "support/loopback_dds.hpp"

namespace cotrack::runtime {
namespace {

using namespace std::chrono_literals;
using cotrack::testing::ChildProcess;
using cotrack::testing::LoopbackDomain;
using cotrack::testing::TempDir;
using cotrack::testing::wait_for;

class RosPeer : public ::testing::TestWithParam<const char*> {
 protected:
  std::string peer() const {
    return std::string(GetParam()) == std::string("typeinfo") ? COTRACK_ROS_PEER_TYPEINFO : COTRACK_ROS_PEER_NOTYPEINFO;
  }
};

TEST_P(RosPeer, ReceivesAndDecodesCmdVelPublishedByCotrack) {
  LoopbackDomain domain;
  TempDir dir;
  const std::string topic = TopicNames().cmd_vel(3);
  ChildProcess sub({peer(), "sub", domain.arg(), topic, "3", "20"}, dir.path() / "peer.log");
  const Participant p(domain.id());
  Writer<wire::Twist> writer(p, topic, QosProfile::publish_default());
  const Velocity u{0.123456789012345678, -1.5e-3};
  // Publish until the peer has what it waited for (it exits), at most 20 s.
  ASSERT_TRUE(wait_for([&] {
    writer.write(twist_of(u));
    return !sub.running();
  }, 20s)) << sub.log();
  ASSERT_EQ(sub.poll(), 0) << sub.log();
  std::istringstream lines(sub.log());
  int twists = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("twist ", 0) != 0) continue;
    std::istringstream in(line.substr(6));
    double lx, ly, lz, ax, ay, az;
    ASSERT_TRUE(in >> lx >> ly >> lz >> ax >> ay >> az) << line;
    EXPECT_EQ(lx, u.v);  // %.17g: the exact double
    EXPECT_EQ(ly, 0.0);
    EXPECT_EQ(lz, 0.0);
    EXPECT_EQ(ax, 0.0);
    EXPECT_EQ(ay, 0.0);
    EXPECT_EQ(az, u.omega);
    ++twists;
  }
  EXPECT_EQ(twists, 3) << sub.log();
}

TEST_P(RosPeer, CotrackDecodesCmdVelPublishedByThePeer) {
  LoopbackDomain domain;
  TempDir dir;
  const std::string topic = TopicNames("tb3_").cmd_vel(1);
  const Participant p(domain.id());
  Reader<wire::Twist> reader(p, topic, QosProfile::subscribe_best_effort());
  ChildProcess pub({peer(), "pub", domain.arg(), topic, "0.25", "-0.75", "20"}, dir.path() / "peer.log");
  std::vector<Received<wire::Twist>> got;
  ASSERT_TRUE(wait_for([&] {
    for (auto& r : reader.take()) got.push_back(r);
    return got.size() >= 3;
  }, 20s)) << pub.log();
  for (const auto& r : got) {
    EXPECT_EQ(velocity_of(r.message).v, 0.25);
    EXPECT_EQ(velocity_of(r.message).omega, -0.75);
  }
  EXPECT_EQ(reader.rejected(), 0u);
  pub.stop();
}

INSTANTIATE_TEST_SUITE_P(TypeInformation, RosPeer, ::testing::Values("typeinfo", "notypeinfo"));

}  // namespace
}  // namespace cotrack::runtime
