// Foreign writers on a loopback domain (runtime/foreign_writers.hpp, docs/security.md): a
// stranger — tests/runtime/ros_peer, an independent Fast-DDS-like program with no cotrack code
// and no credentials — writing on rt/robot3/cmd_vel, and a forged cotrack_msgs/Broadcast
// claiming robot 2 written from this test process, during lockstep `cotrack launch`es of the
// paper's fleet, watched by a `cotrack monitor`. Lockstep sim time makes the runs
// deterministic, so "the motion is unchanged" is a byte-for-byte equal trajectory.csv.

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/wire.hpp"
#include "support/child_process.hpp"
#include "support/loopback_dds.hpp"
#include "support/scratch_dir.hpp"
#include "support/text_files.hpp"

namespace fs = std::filesystem;
namespace rt = cotrack::runtime;
using cotrack::testing::ChildProcess;
using cotrack::testing::LoopbackDomain;
using cotrack::testing::run_child;
using cotrack::testing::slurp;

namespace {

const std::string kPaper = std::string(COTRACK_SOURCE_DIR) + "/scenarios/paper.yaml";

/// A fresh folder for the test, removed afterwards.
using Scratch = cotrack::testing::ScratchDir;

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in, nullptr, false);
}

/// A lockstep launch of the paper's fleet (4 s of sim time at most real time: deterministic, and long
/// enough in wall time for a 1 s grace; runtime/foreign_writers.hpp) into `out`, with its MCAP
/// recorder, watched by a `cotrack monitor` started first (its report in out/monitor.json, its
/// events in out/events.jsonl). Returns the launch's summary.json.
nlohmann::json watched_launch(const fs::path& out, const LoopbackDomain& domain, const std::vector<std::string>& sets) {
  fs::create_directories(out);
  ChildProcess monitor({COTRACK_CLI, "monitor", kPaper, "--domain", domain.arg(), "--sim-time", "--duration", "3.5",
                        "--wait", "120", "--events", (out / "events.jsonl").string(), "--report",
                        (out / "monitor.json").string()},
                       out / "monitor.log");
  std::vector<std::string> argv{"/usr/bin/nice", "-n", "19", COTRACK_CLI, "launch", kPaper, "--out", (out / "run").string(),
                                "--domain", domain.arg(), "--sim-time", "--duration", "4", "--rate", "25",
                                "--real-time-factor", "1", "--mcap", (out / "fleet.mcap").string()};
  for (const std::string& s : sets) argv.insert(argv.end(), {"--set", s});
  const auto r = run_child(argv, {.timeout_s = 180});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  // The monitor ends at --duration, or 5 s after the fleet went quiet (bounded: 30 s).
  EXPECT_TRUE(monitor.wait_exit(std::chrono::seconds(30)).has_value()) << monitor.log();
  return read_json(out / "run" / "summary.json");
}

std::uint64_t foreign_alarms(const fs::path& out) {
  const nlohmann::json m = read_json(out / "monitor.json");
  EXPECT_FALSE(m.is_discarded()) << slurp(out / "monitor.log");
  if (m.is_discarded()) return 0;
  return m["alarms"]["foreign"]["violations"].get<std::uint64_t>();
}

/// Writes forged broadcasts "from robot 2" on its topic every 10 ms while alive: a sample index
/// a million ahead, robot 2's initial pose.
class Forger {
 public:
  explicit Forger(const LoopbackDomain& domain)
      : participant_(domain.id()),
        writer_(participant_, "rt/robot2/cotrack/broadcast", rt::QosProfile::broadcast()),
        thread_([this] {
          while (!stop_) {
            rt::wire::Broadcast b;
            b.robot_id = 2;
            b.k = 1000000;
            b.header.stamp = rt::time_from_nanoseconds(rt::system_now_ns());
            writer_.write(b);
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
          }
        }) {}
  ~Forger() {
    stop_ = true;
    thread_.join();
  }

