#pragma once
// One batch of a reader's samples as their serialized bytes (private to the runtime): what
// Reader<M>::take (dds.cpp) and the ros_discovery_info reader (foreign_writers.cpp) decode
// themselves instead of trusting Cyclone's deserializer (runtime/cdr.hpp says why).

#include <dds/dds.h>

#include <cstddef>
#include <functional>

namespace cotrack::runtime::detail {

/// Takes at most one batch (32 samples) from `reader` and hands each valid one's bytes (its
/// XCDR encapsulation header first) and sample info to `each`, oldest first. Returns how many
/// samples it took — a full batch means more may wait — or Cyclone's error code (< 0).
dds_return_t take_serialized_batch(
    dds_entity_t reader, const std::function<void(const unsigned char* data, std::size_t size, const dds_sample_info_t& info)>& each);

inline constexpr dds_return_t kSerializedBatch = 32;

}  // namespace cotrack::runtime::detail
