// Bad input through the command line: `cotrack run FILE --out DIR` and `cotrack validate
// FILE` must print exactly one line on stderr naming the file, the line and the key, exit
// with status 2, and leave no output behind (the CLI stages outputs and renames on success).

#include <gtest/gtest.h>
#include <stdlib.h>  // mkdtemp
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"
#include "support/text_files.hpp"

namespace {

namespace fs = std::filesystem;

/// tests/cli/data/bad_inputs.json: the valid scenario and the bad inputs made from it, one
/// table for these tests and the Python module's (tests/python/test_api.py).
const nlohmann::json& table() {
  static const nlohmann::json t = nlohmann::json::parse(
      cotrack::testing::slurp(std::filesystem::path(COTRACK_SOURCE_DIR) / "tests/cli/data/bad_inputs.json"));
  return t;
}

std::string valid_scenario() {
  std::string text;
  for (const auto& line : table()["valid"]) text += line.get<std::string>();
  return text;
}

// A valid scenario, one key per line (the cases name its line numbers).
const std::string kValid = valid_scenario();

std::string edit(std::string text, const std::string& from, const std::string& to) {
  const std::size_t pos = text.find(from);
  if (pos == std::string::npos) {
    ADD_FAILURE() << "no '" << from << "' in the scenario";
    return text;
  }
  return text.replace(pos, from.size(), to);
}

struct BadInput {
  std::string name;      // also the file name: <name>.yaml
  std::string yaml;
  int line;
  std::string key;       // empty: the error has no key (malformed YAML)
  std::string fragment;  // part of the message
};

// Names the case in ctest's listing instead of dumping the struct's bytes.
void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

std::vector<BadInput> bad_inputs() {
  std::vector<BadInput> cases;
  for (const auto& c : table()["cases"]) {
    const std::string yaml = c.contains("edit") ? edit(kValid, c["edit"][0].get<std::string>(),
                                                       c["edit"][1].get<std::string>())
                                                : kValid + c["append"].get<std::string>();
    cases.push_back({c["name"].get<std::string>(), yaml, c["line"].get<int>(), c["key"].get<std::string>(),
                     c["fragment"].get<std::string>()});
  }
  return cases;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct Result {
  int status = -1;     // exit status, -1 if the process did not exit normally
  std::string stderr_text;
};

/// Runs the CLI with `args`, capturing stderr only (stdout goes to /dev/null).
Result run_cli(const std::vector<std::string>& args) {
  std::string command = shell_quote(COTRACK_CLI);
  for (const std::string& a : args) command += " " + shell_quote(a);
  command += " 2>&1 1>/dev/null";
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) {
    ADD_FAILURE() << "popen failed for " << command;
    return result;
  }
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.stderr_text.append(buffer, n);
  const int wait_status = pclose(pipe);
  if (wait_status != -1 && WIFEXITED(wait_status)) result.status = WEXITSTATUS(wait_status);
  return result;
}

/// stderr is exactly one line "cotrack: error: ..." containing every fragment.
::testing::AssertionResult one_error_line(const std::string& text,
                                          const std::vector<std::string>& fragments) {
  if (std::count(text.begin(), text.end(), '\n') != 1 || text.back() != '\n')
    return ::testing::AssertionFailure() << "expected exactly one line on stderr, got:\n" << text;
  if (text.rfind("cotrack: error: ", 0) != 0)
    return ::testing::AssertionFailure() << "expected 'cotrack: error: ...', got: " << text;
  for (const std::string& f : fragments)
    if (text.find(f) == std::string::npos)
      return ::testing::AssertionFailure() << "'" << f << "' is not in: " << text;
  return ::testing::AssertionSuccess();
}

using cotrack::testing::TempDir;

fs::path write_file(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path;
}

std::vector<std::string> location_fragments(const fs::path& file, const BadInput& c) {
  // format_location: "file:line: key: message"
  std::vector<std::string> f = {file.string() + ":" + std::to_string(c.line) + ":", c.fragment};
  if (!c.key.empty()) f.push_back(": " + c.key + ": ");
  return f;
}

class BadInputCli : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputCli, RunExitsTwoWithOneLineAndNoOutput) {
  const BadInput& c = GetParam();
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), c.name + ".yaml", c.yaml);
  const fs::path out = tmp.path() / "out";
  const Result r = run_cli({"run", file.string(), "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_error_line(r.stderr_text, location_fragments(file, c)));
  EXPECT_FALSE(fs::exists(out));
  // Nothing half-written either: no staging folder left beside `out`.
  EXPECT_EQ(tmp.entries(), std::vector<std::string>{c.name + ".yaml"});
}

TEST_P(BadInputCli, ValidateExitsTwoWithTheSameLine) {
  const BadInput& c = GetParam();
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), c.name + ".yaml", c.yaml);
  const Result validate = run_cli({"validate", file.string()});
  EXPECT_EQ(validate.status, 2);
  EXPECT_TRUE(one_error_line(validate.stderr_text, location_fragments(file, c)));
  const Result run = run_cli({"run", file.string(), "--out", (tmp.path() / "out").string()});
  EXPECT_EQ(validate.stderr_text, run.stderr_text);
}

