#pragma once
// Running the cotrack binary from tests with every wait bounded: a wall-clock deadline
// (the child is killed when it passes), optional resource limits set in the child before
// exec (RLIMIT_AS for memory, RLIMIT_FSIZE for a "full disk"), stdout and stderr captured
// apart, and the elapsed time measured.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

namespace cotrack::testing {

/// Whether this build runs under AddressSanitizer (time and memory bounds are scaled or
/// skipped: it slows code about tenfold and reserves memory of its own).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

struct ChildLimits {
  double timeout_s = 10.0;             ///< killed (SIGKILL) after this long
  long long address_space_bytes = 0;   ///< RLIMIT_AS if > 0
  long long file_size_bytes = -1;      ///< RLIMIT_FSIZE if >= 0
  int send_sigint_after_ms = -1;       ///< SIGINT to the child after this long, if >= 0
};

struct ChildResult {
  int status = -1;        ///< exit status, -1 if it did not exit normally
  int signal = 0;         ///< the signal that ended it, 0 if none
  bool timed_out = false;
  double elapsed_s = 0;
  long max_rss_kb = 0;    ///< the child's peak resident memory
  std::string out, err;
};

inline ChildResult run_child(const std::vector<std::string>& args, const ChildLimits& limits = {}) {
  ChildResult r;
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0) return r;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::dup2(err_pipe[1], STDERR_FILENO);
    ::close(out_pipe[0]), ::close(out_pipe[1]), ::close(err_pipe[0]), ::close(err_pipe[1]);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, STDIN_FILENO);
    if (limits.address_space_bytes > 0) {
      const rlimit l{static_cast<rlim_t>(limits.address_space_bytes),
                     static_cast<rlim_t>(limits.address_space_bytes)};
      ::setrlimit(RLIMIT_AS, &l);
    }
    if (limits.file_size_bytes >= 0) {
      const rlimit l{static_cast<rlim_t>(limits.file_size_bytes), static_cast<rlim_t>(limits.file_size_bytes)};
      ::setrlimit(RLIMIT_FSIZE, &l);
    }
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]), ::close(err_pipe[1]);
  if (pid < 0) return r;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  bool interrupted = false;
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  while (open_fds > 0) {
    if (!interrupted && limits.send_sigint_after_ms >= 0 && elapsed() * 1000 >= limits.send_sigint_after_ms) {
      ::kill(pid, SIGINT);
      interrupted = true;
    }
    if (elapsed() > limits.timeout_s) {
      ::kill(pid, SIGKILL);
      r.timed_out = true;
      break;
    }
    if (::poll(fds, 2, 20) < 0) continue;
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buffer[4096];
      const ssize_t n = ::read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[k]->append(buffer, static_cast<std::size_t>(n));
      } else {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open_fds;
      }
    }
  }
  for (const pollfd& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int raw = 0;
  rusage usage{};
  ::wait4(pid, &raw, 0, &usage);
  r.max_rss_kb = usage.ru_maxrss;
  r.elapsed_s = elapsed();
  if (WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
  if (WIFSIGNALED(raw)) r.signal = WTERMSIG(raw);
  return r;
}

#ifdef COTRACK_CLI
/// The cotrack executable under test (COTRACK_CLI) with `args`, killed after `timeout_s`.
inline ChildResult run_cotrack(std::vector<std::string> args, double timeout_s = 60) {
  args.insert(args.begin(), COTRACK_CLI);
  ChildLimits limits;
  limits.timeout_s = timeout_s;
  return run_child(args, limits);
}
/// The same with every limit given.
inline ChildResult run_cotrack(std::vector<std::string> args, const ChildLimits& limits) {
  args.insert(args.begin(), COTRACK_CLI);
  return run_child(args, limits);
}
#endif

}  // namespace cotrack::testing
