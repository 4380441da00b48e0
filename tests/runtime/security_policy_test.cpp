// The least-privilege policy from a scenario's graph and the DDS Security documents
// (runtime/security/policy.hpp): pure, no openssl, no DDS.

#include <gtest/gtest.h>

#include <algorithm>

#include "cotrack/error.hpp"
#include "cotrack/runtime/launch_plan.hpp"
#include "cotrack/runtime/security/policy.hpp"
#include "support/paper_scenario.hpp"

namespace sec = cotrack::runtime::security;
using cotrack::runtime::TopicNames;

namespace {

bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

const sec::Grant& find(const std::vector<sec::Grant>& grants, const std::string& enclave) {
  for (const sec::Grant& g : grants)
    if (g.enclave == enclave) return g;
  throw std::runtime_error("no enclave " + enclave);
}

}  // namespace

TEST(SecurityPolicy, RobotThreeMayPublishOnlyItsOwnTopicsAndReadItsInNeighbours) {
  // The paper's graph: 0→1, 1→2, 2→3, 3→4, 4→1, 1→3. Robot 3 hears robots 1 and 2.
  const cotrack::Scenario s = cotrack::testing::paper_scenario(cotrack::Law::sampled);
  const sec::Grant g = sec::robot_grant(s, TopicNames("robot"), 3);
  EXPECT_EQ(g.enclave, "/cotrack/robot3");
  EXPECT_EQ(g.publish, (std::vector<std::string>{"ros_discovery_info", "rt/robot3/cmd_vel", "rt/robot3/cotrack/broadcast",
                                                 "rt/robot3/cotrack/ready", "rt/robot3/cotrack/started", "rt/tf_static"}));
  EXPECT_EQ(g.subscribe,
            (std::vector<std::string>{"ros_discovery_info", "rt/clock", "rt/cotrack/origin", "rt/robot1/cotrack/broadcast",
                                      "rt/robot2/cotrack/broadcast", "rt/robot3/odom"}));
}

TEST(SecurityPolicy, OnlyTheRobotsPinnedToTheLeaderReadItsBroadcast) {
  const cotrack::Scenario s = cotrack::testing::paper_scenario(cotrack::Law::sampled);
  const std::vector<sec::Grant> all = sec::fleet_grants(s, {});
  EXPECT_TRUE(has(find(all, "/cotrack/robot1").subscribe, "rt/leader/cotrack/broadcast"));
  EXPECT_TRUE(has(find(all, "/cotrack/robot1").subscribe, "rt/robot4/cotrack/broadcast"));
  for (const char* e : {"/cotrack/robot2", "/cotrack/robot3", "/cotrack/robot4"})
    EXPECT_FALSE(has(find(all, e).subscribe, "rt/leader/cotrack/broadcast")) << e;
  // Nobody but robot 3's node may write its cmd_vel; only the plant (and the observers) read it.
  for (const sec::Grant& g : all) {
    EXPECT_EQ(has(g.publish, "rt/robot3/cmd_vel"), g.enclave == "/cotrack/robot3") << g.enclave;
    EXPECT_EQ(has(g.publish, "rt/robot3/odom"), g.enclave == "/cotrack/plant") << g.enclave;
    EXPECT_EQ(has(g.publish, "rt/cotrack/origin"), g.enclave == "/cotrack/leader") << g.enclave;
    EXPECT_EQ(has(g.publish, "rt/clock"), g.enclave == "/cotrack/plant") << g.enclave;
    EXPECT_TRUE(has(g.publish, "ros_discovery_info")) << g.enclave;
  }
}

