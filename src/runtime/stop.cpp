#include "cotrack/runtime/stop.hpp"

#include <signal.h>

#include <atomic>

namespace cotrack::runtime {
namespace {
std::atomic<int> g_stop{0};  // 0: running; −1: request_stop(); else the signal
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) { g_stop.store(sig); }
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = &on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a sleep returns EINTR and the loop looks at the flag
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() noexcept { return g_stop.load() != 0; }
int stop_signal() noexcept {
  const int s = g_stop.load();
  return s > 0 ? s : 0;
}
void request_stop() noexcept { g_stop.store(-1); }
void clear_stop() noexcept { g_stop.store(0); }

}  // namespace cotrack::runtime
