#pragma once
// A wire message as the bytes a DDS reader receives, and back.
//
// A serialized sample (RTPS 2.5 §10, "SerializedPayload") is a 4-byte encapsulation header
// followed by the body:
//
//   bytes 0–1   the representation identifier, big-endian: 0x0000 CDR_BE, 0x0001 CDR_LE
//               (XCDR1, plain: the only ones accepted), 0x0006 CDR2_BE, 0x0007 CDR2_LE
//               (XCDR2, plain), …;
//   bytes 2–3   the options, big-endian; the low two bits are the padding bytes at the end of
//               the body (a writer pads the body to a multiple of 4);
//   4 …         the body: the fields in declaration order, each aligned to its own size
//               relative to the body's start; a string is a uint32 length counting its
//               terminating NUL, then the bytes and the NUL.
//
// Every cotrack type is @final and XCDR1, as every ROS 2 endpoint's: decode() accepts XCDR1's
// plain CDR only. (Cyclone 0.10.2's own reader also takes XCDR2 for a final type, and on one
// XCDR2 Odometry it reads past the sample: src/runtime/cdr.cpp.) Cyclone's writers send
// exactly what encode() produces (tests/runtime/wire_test.cpp checks it against the bytes a
// Cyclone reader hands over).
//
// decode() does what Cyclone 0.10's default reader does with the bytes before a take()
// returns a sample — check the header, normalize the body (bounds, string lengths and
// terminators, byte order: dds_stream_normalize_data) and read it (dds_stream_read) — then
// converts it (from_c) and applies wire::is_valid, the test every Reader applies. It
// returns the message or says why not; it never throws and never reads outside the bytes
// (tests/fuzz: the wire_message target).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "cotrack/runtime/wire.hpp"

namespace cotrack::runtime::wire {

/// Why decode() refused a sample.
enum class Refusal {
  none,
  short_header,  ///< fewer than 4 bytes, or more padding than body
  encoding,      ///< not XCDR1's plain CDR (big- or little-endian)
  too_large,     ///< above kMaxSerializedSize
  body,          ///< the normalizer refused the body: truncated, bad string, bad boolean, …
  invalid,       ///< decoded, but wire::is_valid refuses it (non-finite number, nanosec ≥ 1e9)
};
const char* refusal_name(Refusal r) noexcept;

/// Larger samples are refused before any work (Cyclone's own limit is 4 GiB − 2; no cotrack
/// message is near 1 KiB, and a string field of a peer's message is its only variable part).
inline constexpr std::size_t kMaxSerializedSize = std::size_t{1} << 20;

template <class M>
struct Decoded {
  std::optional<M> message;
  Refusal refusal = Refusal::none;
};

enum class ByteOrder { little, big };

/// The sample of `data[0, size)` (header included), or why it is refused.
template <class M>
Decoded<M> decode(const std::uint8_t* data, std::size_t size) noexcept;

/// The serialized sample of m, header included, as Cyclone's writer produces it: XCDR1 in the
/// given byte order, the body padded to a multiple of 4.
template <class M>
std::vector<std::uint8_t> encode(const M& message, ByteOrder order = ByteOrder::little);

}  // namespace cotrack::runtime::wire