INSTANTIATE_TEST_SUITE_P(Cases, BadInputCli, ::testing::ValuesIn(bad_inputs()),
                         [](const ::testing::TestParamInfo<BadInput>& info) { return info.param.name; });

TEST(BadInputCliOther, TheValidBaseRunsSoTheCasesTestOneThingEach) {
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), "valid.yaml", kValid);
  const Result r = run_cli({"validate", file.string()});
  EXPECT_EQ(r.status, 0) << r.stderr_text;
}

TEST(BadInputCliOther, BadOverrideOfAnImperfectionKey) {
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), "valid.yaml", kValid);
  const fs::path out = tmp.path() / "out";
  const Result r = run_cli({"run", file.string(), "--out", out.string(), "--set", "network.loss=1.5"});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_error_line(r.stderr_text, {"--set: network.loss: ", "probability in [0, 1], got 1.5"}));
  EXPECT_FALSE(fs::exists(out));
}

// Until the simulators model them, an imperfection that is on is refused by every command
// that simulates, never silently replaced by the ideal loop; validate accepts it.
TEST(BadInputCliOther, RunRefusesAnImperfectionUnderTheContinuousLaw) {
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), "lossy.yaml", kValid + "network:\n  loss: 0.3\n");
  const fs::path out = tmp.path() / "out";
  const Result r = run_cli({"run", file.string(), "--set", "controller.law=continuous", "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_error_line(r.stderr_text, {": controller.law: ", "no sampling instants", "network.loss"}));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(tmp.entries(), std::vector<std::string>{"lossy.yaml"});
}

TEST(RunCliNetwork, ALossyRunReportsItsTrafficInSummaryJson) {
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), "lossy.yaml", kValid + "seed: 5\nnetwork:\n  loss: 0.3\n");
  const fs::path out = tmp.path() / "out";
  const Result r = run_cli({"run", file.string(), "--out", out.string()});
  EXPECT_EQ(r.status, 0) << r.stderr_text;
  const std::string summary = cotrack::testing::slurp(out / "summary.json");
  EXPECT_NE(summary.find("\"network\""), std::string::npos);
  EXPECT_NE(summary.find("\"lost\""), std::string::npos);
  EXPECT_NE(summary.find("\"network.loss\""), std::string::npos);
}

