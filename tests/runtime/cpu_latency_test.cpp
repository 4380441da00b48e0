#include "cotrack/runtime/cpu_latency.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "cotrack/error.hpp"

namespace cotrack::runtime {
namespace {

namespace fs = std::filesystem;

// The request is the 32-bit value written to the device; a regular file stands in for it.
TEST(CpuLatency, TheRequestIsTheValueWrittenAndHeldWhileOpen) {
  const fs::path device = fs::temp_directory_path() / ("cotrack-cpu-latency-" + std::to_string(::getpid()));
  { std::ofstream(device.string()); }
  {
    const CpuLatencyRequest r(25, device.string());
    ASSERT_TRUE(r.held_us().has_value()) << r.why_not();
    EXPECT_EQ(*r.held_us(), 25);
    EXPECT_TRUE(r.why_not().empty());
  }
  std::ifstream in(device.string(), std::ios::binary);
  std::int32_t written = -1;
  in.read(reinterpret_cast<char*>(&written), sizeof written);
  EXPECT_EQ(in.gcount(), 4);
  EXPECT_EQ(written, 25);
  fs::remove(device);
}

TEST(CpuLatency, ADeviceThatCannotBeOpenedIsSaidAndNothingIsHeld) {
  const CpuLatencyRequest r(0, "/nonexistent/cpu_dma_latency");
  EXPECT_FALSE(r.held_us().has_value());
  EXPECT_NE(r.why_not().find("/nonexistent/cpu_dma_latency"), std::string::npos) << r.why_not();
  const CpuLatencyRequest none(std::nullopt, "/nonexistent/cpu_dma_latency");
  EXPECT_FALSE(none.held_us().has_value());
  EXPECT_TRUE(none.why_not().empty());  // nothing was asked
}

TEST(CpuLatency, TheOptionIsWholeMicrosecondsOrOff) {
  EXPECT_EQ(parse_cpu_latency("0"), 0);
  EXPECT_EQ(parse_cpu_latency("50"), 50);
  EXPECT_EQ(parse_cpu_latency("off"), std::nullopt);
  for (const char* bad : {"", "-1", "1.5", "10us", "2000000", "on"}) EXPECT_THROW(parse_cpu_latency(bad), InputError) << bad;
}

}  // namespace
}  // namespace cotrack::runtime
