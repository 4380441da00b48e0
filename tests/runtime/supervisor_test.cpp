// The supervisor (runtime/supervisor.hpp) gives each child the environment its plan asks for,
// on top of the launch's own, and again when it restarts it.

#include "cotrack/runtime/supervisor.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace cotrack::runtime {
namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Waits (bounded: 10 s) until child `index` has exited; its status.
int wait_exit(Supervisor& sup, std::size_t index) {
  const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < limit) {
    if (const auto e = sup.poll_exit(); e && e->index == index) return e->status;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return -1;
}

TEST(Supervisor, AChildGetsItsPlannedEnvironmentOnTopOfTheLaunchsAndKeepsItOnRestart) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("cotrack-supervisor-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ::setenv("COTRACK_TEST_KEPT", "from-the-launch", 1);
  ::setenv("COTRACK_TEST_REPLACED", "old", 1);
  {
    Supervisor sup;
    const std::size_t i = sup.start(
        "env", {"/bin/sh", "-c", "echo \"$COTRACK_TEST_KEPT $COTRACK_TEST_REPLACED $COTRACK_TEST_ADDED\""},
        dir / "env.log", {{"COTRACK_TEST_REPLACED", "new"}, {"COTRACK_TEST_ADDED", "enclave"}});
    EXPECT_EQ(wait_exit(sup, i), 0);
    EXPECT_EQ(read_all(dir / "env.log"), "from-the-launch new enclave\n");
    sup.restart(i);
    EXPECT_EQ(wait_exit(sup, i), 0);
    EXPECT_EQ(read_all(dir / "env.log"), "from-the-launch new enclave\nfrom-the-launch new enclave\n");
  }
  ::unsetenv("COTRACK_TEST_KEPT");
  ::unsetenv("COTRACK_TEST_REPLACED");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cotrack::runtime
