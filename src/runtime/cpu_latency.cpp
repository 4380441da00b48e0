#include "cotrack/runtime/cpu_latency.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "cotrack/error.hpp"

namespace cotrack::runtime {

CpuLatencyRequest::CpuLatencyRequest(std::optional<int> max_us, const std::string& device) : asked_(max_us) {
  if (!max_us) return;
  fd_ = ::open(device.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) {
    why_not_ = device + ": " + std::strerror(errno);
    return;
  }
  // The device takes a binary 32-bit value (it also reads hex text; binary is unambiguous).
  const std::int32_t value = *max_us;
  if (::write(fd_, &value, sizeof value) != static_cast<ssize_t>(sizeof value)) {
    why_not_ = device + ": " + std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    return;
  }
  held_ = true;
}

CpuLatencyRequest::~CpuLatencyRequest() {
  if (fd_ >= 0) ::close(fd_);  // ends the request
}

std::optional<int> parse_cpu_latency(const std::string& text, const std::string& option) {
  if (text == "off") return std::nullopt;
  std::size_t used = 0;
  long value = -1;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || value < 0 || value > 1000000)
    throw InputError({option, 0, ""}, "expected a wake-up latency in whole µs (0..1000000) or 'off', got '" + text + "'");
  return static_cast<int>(value);
}

}  // namespace cotrack::runtime