TEST(SecurityPolicy, TheFleetHasAnEnclavePerProcessAndObserversPublishOnlyTheGraph) {
  const cotrack::Scenario s = cotrack::testing::paper_scenario(cotrack::Law::sampled);
  const std::vector<sec::Grant> all = sec::fleet_grants(s, {"tb3_", 1});
  std::vector<std::string> names;
  for (const sec::Grant& g : all) names.push_back(g.enclave);
  EXPECT_EQ(names, (std::vector<std::string>{"/cotrack/tb3_1", "/cotrack/tb3_2", "/cotrack/tb3_3", "/cotrack/tb3_4",
                                             "/cotrack/leader", "/cotrack/plant", "/cotrack/launch", "/cotrack/recorder",
                                             "/cotrack/view", "/cotrack/monitor"}));
  for (const char* e : {"/cotrack/recorder", "/cotrack/view", "/cotrack/monitor", "/cotrack/launch"})
    EXPECT_EQ(find(all, e).publish, std::vector<std::string>{"ros_discovery_info"}) << e;
  EXPECT_TRUE(has(find(all, "/cotrack/monitor").subscribe, "rt/tb3_2/cmd_vel"));
  const sec::Grant& plant = find(all, "/cotrack/plant");
  EXPECT_EQ(plant.publish, (std::vector<std::string>{"ros_discovery_info", "rt/clock", "rt/tb3_1/odom", "rt/tb3_2/odom",
                                                     "rt/tb3_3/odom", "rt/tb3_4/odom", "rt/tf"}));
  EXPECT_TRUE(has(plant.subscribe, "rt/tb3_4/cmd_vel"));
  EXPECT_TRUE(has(plant.subscribe, "rt/tb3_4/cotrack/ready"));
  EXPECT_FALSE(has(plant.subscribe, "rt/tb3_4/cotrack/broadcast"));
  const sec::Grant& leader = find(all, "/cotrack/leader");
  EXPECT_EQ(leader.publish, (std::vector<std::string>{"ros_discovery_info", "rt/cotrack/origin",
                                                      "rt/leader/cotrack/broadcast", "rt/leader/odom", "rt/tf"}));
  EXPECT_EQ(leader.subscribe, (std::vector<std::string>{"ros_discovery_info", "rt/clock"}));
}

// A robot's own binding (robots[].ros) names its enclave and its grants: namespace tb3_0 is
// /cotrack/tb3_0, granted the cmd_vel and odometry topics it is bound to.
TEST(SecurityPolicy, ARobotsBindingNamesItsEnclaveAndTheTopicsItIsGranted) {
  cotrack::Scenario s = cotrack::testing::paper_scenario(cotrack::Law::sampled);
  s.robots[0].ros.ros_namespace = "tb3_0";
  s.robots[0].ros.cmd_vel_topic = "/base0/cmd_vel";
  const std::vector<sec::Grant> all = sec::fleet_grants(s, {"robot", 1});
  const sec::Grant& r1 = find(all, "/cotrack/tb3_0");
  EXPECT_TRUE(has(r1.publish, "rt/base0/cmd_vel"));
  EXPECT_TRUE(has(r1.publish, "rt/tb3_0/cotrack/broadcast"));
  EXPECT_TRUE(has(r1.subscribe, "rt/tb3_0/odom"));
  EXPECT_FALSE(has(r1.publish, "rt/robot1/cmd_vel"));
  EXPECT_TRUE(has(find(all, "/cotrack/robot2").subscribe, "rt/tb3_0/cotrack/broadcast"));  // 1 → 2
  EXPECT_TRUE(has(find(all, "/cotrack/plant").subscribe, "rt/base0/cmd_vel"));
}

TEST(SecurityPolicy, AHostOfSeveralRobotsHasTheUnionOfTheirGrants) {
  const cotrack::Scenario s = cotrack::testing::paper_scenario(cotrack::Law::sampled);
  const std::vector<sec::Grant> all = sec::fleet_grants(s, {"robot", 3});
  const TopicNames t("robot");
  EXPECT_EQ(sec::host_enclave(t, 1, 3), "/cotrack/robot1_to_3");
  EXPECT_EQ(sec::host_enclave(t, 4, 4), "/cotrack/robot4");
  const sec::Grant& host = find(all, "/cotrack/robot1_to_3");
  EXPECT_EQ(host, sec::union_grant("/cotrack/robot1_to_3",
                                   {sec::robot_grant(s, t, 1), sec::robot_grant(s, t, 2), sec::robot_grant(s, t, 3)}));
  EXPECT_TRUE(has(host.publish, "rt/robot2/cmd_vel"));
  EXPECT_FALSE(has(host.publish, "rt/robot4/cmd_vel"));
  EXPECT_EQ(std::count_if(all.begin(), all.end(), [](const sec::Grant& g) { return g.enclave == "/cotrack/robot4"; }), 1);
  EXPECT_THROW(sec::fleet_grants(s, {"robot", 0}), cotrack::InputError);
}