TEST(BadInputCliOther, TheFleetEngineAndAnalyzeRefuseWhatTheyDoNotModel) {
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), "valid.yaml", kValid);
  // The sweep runs what the fleet engine cannot on the general simulator.
  const fs::path csv = tmp.path() / "noise.csv";
  const Result sweep = run_cli({"sweep", file.string(), "--param", "sensing.noise=1e-4:1e-1:3:log", "--out", csv.string()});
  EXPECT_EQ(sweep.status, 0) << sweep.stderr_text;
  EXPECT_EQ(cotrack::testing::lines_of(cotrack::testing::slurp(csv)).size(), 4u);  // header + 3 runs
  const Result fleet = run_cli({"fleet", file.string(), "--set", "clocks.phase=0.01", "--out", (tmp.path() / "f").string()});
  EXPECT_EQ(fleet.status, 2);
  EXPECT_TRUE(one_error_line(fleet.stderr_text, {": clocks: "}));
  EXPECT_FALSE(fs::exists(tmp.path() / "f"));
  const Result analyze = run_cli({"analyze", file.string(), "--set", "network.delay=0.01"});
  EXPECT_EQ(analyze.status, 2);
  EXPECT_TRUE(one_error_line(analyze.stderr_text, {": network.delay: ", "cotrack analyze does not simulate"}));
  // The seed alone changes nothing in the ideal loop, so it runs.
  EXPECT_EQ(run_cli({"run", file.string(), "--set", "seed=4", "--out", (tmp.path() / "o").string()}).status, 0);
}

TEST(BadInputCliOther, UnwritableOutputFolder) {
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), "valid.yaml", kValid);
  const std::string out = "/proc/cotrack-nope/x";  // cannot be created, even by root
  const Result r = run_cli({"run", file.string(), "--out", out});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_error_line(r.stderr_text, {"/proc/cotrack-nope"}));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(tmp.entries(), std::vector<std::string>{"valid.yaml"});
}

