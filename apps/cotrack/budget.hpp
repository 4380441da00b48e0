#pragma once
// What a request would cost and the limits above which the command line refuses it (exit 2)
// unless --force (cotrack/use/requests.hpp), and Ctrl-C.

#include <cstdint>
#include <string>

#include "cotrack/sim/scenario.hpp"
#include "cotrack/use/requests.hpp"

namespace cotrack::cli {

// The limits, the refusals and the estimates live in the library (cotrack/use/requests.hpp),
// so that the Python module refuses what the command line refuses, with the same message.
using Limits = cotrack::RequestLimits;
using cotrack::check_leader_turn;
using cotrack::human_bytes;
using cotrack::human_count;
using cotrack::refuse_above;
using cotrack::refuse_bytes_above;

/// Installs a SIGINT handler for its lifetime; interrupted() is then true after Ctrl-C,
/// and throw_if_interrupted() throws Interrupted, whose unwinding removes staged output.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  static bool interrupted();
  static void throw_if_interrupted();
};

/// Thrown by InterruptScope::throw_if_interrupted(); main() exits 130 (128 + SIGINT).
struct Interrupted {};

}  // namespace cotrack::cli
