#include "budget.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>

#include "cotrack/error.hpp"

namespace cotrack::cli {

double Limits::max_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 8.0 * 1024 * 1024 * 1024;  // unknown: assume 16 GB
  return 0.5 * static_cast<double>(pages) * static_cast<double>(page);
}

std::string human_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000 && u < 6) bytes /= 1000, ++u;
  if (bytes >= 1000) return fmt::format("{:.3g} EB", bytes);
  return fmt::format("{:.3g} {}", bytes, units[u]);
}

std::string human_count(double n) {
  if (n < 1e7 && n == std::floor(n)) return fmt::format("{:.0f}", n);
  return fmt::format("{:.3g}", n);
}

void refuse_above(double amount, double limit, const std::string& what, const std::string& source,
                  const std::string& key, const std::string& change, bool force) {
  if (!(amount > limit) || force) return;
  throw InputError({source, 0, key}, what + ", above the limit of " + human_count(limit) +
                                         " (docs/reliability.md); " + change + ", or pass --force");
}

void refuse_bytes_above(double amount, double limit, const std::string& what, const std::string& source,
                        const std::string& key, const std::string& change, bool force) {
  if (!(amount > limit) || force) return;
  throw InputError({source, 0, key}, what + ", above the limit of " + human_bytes(limit) +
                                         " (docs/reliability.md); " + change + ", or pass --force");
}

double check_leader_turn(const Scenario& s, bool force) {
  const double t_final = s.simulation.t_final_s;
  double sup = 0.0;
  for (int j = 0; j <= 1000; ++j) sup = std::max(sup, std::abs(s.leader.omega0(t_final * j / 1000.0)));
  const double turn = sup * t_final;
  refuse_above(turn, Limits::max_leader_turn_rad,
               fmt::format("the leader would turn about {} rad over [0, {}] s (|omega0| up to {:.3g} rad/s), "
                           "each radian costing integration steps",
                           human_count(turn), t_final, sup),
               s.source, "leader.omega", "lower leader.omega or simulation.t_final", force);
  return turn;
}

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
