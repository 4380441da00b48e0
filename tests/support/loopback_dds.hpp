#pragma once
// DDS in tests: confined to 127.0.0.1, one domain id per test, child processes by pid.
//
// LoopbackDomain points CYCLONEDDS_URI (of this process, and so of the children it starts) at
// the shipped config/cyclonedds-loopback.xml and claims a domain id that no other test on this
// machine holds: it takes an exclusive lock on /tmp/cotrack-dds-domain-<id>.lock (flock,
// released by the kernel when the test process ends, however it ends), trying ids 120..229
// from a start that depends on the test's name. So tests run by `ctest -j` — or by several
// build trees at once — never share a domain, and none uses ROS 2's usual 0..101.
//
// ChildProcess starts a program with its output in a log file; the child gets SIGTERM if the
// test dies (PR_SET_PDEATHSIG). stop() sends SIGTERM to that pid only and waits a bounded time
// (then SIGKILL); the destructor does the same for a child still running.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "support/text_files.hpp"

namespace cotrack::testing {

inline std::string loopback_uri() {
  return "file://" + (std::filesystem::path(COTRACK_SOURCE_DIR) / "config" / "cyclonedds-loopback.xml").string();
}

class LoopbackDomain {
 public:
  static constexpr std::uint32_t kFirst = 120, kCount = 110;  // ids 120..229

  LoopbackDomain() {
    ::setenv("CYCLONEDDS_URI", loopback_uri().c_str(), 1);
    ::unsetenv("ROS_DOMAIN_ID");
    std::string name = "cotrack";
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info())
      name = std::string(info->test_suite_name()) + "." + info->name();
    const std::uint32_t start = static_cast<std::uint32_t>(std::hash<std::string>{}(name) % kCount);
    for (std::uint32_t i = 0; i < kCount; ++i) {
      const std::uint32_t id = kFirst + (start + i) % kCount;
      const std::string path = "/tmp/cotrack-dds-domain-" + std::to_string(id) + ".lock";
      const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        fd_ = fd;
        id_ = id;
        return;
      }
      ::close(fd);
    }
    throw std::runtime_error("LoopbackDomain: every test domain id is taken");
  }
  ~LoopbackDomain() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  LoopbackDomain(const LoopbackDomain&) = delete;
  LoopbackDomain& operator=(const LoopbackDomain&) = delete;

  std::uint32_t id() const noexcept { return id_; }
  std::string arg() const { return std::to_string(id_); }

 private:
  int fd_ = -1;
  std::uint32_t id_ = 0;
};

class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, std::filesystem::path log) : log_(std::move(log)) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const std::string log_path = log_.string();
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {  // only async-signal-safe calls until exec
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);
      const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~ChildProcess() {
    if (running()) stop();
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const noexcept { return pid_; }
  std::string log() const { return slurp(log_); }

  /// Reaps the child if it has exited; its status then (exit code, or −signal).
  std::optional<int> poll() {
    if (status_) return status_;
    int raw = 0;
    if (::waitpid(pid_, &raw, WNOHANG) == pid_) status_ = decode(raw);
    return status_;
  }
  bool running() { return !poll(); }

  /// Waits at most `timeout` for the child to exit by itself.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!poll() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return status_;
  }

  /// SIGTERM to this pid, at most `grace` to exit, then SIGKILL. The exit status.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000)) {
    if (poll()) return *status_;
    ::kill(pid_, SIGTERM);
    if (wait_exit(grace)) return *status_;
    ::kill(pid_, SIGKILL);
    int raw = 0;
    ::waitpid(pid_, &raw, 0);
    status_ = decode(raw);
    killed_ = true;
    return *status_;
  }
  /// Whether stop() had to SIGKILL it.
  bool was_killed() const noexcept { return killed_; }

 private:
  static int decode(int raw) { return WIFEXITED(raw) ? WEXITSTATUS(raw) : -WTERMSIG(raw); }
  std::filesystem::path log_;
  pid_t pid_ = -1;
  std::optional<int> status_;
  bool killed_ = false;
};

/// Polls `done` every 5 ms for at most `timeout`; true if it became true.
inline bool wait_for(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

}  // namespace cotrack::testing
