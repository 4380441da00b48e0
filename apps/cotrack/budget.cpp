#include "budget.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>

#include "cotrack/error.hpp"

namespace cotrack::cli {

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
void on_sigint(int) { g_interrupted = 1; }
struct sigaction g_previous {};
}  // namespace

InterruptScope::InterruptScope() {
  g_interrupted = 0;
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &g_previous);
}

InterruptScope::~InterruptScope() { ::sigaction(SIGINT, &g_previous, nullptr); }

bool InterruptScope::interrupted() { return g_interrupted != 0; }

void InterruptScope::throw_if_interrupted() {
  if (g_interrupted) throw Interrupted{};
}

}  // namespace cotrack::cli
