#pragma once
// The processes `cotrack launch` starts, and the promise that none outlives it.
//
// Each child is forked with PR_SET_PDEATHSIG = SIGTERM (the kernel stops it if the launch dies,
// however it dies) and its output goes to a log file. stop_all() sends SIGTERM to each child
// by its pid — never by name —, waits a bounded time, then SIGKILLs the ones left, and reaps
// every one.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cotrack::runtime {

class Supervisor {
 public:
  Supervisor() = default;
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;
  ~Supervisor() { stop_all(); }

  /// Variables set in a child's environment on top of the launch's own.
  using Environment = std::vector<std::pair<std::string, std::string>>;

  /// Starts `argv` (argv[0] a path) with output to `log` and `env` added to its environment;
  /// returns its index.
  std::size_t start(const std::string& name, const std::vector<std::string>& argv, const std::filesystem::path& log,
                    const Environment& env = {});
  /// A child that has exited since the last call (reaped), with its exit status, if any.
  struct Exit {
    std::size_t index;
    std::string name;
    int status;  ///< exit code, or 128 + signal
  };
  std::optional<Exit> poll_exit();
  /// SIGTERM to every running child, at most `grace` to exit, then SIGKILL; reaps them all.
  void stop_all(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  /// A planned fault: SIGKILL to child `index` by its pid, reaped at once (poll_exit() will
  /// not report it as a failure).
  void kill(std::size_t index);
  /// Starts a stopped child again with its argv and `extra_args` after it (what the child's
  /// first run left for the next, e.g. a node's odometry origin), its output appended to its log.
  void restart(std::size_t index, const std::vector<std::string>& extra_args = {});
  std::vector<pid_t> pids() const;
  bool running(std::size_t index) const { return children_[index].running; }
  const std::string& name(std::size_t index) const { return children_[index].name; }
  std::size_t size() const noexcept { return children_.size(); }

 private:
  struct Child {
    std::string name;
    std::vector<std::string> argv;
    Environment env;
    std::filesystem::path log;
    pid_t pid;
    bool running;
    int status;
  };
  pid_t spawn(const Child& child, bool append);
  std::vector<Child> children_;
};

}  // namespace cotrack::runtime
