// The node's report (runtime/node_report.hpp): one type written by `cotrack node`, read by
// `cotrack launch`; a quantile with no value is null and reads back as none.

#include "cotrack/runtime/node_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cotrack/error.hpp"
#include "cotrack/runtime/launch_report.hpp"

namespace cotrack::runtime {
namespace {

using Json = nlohmann::ordered_json;

NodeReport a_report() {
  NodeProcessReport p;
  p.robot = 3;
  p.clock_offset_s = -0.0025;
  p.ready_sent = 7;
  p.holds_expired = 1;
  p.realtime = true;
  p.control_threads = 2;
  p.sched_slice_s = 1e-4;
  p.pose_wrong_frame = 3;
  p.pose_without_origin = 2;
  p.events = {{NodeEvent::Kind::stale, 1.25, 2, 0}, {NodeEvent::Kind::skipped_samples, 2.5, 0, 4},
              {NodeEvent::Kind::odom_back, 3.0, 0, 0}};
  NodeStats& s = p.stats;
  s.samples = 100;
  s.gathered_all = 98;
  s.missed = 2;
  s.missed_by_neighbour = {{2, 1}, {0, 1}};  // the graph's in-edge order, not sorted
  s.received = 250;
  s.dropped = 3;
  s.refused_ahead = 5;
  s.refused_jump = 6;
  p.foreign_writers = 1;
  p.refused_foreign = 9;
  s.commands = 500;
  s.first_latch_wait_s = 0.0;
  s.latch_lag_s = {0.001, 0.003, 0.002};     // p50 0.002
  s.sample_jitter_s = {};                    // no value
  s.odom_to_command_s = {0.004, 0.002};      // p50 0.003
  s.late_arrivals = 4;                          // one under sim time: no write time
  s.late_written_s = {0.0051, 0.0043, 0.012};  // p50 0.0051, max 0.012
  return node_report_of(p, 2, 1.5);
}

TEST(NodeReport, IsBuiltFromTheProcessReportWithItsQuantilesAndCpuShare) {
  const NodeReport r = a_report();
  EXPECT_EQ(r.robot, 3);
  EXPECT_EQ(r.samples, 100u);
  ASSERT_TRUE(r.latch_lag_p50_s.has_value());
  EXPECT_DOUBLE_EQ(*r.latch_lag_p50_s, 0.002);
  EXPECT_DOUBLE_EQ(*r.odom_to_cmd_vel_p50_s, 0.003);     // halfway between the two
  EXPECT_DOUBLE_EQ(*r.odom_to_cmd_vel_p99_s, 0.00398);   // 0.002 + 0.99·0.002
  EXPECT_EQ(r.late_arrivals, 4u);
  EXPECT_EQ(r.refused_ahead, 5u);
  EXPECT_EQ(r.refused_jump, 6u);
  EXPECT_EQ(r.foreign_writers, 1u);
  EXPECT_EQ(r.refused_foreign, 9u);
  EXPECT_DOUBLE_EQ(*r.late_written_p50_s, 0.0051);
  EXPECT_DOUBLE_EQ(*r.late_written_max_s, 0.012);
  EXPECT_EQ(r.cpu_s, 0.75);                              // half of 1.5 s: two robots in the process
  EXPECT_EQ(r.robots_in_process, 2u);
  EXPECT_EQ(r.process_cpu_s, 1.5);
}

TEST(NodeReport, RoundTripsThroughItsJsonKeyForKey) {
  const Json j = to_json(a_report());
  // The file's keys, in the file's order (what summary.json's launch.nodes repeats).
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "robot", "samples", "gathered_all", "missed", "missed_by_neighbour", "received", "dropped",
                      "ignored", "refused_ahead", "refused_jump", "foreign_writers", "refused_foreign", "commands", "safe_stops", "own_pose_advanced", "sample_0_sent_ahead",
                      "first_latch_wait_s", "latch_lag_p50_s", "latch_lag_p99_s", "sample_jitter_p50_s",
                      "sample_jitter_p99_s", "odom_to_cmd_vel_p50_s", "odom_to_cmd_vel_p99_s", "late_arrivals",
                      "late_written_p50_s", "late_written_max_s", "gathers_extended", "stamp_offset_mean_s",
                      "ready_sent", "holds_expired", "realtime", "control_threads", "sched_slice_s", "pose_wrong_frame",
                      "pose_without_origin", "events", "cpu_s", "robots_in_process", "process_cpu_s"}));
  EXPECT_EQ(j["missed_by_neighbour"].dump(), R"({"2":1,"leader":1})");
  EXPECT_EQ(j["events"].dump(),
            R"([{"t_s":1.25,"kind":"stale","neighbour":2},{"t_s":2.5,"kind":"skipped-samples","count":4},)"
            R"({"t_s":3.0,"kind":"odom-back"}])");
  // The quantile of an empty sample is whatever quantile() returns for it: NaN is no value.
  const NodeReport back = node_report_from_json(Json::parse(j.dump()));
  EXPECT_EQ(to_json(back).dump(), j.dump());
  EXPECT_EQ(back.missed_by_neighbour, (std::vector<std::pair<int, std::uint64_t>>{{2, 1}, {0, 1}}));
  ASSERT_EQ(back.events.size(), 3u);
  EXPECT_EQ(back.events[1].kind, NodeEvent::Kind::skipped_samples);
  EXPECT_EQ(back.events[1].count, 4);
}

