#pragma once
// A PM QoS request for CPU wake-up latency, held while a real-time fleet runs.
//
// An idle CPU sleeps in an idle state; waking it for a timer or a packet takes that state's
// exit latency. In a virtual machine the deepest state is a halt that hands the virtual CPU
// back to the host, and waking it waits for the host to schedule it again: measured on the
// 2-vCPU test machine (docs/runtime.md, "A machine that sleeps"), the fleet's sampling jitter
// p99 was 3–5 ms with halts allowed and 0.3–0.6 ms with them forbidden. Linux's PM QoS
// interface /dev/cpu_dma_latency takes a request "no idle state with an exit latency above
// N µs" from any process that opens it and writes N (a 32-bit integer); the request holds
// while the file stays open and ends when it is closed, however the process ends. N = 0
// leaves only polling idle: the CPUs spin when idle, which costs power (and host CPU in a VM)
// and buys wake-ups without an idle exit. cyclictest holds the same request by default.
//
// Needs write access to the device (root, or a udev rule); without it the request is not
// held and why_not() says so — the run goes on, with the machine's own idle states.

#include <optional>
#include <string>

namespace cotrack::runtime {

class CpuLatencyRequest {
 public:
  /// Asks for wake-ups within `max_us` µs (≥ 0); nullopt asks nothing.
  explicit CpuLatencyRequest(std::optional<int> max_us, const std::string& device = "/dev/cpu_dma_latency");
  ~CpuLatencyRequest();
  CpuLatencyRequest(const CpuLatencyRequest&) = delete;
  CpuLatencyRequest& operator=(const CpuLatencyRequest&) = delete;

  /// The latency held, in µs, or nullopt if none is (not asked, or refused).
  std::optional<int> held_us() const noexcept { return held_ ? asked_ : std::nullopt; }
  /// Why a request that was asked is not held ("" when it is, or none was asked).
  const std::string& why_not() const noexcept { return why_not_; }

 private:
  std::optional<int> asked_;
  bool held_ = false;
  int fd_ = -1;
  std::string why_not_;
};

/// "off" → nullopt; a whole number of µs in 0..10⁶ → it; anything else: InputError naming
/// `option`.
std::optional<int> parse_cpu_latency(const std::string& text, const std::string& option = "--cpu-latency");

}  // namespace cotrack::runtime