TEST(SecurityPolicy, EnclaveNamesFollowRosRules) {
  for (const char* ok : {"/", "/cotrack/robot1", "/cotrack/tb3_0", "/a"}) EXPECT_TRUE(sec::is_valid_enclave(ok)) << ok;
  for (const char* bad : {"", "cotrack/robot1", "/cotrack/", "//a", "/1robot", "/a__b", "/a-b", "/a/../b", "/a b"})
    EXPECT_FALSE(sec::is_valid_enclave(bad)) << bad;
}

TEST(SecurityPolicy, GovernanceIsSros2sEncryptedOrSignedOnly) {
  const std::string enc = sec::governance_xml(false), sign = sec::governance_xml(true);
  EXPECT_NE(enc.find("<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"), std::string::npos);
  EXPECT_NE(enc.find("<enable_join_access_control>true</enable_join_access_control>"), std::string::npos);
  EXPECT_NE(enc.find("<data_protection_kind>ENCRYPT</data_protection_kind>"), std::string::npos);
  EXPECT_NE(enc.find("<discovery_protection_kind>ENCRYPT</discovery_protection_kind>"), std::string::npos);
  EXPECT_NE(enc.find("<enable_write_access_control>true</enable_write_access_control>"), std::string::npos);
  EXPECT_NE(enc.find("<min>0</min>"), std::string::npos);
  EXPECT_NE(enc.find("<max>230</max>"), std::string::npos);
  EXPECT_EQ(sign.find("ENCRYPT"), std::string::npos);
  EXPECT_NE(sign.find("<data_protection_kind>SIGN</data_protection_kind>"), std::string::npos);
  EXPECT_NE(sign.find("<rtps_protection_kind>SIGN</rtps_protection_kind>"), std::string::npos);
}

TEST(SecurityPolicy, PermissionsReadBackAsTheGrantTheyWereWrittenFrom) {
  const cotrack::Scenario s = cotrack::testing::paper_scenario(cotrack::Law::sampled);
  for (const sec::Grant& g : sec::fleet_grants(s, {"robot", 2})) {
    const std::string xml = sec::permissions_xml(g, "2026-12-20T00:00:00", "2036-12-20T00:00:00");
    EXPECT_NE(xml.find("<grant name=\"" + g.enclave + "\">"), std::string::npos);
    EXPECT_NE(xml.find("<subject_name>CN=" + g.enclave + "</subject_name>"), std::string::npos);
    EXPECT_NE(xml.find("<not_before>2026-12-20T00:00:00</not_before>"), std::string::npos);
    EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
    EXPECT_EQ(sec::grant_of_permissions_xml(xml, "test"), g) << g.enclave;
  }
  const sec::Grant observer = sec::fleet_grants(s, {}).back();
  EXPECT_EQ(sec::permissions_xml(observer, "a", "b").find("<publish>") != std::string::npos, true);
  EXPECT_THROW(sec::grant_of_permissions_xml("<dds><permissions/></dds>", "p.xml"), cotrack::InputError);
  EXPECT_EQ(sec::xml_escape("a<b&\"c'>"), "a&lt;b&amp;&quot;c&apos;&gt;");
}

TEST(SecurityPolicy, ASecuredLaunchGivesEachProcessItsEnclave) {
  const cotrack::Scenario s = cotrack::testing::paper_scenario(cotrack::Law::sampled);
  cotrack::runtime::LaunchOptions o;
  o.nodes_per_process = 2;
  auto enclave_of = [](const cotrack::runtime::PlannedProcess& p) {
    for (std::size_t i = 0; i + 1 < p.args.size(); ++i)
      if (p.args[i] == "--enclave") return p.args[i + 1];
    return std::string();
  };
  for (const auto& p : cotrack::runtime::plan_launch(s, o, "logs").processes) EXPECT_EQ(enclave_of(p), "") << p.name;
  o.pass_enclaves = true;
  std::vector<std::string> enclaves;
  for (const auto& p : cotrack::runtime::plan_launch(s, o, "logs").processes) enclaves.push_back(enclave_of(p));
  EXPECT_EQ(enclaves, (std::vector<std::string>{"/cotrack/plant", "/cotrack/robot1_to_2", "/cotrack/robot3_to_4",
                                                "/cotrack/leader"}));
  // Each is an enclave `cotrack security init --nodes-per-process 2` makes.
  std::vector<std::string> made;
  for (const sec::Grant& g : sec::fleet_grants(s, {"robot", 2})) made.push_back(g.enclave);
  for (const std::string& e : enclaves) EXPECT_TRUE(has(made, e)) << e;
}