TEST(NodeReport, ANullOrNanQuantileIsNoValueNeverAnError) {
  NodeReport r = a_report();
  r.latch_lag_p99_s = std::nullopt;
  Json j = to_json(r);
  EXPECT_TRUE(j["latch_lag_p99_s"].is_null());
  // A writer that puts a NaN in: nlohmann writes it as null.
  j["sample_jitter_p99_s"] = std::numeric_limits<double>::quiet_NaN();
  const std::string text = j.dump();
  EXPECT_NE(text.find(R"("sample_jitter_p99_s":null)"), std::string::npos) << text;
  const NodeReport back = node_report_from_json(Json::parse(text));
  EXPECT_FALSE(back.latch_lag_p99_s.has_value());
  EXPECT_FALSE(back.sample_jitter_p99_s.has_value());
  EXPECT_TRUE(back.latch_lag_p50_s.has_value());
  // Absent keys are their defaults too (an older node's report).
  const NodeReport bare = node_report_from_json(Json::parse(R"({"robot": 2, "samples": 5})"));
  EXPECT_EQ(bare.robot, 2);
  EXPECT_EQ(bare.samples, 5u);
  EXPECT_FALSE(bare.odom_to_cmd_vel_p50_s.has_value());
  EXPECT_EQ(bare.control_threads, 1u);
}

TEST(NodeReport, AValueOfTheWrongTypeNamesItsKey) {
  try {
    node_report_from_json(Json::parse(R"({"robot": 2, "samples": "many"})"), "node-2.json");
    FAIL() << "accepted a string of samples";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "node-2.json");
    EXPECT_EQ(e.where().key, "samples");
  }
  EXPECT_THROW(node_report_from_json(Json::parse(R"({"events": [{"kind": "exploded", "t_s": 1}]})")), InputError);
  EXPECT_THROW(node_report_from_json(Json::parse(R"({"missed_by_neighbour": {"two": 1}})")), InputError);
  EXPECT_THROW(node_report_from_json(Json::parse("[1, 2]")), InputError);
}

TEST(NodeReport, TheLaunchTakesTheWorstNodesQuantilesLeavingOutThoseWithoutValueAndSumsTheCounts) {
  NodeReport a = a_report(), b = a_report(), c = a_report();
  a.latch_lag_p99_s = 0.004;
  b.latch_lag_p99_s = std::nullopt;  // no latch at all
  c.latch_lag_p99_s = 0.009;
  a.odom_to_cmd_vel_p50_s = b.odom_to_cmd_vel_p50_s = c.odom_to_cmd_vel_p50_s = std::nullopt;
  b.realtime = false;
  b.control_threads = 1;
  c.sched_slice_s = 0;
  const NodeTotals t = node_totals({a, b, c});
  EXPECT_EQ(t.latch_lag_p99_s, 0.009);
  EXPECT_EQ(t.odom_to_cmd_vel_p50_s, 0.0);  // none had a value
  EXPECT_EQ(t.received, 750u);
  EXPECT_EQ(t.missed_at_latch, 6u);
  EXPECT_EQ(t.samples, 300u);
  EXPECT_EQ(t.nodes_under_sched_fifo, 2);
  EXPECT_EQ(t.control_threads, 2u);
  EXPECT_EQ(t.nodes_with_sched_slice, 2);
  EXPECT_EQ(node_totals({}).control_threads, 0u);
}