TEST(BadInputCliOther, UnknownSetKeyNamesTheOverride) {
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), "valid.yaml", kValid);
  const fs::path out = tmp.path() / "out";
  const Result r = run_cli({"run", file.string(), "--out", out.string(), "--set", "controller.perod=0.1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_error_line(r.stderr_text, {"--set: controller.perod: ", "did you mean 'period'"}));
  EXPECT_FALSE(fs::exists(out));
}

TEST(BadInputCliOther, MissingScenarioFile) {
  TempDir tmp;
  const fs::path file = tmp.path() / "nope.yaml";
  const Result r = run_cli({"validate", file.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_error_line(r.stderr_text, {file.string() + ": cannot open the scenario file"}));
}

}  // namespace

namespace {

// ---- differential-drive bases, bodies and arena through the command line ------------------

// kValid's leader runs at 1 + 0.1 sin t m/s, turning at 0.5 rad/s.
TEST(DriveCli, RunReportsSaturationAndBodiesInSummaryJson) {
  TempDir tmp;
  const fs::path file =
      write_file(tmp.path(), "drive.yaml",
                 kValid + "drive: {wheel_radius: 0.1, axle_length: 0.3, max_wheel_speed: 14}\n"
                          "safety: {radius: 0.3}\narena: {x: [-1, 1.5], y: [-1, 2]}\n");
  const fs::path out = tmp.path() / "out";
  const Result r = run_cli({"run", file.string(), "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.find("warning"), std::string::npos) << r.stderr_text;  // 1.4 m/s > 1.1 m/s
  const auto j = nlohmann::json::parse(cotrack::testing::slurp(out / "summary.json"));
  ASSERT_TRUE(j.contains("drive"));
  ASSERT_EQ(j["drive"]["robots"].size(), 2u);
  for (const auto& robot : j["drive"]["robots"]) {
    const double f = robot["saturated_fraction"].get<double>();
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    EXPECT_GT(robot["max_requested_wheel_speed_rad_s"].get<double>(), 0.0);
  }
  EXPECT_TRUE(j["drive"]["leader_demand"].is_null());
  // Robot 2 starts at (0, 1), robot 1 at (1, 0): √2 apart at t = 0 at most.
  ASSERT_TRUE(j.contains("bodies"));
  EXPECT_LE(j["bodies"]["min_distance_m"].get<double>(), std::sqrt(2.0) + 1e-12);
  EXPECT_EQ(j["bodies"]["safety_radius_m"].get<double>(), 0.3);
  EXPECT_TRUE(j["bodies"]["close_approaches"].contains("count"));
  EXPECT_EQ(j["bodies"]["arena"]["time_outside_s"].size(), 2u);
}

TEST(DriveCli, BodiesOfARunWithClosedForms) {
  // Both robots start on their places behind a straight leader at 1 m/s: zero error, so they
  // run straight at 1 m/s, 1 m apart. Arena x in [0, 2.5]: robot i is inside for t in [1, 3.5],
  // outside 1.5 s of 4. Safety radius 0.6: always closer than 2r = 1.2, one approach from 0 on.
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), "line.yaml",
                                   "name: line\n"
                                   "leader: {pose: [-1, 0, 0], v: 1, omega: 0}\n"
                                   "robots:\n"
                                   "  - {id: 1, pose: [-1, 0.5, 0], offset: [0, 0.5]}\n"
                                   "  - {id: 2, pose: [-1, -0.5, 0], offset: [0, -0.5]}\n"
                                   "graph: {edges: [[0, 1], [0, 2]]}\n"
                                   "controller: {law: sampled, kv: 1, komega: 0.5, period: 0.1}\n"
                                   "simulation: {t_final: 4}\n"
                                   "safety: {radius: 0.6}\n"
                                   "arena: {x: [0, 2.5], y: [-1, 1]}\n");
  const fs::path out = tmp.path() / "out";
  const Result r = run_cli({"run", file.string(), "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.stderr_text;
  const auto b = nlohmann::json::parse(cotrack::testing::slurp(out / "summary.json"))["bodies"];
  EXPECT_NEAR(b["min_distance_m"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(b["min_distance_pair"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(b["close_approaches"]["count"], 1);
  EXPECT_EQ(b["close_approaches"]["first_time_s"].get<double>(), 0.0);
  EXPECT_TRUE(b["close_approaches"]["list"][0]["to_s"].is_null());
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(b["arena"]["time_outside_s"][i].get<double>(), 1.5, 1e-12) << i;
}

TEST(DriveCli, ALeaderFasterThanTheBasesIsAWarningOfValidateAndRun) {
  TempDir tmp;
  // v_max = 0.1·5 = 0.5 m/s < the leader's 1 m/s.
  const fs::path file = write_file(tmp.path(), "slow.yaml",
                                   kValid + "drive: {wheel_radius: 0.1, axle_length: 0.3, max_wheel_speed: 5}\n");
  const Result v = run_cli({"validate", file.string()});
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.stderr_text.find("cotrack: warning: the leader asks for more than the robots' drives give: at t = 0 s"),
            std::string::npos)
      << v.stderr_text;
  const Result r = run_cli({"run", file.string(), "--out", (tmp.path() / "out").string()});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.stderr_text.find("cotrack: warning: the leader asks for more"), std::string::npos) << r.stderr_text;
  const auto j = nlohmann::json::parse(cotrack::testing::slurp(tmp.path() / "out" / "summary.json"));
  EXPECT_EQ(j["drive"]["leader_demand"]["robots"], nlohmann::json::array({1, 2}));
}

TEST(DriveCli, TheFleetEngineRefusesDriveSafetyAndArena) {
  TempDir tmp;
  const fs::path file = write_file(tmp.path(), "valid.yaml", kValid);
  for (const auto& [set, key] : std::vector<std::pair<std::string, std::string>>{
           {"drive=robotarium", ": drive: "},
           {"robots[1].drive=turtlebot3-burger", ": drive: "},
           {"safety={radius: 0.1}", ": safety: "},
           {"arena={x: [0, 1], y: [0, 1]}", ": arena: "}}) {
    const fs::path out = tmp.path() / "f";
    const Result r = run_cli({"fleet", file.string(), "--set", set, "--out", out.string()});
    EXPECT_EQ(r.status, 2) << set;
    EXPECT_TRUE(one_error_line(r.stderr_text, {key})) << set;
    EXPECT_FALSE(fs::exists(out));
  }
  // analyze judges the paper's unbounded loop: it refuses a drive too.
  const Result a = run_cli({"analyze", file.string(), "--set", "drive=robotarium"});
  EXPECT_EQ(a.status, 2);
  EXPECT_TRUE(one_error_line(a.stderr_text, {": drive: ", "cotrack analyze"}));
}

}  // namespace
