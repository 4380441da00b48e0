// libFuzzer's entry for one target, chosen at compile time (COTRACK_FUZZ_TARGET).
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cotrack::fuzz::COTRACK_FUZZ_TARGET(data, size);
}
