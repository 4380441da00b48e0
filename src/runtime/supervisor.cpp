#include "cotrack/runtime/supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace cotrack::runtime {

namespace {

int decode(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

}  // namespace

std::size_t Supervisor::start(const std::string& name, const std::vector<std::string>& argv,
                              const std::filesystem::path& log, const Environment& env) {
  Child c{name, argv, env, log, 0, true, 0};
  c.pid = spawn(c, false);
  children_.push_back(std::move(c));
  return children_.size() - 1;
}

void Supervisor::kill(std::size_t index) {
  Child& c = children_.at(index);
  if (!c.running) return;
  ::kill(c.pid, SIGKILL);
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  c.running = false;
  c.status = decode(status);
}

void Supervisor::restart(std::size_t index, const std::vector<std::string>& extra_args) {
  Child& c = children_.at(index);
  if (c.running) return;
  Child again = c;
  again.argv.insert(again.argv.end(), extra_args.begin(), extra_args.end());
  c.pid = spawn(again, true);
  c.running = true;
  c.status = 0;
}

pid_t Supervisor::spawn(const Child& child, bool append) {
  std::vector<char*> args;
  for (const std::string& a : child.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The child's environment, built before fork (after it, only async-signal-safe calls): the
  // launch's own with child.env's variables set (replaced where the launch has them).
  std::vector<std::string> vars;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string var(*e);
    const std::string key = var.substr(0, var.find('='));
    if (std::none_of(child.env.begin(), child.env.end(), [&](const auto& kv) { return kv.first == key; }))
      vars.push_back(var);
  }
  for (const auto& [key, value] : child.env) vars.push_back(key + "=" + value);
  std::vector<char*> envp;
  for (const std::string& v : vars) envp.push_back(const_cast<char*>(v.c_str()));
  envp.push_back(nullptr);
  const std::string log_path = child.log.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot start " + child.name + ": fork failed");
  if (pid == 0) {  // only async-signal-safe calls until exec
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the launch died between fork and prctl
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
    if (fd >= 0) ::dup2(fd, 1), ::dup2(fd, 2);
    ::execve(args[0], args.data(), envp.data());
    ::_exit(127);
  }
  return pid;
}

std::optional<Supervisor::Exit> Supervisor::poll_exit() {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    Child& c = children_[i];
    if (!c.running) continue;
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.running = false;
      c.status = decode(status);
      return Exit{i, c.name, c.status};
    }
  }
  return std::nullopt;
}

void Supervisor::stop_all(std::chrono::milliseconds grace) {
  for (Child& c : children_)
    if (c.running) ::kill(c.pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  for (;;) {
    bool any = false;
    for (Child& c : children_) {
      if (!c.running) continue;
      int status = 0;
      if (::waitpid(c.pid, &status, WNOHANG) == c.pid) c.running = false, c.status = decode(status);
      else any = true;
    }
    if (!any) return;
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (Child& c : children_)
    if (c.running) {
      ::kill(c.pid, SIGKILL);
      int status = 0;
      ::waitpid(c.pid, &status, 0);
      c.running = false;
      c.status = decode(status);
    }
}

std::vector<pid_t> Supervisor::pids() const {
  std::vector<pid_t> out;
  for (const Child& c : children_) out.push_back(c.pid);
  return out;
}

}  // namespace cotrack::runtime