 private:
  rt::Participant participant_;
  rt::Writer<rt::wire::Broadcast> writer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace

TEST(ForeignWritersOnLoopback, AStrangerOnCmdVelIsReportedAndWithAcceptForeignFalseChangesNothing) {
  LoopbackDomain domain;
  Scratch d;
  // A clean launch: its own processes (leader, plant, nodes, the launch's recorders) and the
  // monitor are no foreign writers.
  const nlohmann::json clean = watched_launch(d.path() / "clean", domain, {});
  ASSERT_FALSE(clean.is_discarded());
  EXPECT_EQ(clean["launch"]["messages"]["foreign_writers"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(clean["launch"]["messages"]["refused_implausible"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(clean["launch"]["plant"]["foreign_writers"].get<std::uint64_t>(), 0u);
  ASSERT_EQ(clean["launch"]["nodes"].size(), 4u);
  for (const auto& n : clean["launch"]["nodes"]) EXPECT_EQ(n["foreign_writers"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(foreign_alarms(d.path() / "clean"), 0u);

  // The attack of issue 22 (v = 0, ω = 3 on rt/robot3/cmd_vel every 10 ms) for the whole run,
  // under runtime.accept_foreign: false.
  nlohmann::json strict;
  {
    ChildProcess stranger({COTRACK_ROS_PEER_NOTYPEINFO, "pub", domain.arg(), "rt/robot3/cmd_vel", "0", "3", "600"},
                          d.path() / "stranger.log");
    strict = watched_launch(d.path() / "strict", domain, {"runtime.accept_foreign=false"});
    stranger.stop();
  }
  ASSERT_FALSE(strict.is_discarded());
  const nlohmann::json& plant = strict["launch"]["plant"];
  EXPECT_EQ(plant["foreign_writers"].get<std::uint64_t>(), 1u);
  EXPECT_GT(plant["refused_foreign"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(strict["launch"]["messages"]["foreign_writers"].get<std::uint64_t>(), 1u);
  const std::string plant_log = slurp(d.path() / "strict" / "run" / "logs" / "plant.log");
  EXPECT_NE(plant_log.find("foreign writer on rt/robot3/cmd_vel"), std::string::npos) << plant_log;
  // The monitor raised the alarm, naming the topic.
  EXPECT_EQ(foreign_alarms(d.path() / "strict"), 1u);
  EXPECT_NE(slurp(d.path() / "strict" / "events.jsonl").find("rt/robot3/cmd_vel"), std::string::npos);
  // Robot 3 moved exactly as in the clean run.
  EXPECT_EQ(slurp(d.path() / "clean" / "run" / "trajectory.csv"), slurp(d.path() / "strict" / "run" / "trajectory.csv"));
}

TEST(ForeignWritersOnLoopback, ByDefaultTheyAreReportedButActedOnAndAForgedBroadcastIsReportedByItsReceivers) {
  LoopbackDomain domain;
  Scratch d;
  const nlohmann::json clean = watched_launch(d.path() / "clean", domain, {});
  ASSERT_FALSE(clean.is_discarded());
  nlohmann::json attacked;
  {
    ChildProcess stranger({COTRACK_ROS_PEER_NOTYPEINFO, "pub", domain.arg(), "rt/robot3/cmd_vel", "0", "3", "600"},
                          d.path() / "stranger.log");
    const Forger forger(domain);
    attacked = watched_launch(d.path() / "attacked", domain, {});
    stranger.stop();
  }
  ASSERT_FALSE(attacked.is_discarded());
  // The stranger's commands were applied (the default keeps today's behaviour): the fleet moved
  // differently, and the plant said who did it.
  EXPECT_NE(slurp(d.path() / "clean" / "run" / "trajectory.csv"), slurp(d.path() / "attacked" / "run" / "trajectory.csv"));
  EXPECT_EQ(attacked["launch"]["plant"]["foreign_writers"].get<std::uint64_t>(), 1u);
  EXPECT_EQ(attacked["launch"]["plant"]["refused_foreign"].get<std::uint64_t>(), 0u);
  // Robot 2's broadcast is heard by robot 3 only (the paper's edges 2 → 3): robot 3 reports
  // the forger, and refused its broadcasts a million samples ahead; robots 1, 2 and 4 do not.
  for (const auto& n : attacked["launch"]["nodes"]) {
    const int robot = n["robot"].get<int>();
    SCOPED_TRACE(robot);
    EXPECT_EQ(n["foreign_writers"].get<std::uint64_t>(), robot == 3 ? 1u : 0u);
    if (robot == 3) EXPECT_GT(n["refused_ahead"].get<std::uint64_t>(), 0u);
    else EXPECT_EQ(n["refused_ahead"].get<std::uint64_t>(), 0u);
  }
  EXPECT_EQ(attacked["launch"]["messages"]["foreign_writers"].get<std::uint64_t>(), 2u);  // node 3's + the plant's
  // The automatic layout may host robot 3 with another robot: its process's log says it.
  std::string node_logs;
  for (const auto& e : fs::directory_iterator(d.path() / "attacked" / "run" / "logs"))
    if (e.path().filename().string().rfind("node-", 0) == 0 && e.path().extension() == ".log") node_logs += slurp(e.path());
  EXPECT_NE(node_logs.find("foreign writer on rt/robot2/cotrack/broadcast"), std::string::npos) << node_logs;
  // The monitor watches both topics: two alarms.
  EXPECT_EQ(foreign_alarms(d.path() / "attacked"), 2u);
}
