#include "cotrack/runtime/clock.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>

#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/stop.hpp"

namespace cotrack::runtime {
namespace {

/// Longest single block inside a bounded wait, so that a stop request is seen promptly.
constexpr std::chrono::milliseconds kSlice{50};

/// Sleeps until the system clock reads `target_ns` (absolute, CLOCK_REALTIME), returning early
/// on a signal that asked to stop.
void sleep_until_system(std::int64_t target_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(target_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(target_ns % 1'000'000'000);
  while (!stop_requested()) {
    const int rc = ::clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &ts, nullptr);
    if (rc != EINTR) return;
  }
}

}  // namespace

const char* clock_source_name(ClockSource s) noexcept { return s == ClockSource::sim ? "sim" : "system"; }

OriginAnnouncer::OriginAnnouncer(const Participant& participant, const TimeOrigin& origin)
    : origin_(origin), writer_(participant, TopicNames::origin(), QosProfile::origin()) {
  writer_.write(wire::Origin{time_from_nanoseconds(origin.ns),
                             origin.source == ClockSource::sim ? wire::Origin::kSim : wire::Origin::kSystem});
}

OriginListener::OriginListener(const Participant& participant)
    : reader_(participant, TopicNames::origin(), QosProfile::origin()) {}

std::optional<TimeOrigin> OriginListener::poll() {
  // take() has refused any clock but SYSTEM and SIM (wire::is_valid).
  for (const Received<wire::Origin>& r : reader_.take())
    origin_ = TimeOrigin{nanoseconds_of(r.message.stamp),
                         r.message.clock == wire::Origin::kSim ? ClockSource::sim : ClockSource::system};
  return origin_;
}

std::optional<TimeOrigin> OriginListener::wait(std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!poll() && !stop_requested()) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) break;
    reader_.wait(std::min<std::chrono::nanoseconds>(left, kSlice));
  }
  return origin_;
}

FleetClock::FleetClock(const Participant& participant, ClockSource source) : source_(source) {
  if (source == ClockSource::sim)
    clock_ = std::make_unique<Reader<wire::Clock>>(participant, TopicNames::clock(), QosProfile::clock_subscribe());
}

void FleetClock::drain() {
  for (const Received<wire::Clock>& r : clock_->take()) {
    const std::int64_t t = nanoseconds_of(r.message.clock);
    if (!latest_ || t > *latest_) latest_ = t;  // a clock never runs backwards here
  }
}

std::optional<std::int64_t> FleetClock::now_ns() {
  if (source_ == ClockSource::system) return system_now_ns();
  drain();
  return latest_;
}

std::optional<std::int64_t> FleetClock::wait_until(std::int64_t target_ns, std::chrono::nanoseconds max_wait) {
  if (source_ == ClockSource::system) {
    const std::int64_t limit = system_now_ns() + max_wait.count();
    sleep_until_system(std::min(target_ns, limit));
    return system_now_ns();
  }
  const auto deadline = std::chrono::steady_clock::now() + max_wait;
  drain();
  while ((!latest_ || *latest_ < target_ns) && !stop_requested()) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) break;
    if (clock_->wait(std::min<std::chrono::nanoseconds>(left, kSlice))) drain();
  }
  return latest_;
}

std::uint64_t FleetClock::clock_messages() const noexcept { return clock_ ? clock_->accepted() : 0; }
std::uint64_t FleetClock::clock_rejected() const noexcept { return clock_ ? clock_->rejected() : 0; }

}  // namespace cotrack::runtime
