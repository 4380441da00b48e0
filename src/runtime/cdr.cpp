#include "cotrack/runtime/cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "type_support.hpp"

namespace cotrack::runtime::wire {
namespace {

// Representation identifiers (RTPS 2.5 Table 10.3), as the two bytes read big-endian: XCDR1's
// plain CDR only (see decode).
constexpr std::uint16_t kCdrBe = 0x0000, kCdrLe = 0x0001;
constexpr std::uint16_t kPaddingMask = 0x0003;
constexpr bool kHostLittle = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

template <class M>
const std::uint32_t* ops() noexcept {
  return detail::TypeSupport<M>::descriptor()->m_ops;
}

/// The C sample dds_stream_read filled; its strings are Cyclone's to free.
template <class M>
class CSample {
 public:
  CSample() noexcept { std::memset(&c_, 0, sizeof c_); }
  ~CSample() { dds_stream_free_sample(&c_, ops<M>()); }
  CSample(const CSample&) = delete;
  CSample& operator=(const CSample&) = delete;
  typename detail::TypeSupport<M>::C& get() noexcept { return c_; }

 private:
  typename detail::TypeSupport<M>::C c_;
};

}  // namespace

const char* refusal_name(Refusal r) noexcept {
  switch (r) {
    case Refusal::none: return "none";
    case Refusal::short_header: return "short-header";
    case Refusal::encoding: return "encoding";
    case Refusal::too_large: return "too-large";
    case Refusal::body: return "body";
    case Refusal::invalid: return "invalid";
  }
  return "?";
}

template <class M>
Decoded<M> decode(const std::uint8_t* data, std::size_t size) noexcept {
  if (size < 4) return {std::nullopt, Refusal::short_header};
  if (size > kMaxSerializedSize) return {std::nullopt, Refusal::too_large};
  const auto id = static_cast<std::uint16_t>(data[0] << 8 | data[1]);
  const auto options = static_cast<std::uint16_t>(data[2] << 8 | data[3]);
  // XCDR1 only: every cotrack type is XCDR1 and so is every ROS 2 endpoint. XCDR2 (0x0006,
  // 0x0007) is refused although Cyclone 0.10.2's reader takes it for a final type: on an
  // XCDR2 Odometry its normalizer passed a body that dds_stream_read then overran by the 288
  // bytes of a covariance array (found by the wire_message fuzz target;
  // tests/fuzz/corpus/wire_message/crash-xcdr2-odometry-overread).
  constexpr std::uint32_t xcdr_version = 1;
  bool little = false;
  switch (id) {
    case kCdrBe: little = false; break;
    case kCdrLe: little = true; break;
    default: return {std::nullopt, Refusal::encoding};
  }
  const std::size_t padding = options & kPaddingMask;
  if (size - 4 < padding) return {std::nullopt, Refusal::short_header};
  const auto body_size = static_cast<std::uint32_t>(size - 4 - padding);
  // The normalizer swaps the byte order in place and reads 8-byte fields at their offsets:
  // an aligned, writable copy, as Cyclone's serdata holds.
  std::vector<std::uint64_t> body((body_size + 7) / 8 + 1, 0);
  std::memcpy(body.data(), data + 4, body_size);
  char* bytes = reinterpret_cast<char*>(body.data());
  std::uint32_t end = 0;
  if (!dds_stream_normalize_data(bytes, &end, body_size, little != kHostLittle, xcdr_version, ops<M>()))
    return {std::nullopt, Refusal::body};
  dds_istream_t in;
  dds_istream_init(&in, end, bytes, xcdr_version);
  CSample<M> c;
  dds_stream_read(&in, reinterpret_cast<char*>(&c.get()), ops<M>());
  M m = detail::from_c(c.get());
  if (!is_valid(m)) return {std::nullopt, Refusal::invalid};
  return {std::move(m), Refusal::none};
}

namespace {
/// The C sample `c` of ops' type, serialized as Cyclone's writer sends it (header included).
std::vector<std::uint8_t> encode_c(const void* c, const std::uint32_t* type_ops, ByteOrder order) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, 1);
  if (!dds_stream_write_with_byte_order(&os, static_cast<const char*>(c), type_ops,
                                        order == ByteOrder::little ? DDSRT_BOSEL_LE : DDSRT_BOSEL_BE)) {
    dds_ostream_fini(&os);
    throw std::runtime_error("cannot serialize a message");
  }
  const std::uint32_t padding = (4 - os.m_index % 4) % 4;
  std::vector<std::uint8_t> out;
  out.reserve(4 + os.m_index + padding);
  const std::uint16_t id = order == ByteOrder::little ? kCdrLe : kCdrBe;
  out.push_back(static_cast<std::uint8_t>(id >> 8));
  out.push_back(static_cast<std::uint8_t>(id & 0xff));
  out.push_back(0);
  out.push_back(static_cast<std::uint8_t>(padding));
  out.insert(out.end(), os.m_buffer, os.m_buffer + os.m_index);
  out.insert(out.end(), padding, 0);
  dds_ostream_fini(&os);
  return out;
}
}  // namespace

template <class M>
std::vector<std::uint8_t> encode(const M& message, ByteOrder order) {
  if constexpr (std::is_same_v<M, TFMessage>) {  // a sequence: its C struct needs storage
    const detail::TfMessageC c(message);
    return encode_c(&c.get(), ops<M>(), order);
  } else {
    const typename detail::TypeSupport<M>::C c = detail::to_c(message);
    return encode_c(&c, ops<M>(), order);
  }
}

#define COTRACK_CDR_INSTANTIATE(M)                                                    \
  template Decoded<M> decode<M>(const std::uint8_t* data, std::size_t size) noexcept; \
  template std::vector<std::uint8_t> encode<M>(const M& message, ByteOrder order);
COTRACK_CDR_INSTANTIATE(Header)
COTRACK_CDR_INSTANTIATE(Twist)
COTRACK_CDR_INSTANTIATE(TwistStamped)
COTRACK_CDR_INSTANTIATE(Odometry)
COTRACK_CDR_INSTANTIATE(PoseStamped)
COTRACK_CDR_INSTANTIATE(Clock)
COTRACK_CDR_INSTANTIATE(Broadcast)
COTRACK_CDR_INSTANTIATE(Ready)
COTRACK_CDR_INSTANTIATE(Origin)
COTRACK_CDR_INSTANTIATE(TFMessage)
#undef COTRACK_CDR_INSTANTIATE

}  // namespace cotrack::runtime::wire
