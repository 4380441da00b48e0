// `cotrack sweep` end to end: a sweep killed halfway and resumed, shards, bad input.

#include "support/text_files.hpp"
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace {

namespace fs = std::filesystem;

using cotrack::testing::lines_of;
using cotrack::testing::slurp;

/// Runs the CLI with `args` (no shell), returns the exit status; stderr to `err` if given.
pid_t spawn(const std::vector<std::string>& args, const std::string& err = "/dev/null") {
  std::fflush(stdout);  // the child must not inherit unflushed output
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(COTRACK_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (std::FILE* f = std::freopen(err.c_str(), "w", stderr); !f) _exit(127);
    if (std::FILE* f = std::freopen("/dev/null", "w", stdout); !f) _exit(127);
    execv(COTRACK_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run_cli(const std::vector<std::string>& args, const std::string& err = "/dev/null") {
  return wait_for(spawn(args, err));
}

class SweepCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cotrack_sweep_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& n) const { return (dir_ / n).string(); }
  std::vector<std::string> study(const std::string& out) const {
    return {"sweep", "--runs", "200", "--seed", "5", "--initial", "random:1.5", "--graph", "random:2",
            "--set", "simulation.t_final=20", "--threads", "2", "--out", out};
  }
  fs::path dir_;
};

TEST_F(SweepCli, AKilledSweepResumedEqualsAnUninterruptedOne) {
  ASSERT_EQ(run_cli(study(file("whole.csv"))), 0);
  const std::string whole = slurp(file("whole.csv"));
  ASSERT_EQ(lines_of(whole).size(), 201u);

  // Start the same sweep and kill it (SIGKILL, no clean-up) once some rows are on disk.
  const pid_t pid = spawn(study(file("killed.csv")));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (lines_of(slurp(file("killed.csv"))).size() > 20) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  kill(pid, SIGKILL);
  wait_for(pid);
  const std::string before = slurp(file("killed.csv"));
  std::printf("killed after %zu bytes of %zu\n", before.size(), whole.size());
  EXPECT_EQ(whole.compare(0, before.size(), before), 0) << "an interrupted file is a prefix";

  std::vector<std::string> resume = study(file("killed.csv"));
  resume.push_back("--resume");
  ASSERT_EQ(run_cli(resume), 0);
  EXPECT_EQ(slurp(file("killed.csv")), whole);
}

TEST_F(SweepCli, ShardsConcatenatedAndOrderedByRunEqualTheWhole) {
  ASSERT_EQ(run_cli(study(file("whole.csv"))), 0);
  std::vector<std::string> rows;
  for (const char* shard : {"0/2", "1/2"}) {
    std::vector<std::string> a = study(file(std::string("part") + shard[0] + ".csv"));
    a.insert(a.end(), {"--shard", shard});
    ASSERT_EQ(run_cli(a), 0);
    const auto part = lines_of(slurp(file(std::string("part") + shard[0] + ".csv")));
    EXPECT_EQ(part.size(), 101u);
    rows.insert(rows.end(), part.begin() + 1, part.end());
  }
  std::stable_sort(rows.begin(), rows.end(), [](const std::string& a, const std::string& b) {
    return std::stoul(a) < std::stoul(b);
  });
  auto whole = lines_of(slurp(file("whole.csv")));
  whole.erase(whole.begin());
  EXPECT_EQ(rows, whole);
}

TEST_F(SweepCli, BadInputExitsTwoWithOneLineNamingTheKey) {
  const std::string err = file("err.txt");
  for (const auto& [option, value] : std::vector<std::pair<std::string, std::string>>{
           {"--param", "controller.kv=1:2"}, {"--param", "controller.bogus=1:2:3"},
           {"--graph", "tree"}, {"--initial", "disc:1"}, {"--shard", "3/2"}}) {
    EXPECT_EQ(run_cli({"sweep", "--runs", "2", "--out", file("x.csv"), option, value}, err), 2) << option << value;
    const std::string msg = slurp(err);
    EXPECT_EQ(msg.rfind("cotrack: error: ", 0), 0u) << msg;
    EXPECT_NE(msg.find(option == "--param" ? "--param" : option), std::string::npos) << msg;
    EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  }
}

}  // namespace

namespace {

std::vector<std::string> final_errors(const std::string& csv) {
  std::vector<std::string> out;
  const std::vector<std::string> lines = lines_of(slurp(csv));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> cells;
    std::stringstream row(lines[i]);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    out.push_back(cells.at(cells.size() - 5));  // final_error,settling_time,decay_rate,diverged,threshold
  }
  return out;
}

TEST_F(SweepCli, EveryRunOfAGridPointDrawsItsOwnClocksAndItsOwnLosses) {
  const std::string clocks = file("clocks.csv"), loss = file("loss.csv"), ints = file("ints.csv");
  ASSERT_EQ(run_cli({"sweep", "--runs", "3", "--seed", "1", "--set", "simulation.t_final=2", "--set",
                     "clocks.phase={uniform: [0, 0.04]}", "--out", clocks}),
            0);
  ASSERT_EQ(run_cli({"sweep", "--runs", "3", "--seed", "1", "--set", "simulation.t_final=2", "--set",
                     "network.loss=0.3", "--out", loss}),
            0);
  for (const std::string& csv : {clocks, loss}) {
    const std::vector<std::string> e = final_errors(csv);
    ASSERT_EQ(e.size(), 3u) << csv;
    EXPECT_NE(e[0], e[1]) << csv;
    EXPECT_NE(e[1], e[2]) << csv;
  }
  // A grid of whole numbers stays whole (an integer key such as the seed can be swept).
  ASSERT_EQ(run_cli({"sweep", "--runs", "1", "--param", "seed=1:50:50", "--set", "simulation.t_final=0.2", "--out", ints}), 0);
  EXPECT_EQ(lines_of(slurp(ints)).size(), 51u);
}

}  // namespace