TEST(LaunchReport, WritesTheLaunchObjectsKeysInOrderWithNullsForNoValue) {
  LaunchReport r;
  r.clock = "sim, lockstep";
  r.command_rate_hz = 50;
  r.duration_s = 5;
  r.ended = "duration reached";
  r.outputs = 126;
  r.reference = "cotrack run";
  r.leader = nullptr;
  r.odometry_heard = {{0, 3, 0.0, 0.08}, {1, 0, std::nullopt, std::nullopt}};
  r.faults = {{{2, 4.5, false, 2}, true}};
  r.commands = {{{8.0, {"/usr/sbin/ip", "link", "set", "eth0", "down"}, "8=ip link set eth0 down"}, 8.003, 0},
                {{30.0, {"/bin/true"}, "30=true"}, std::nullopt, -1}};
  r.nodes = {a_report()};
  const Json j = to_json(r);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"clock", "command_rate_hz", "odom_lead_s", "duration_s", "ended", "outputs",
                                            "deviation_from_simulation_m", "reference", "messages",
                                            "latencies_clock", "odom_to_cmd_vel_p50_s", "odom_to_cmd_vel_p99_s", "sample_jitter_p99_s",
                                            "latch_lag_p99_s", "rt_priority", "nodes_per_process", "layout",
                                            "nodes_under_sched_fifo", "control_threads", "sched_slice_s",
                                            "nodes_with_sched_slice", "cpu_latency_us", "leader", "plant", "odometry_heard", "faults", "commands",
                                            "nodes"}));
  EXPECT_TRUE(j["odom_lead_s"].is_null());
  EXPECT_EQ(j["odometry_heard"].dump(),
            R"([{"node":0,"messages":3,"first_t_s":0.0,"last_t_s":0.08},{"node":1,"messages":0,"first_t_s":null,"last_t_s":null}])");
  EXPECT_EQ(j["faults"].dump(), R"([{"robot":2,"t_s":4.5,"action":"kill","done":true}])");
  EXPECT_EQ(j["commands"].dump(), R"([{"t_s":8.0,"command":"ip link set eth0 down","ran_at_s":8.003,"status":0},)"
                                  R"({"t_s":30.0,"command":"true","ran_at_s":null,"status":-1}])");
  EXPECT_EQ(j["messages"].dump(), R"({"received":250,"dropped":3,"missed_at_latch":2,"samples":100,)"
                                  R"("foreign_writers":1,"refused_foreign":9,"refused_implausible":11})");
  EXPECT_EQ(j["nodes"][0].dump(), to_json(a_report()).dump());
  EXPECT_EQ(j["latencies_clock"], "sim");
}

TEST(LaunchReport, ForeignWritersAreTheNodesAndThePlantsSummed) {
  NodeReport a = a_report(), b = a_report();
  b.foreign_writers = 2, b.refused_foreign = 0, b.refused_ahead = 1, b.refused_jump = 0;
  LaunchReport r;
  r.clock = "sim (lockstep)";
  r.nodes = {a, b};
  r.plant = {{"commands", 10}, {"foreign_writers", 4}, {"refused_foreign", 7}};
  const Json j = to_json(r);
  EXPECT_EQ(j["messages"]["foreign_writers"].get<std::uint64_t>(), 1u + 2u + 4u);
  EXPECT_EQ(j["messages"]["refused_foreign"].get<std::uint64_t>(), 9u + 0u + 7u);
  EXPECT_EQ(j["messages"]["refused_implausible"].get<std::uint64_t>(), 11u + 1u);
  EXPECT_EQ(j["plant"]["commands"].get<int>(), 10);
  r.plant = nullptr;  // no plant report (--no-plant, or it was killed): the nodes' alone
  EXPECT_EQ(to_json(r)["messages"]["foreign_writers"].get<std::uint64_t>(), 3u);
  EXPECT_TRUE(to_json(r)["plant"].is_null());
}

TEST(LaunchReport, LatenciesAreLabelledWithTheirClock) {
  for (const char* sim : {"sim", "sim (lockstep)", "sim (paced)", "sim, lockstep"}) EXPECT_EQ(latencies_clock(sim), "sim");
  EXPECT_EQ(latencies_clock("system"), "system");
  LaunchReport r;
  r.clock = "system";
  EXPECT_EQ(to_json(r)["latencies_clock"], "system");
}

TEST(LaunchReport, TheMissedTotalIsTheSumOverTheNodesWrittenBesideIt) {
  NodeReport a = a_report(), b = a_report(), c = a_report();
  a.missed = 1, b.missed = 0, c.missed = 0;
  LaunchReport r;
  r.clock = "sim (lockstep)";
  r.nodes = {a, b, c};
  const Json j = to_json(r);
  std::uint64_t sum = 0;
  for (const Json& n : j["nodes"]) sum += n["missed"].get<std::uint64_t>();
  EXPECT_EQ(sum, 1u);
  EXPECT_EQ(j["messages"]["missed_at_latch"].get<std::uint64_t>(), sum);
}

}  // namespace
}  // namespace cotrack::runtime
