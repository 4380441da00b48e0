// The wire_message fuzz target (targets.hpp): the bytes a DDS reader hands to the runtime's
// decoder, for each wire type, through wire::decode (runtime/cdr.hpp) and on to the
// conversions the runtime applies next (planar_of, pose_of, velocity_of, nanoseconds_of).
//
// Input: byte 0 picks the type (modulo the number of types), the rest is the serialized
// sample, encapsulation header included. The contract: decode returns a message or a
// refusal; an accepted message passes wire::is_valid and survives encode → decode unchanged
// (to the byte); nothing throws, crashes, leaks or takes more than a second.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "cotrack/runtime/cdr.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "targets.hpp"

namespace cotrack::fuzz {
namespace {

namespace wire = cotrack::runtime::wire;

[[noreturn]] void breach(const std::string& what) {
  std::fprintf(stderr, "fuzz contract breached in wire_message: %s\n", what.c_str());
  std::abort();
}

/// What the runtime does with an accepted message of each type (its results are not needed
/// here: only that it returns).
void use(const wire::Header& m) { (void)runtime::nanoseconds_of(m.stamp); }
void use(const wire::Twist& m) { (void)runtime::velocity_of(m); }
void use(const wire::TwistStamped& m) {
  (void)runtime::nanoseconds_of(m.header.stamp);
  (void)runtime::velocity_of(m.twist);
}
void use(const wire::Odometry& m) {
  if (const auto p = runtime::planar_of(m)) {
    runtime::HeadingUnwrapper unwrap(0.0);
    (void)unwrap.feed(p->yaw);
    if (!(p->yaw > -runtime::kPi - 1e-12 && p->yaw <= runtime::kPi + 1e-12)) breach("a yaw outside (−π, π]");
  }
}
void use(const wire::Clock& m) { (void)runtime::nanoseconds_of(m.clock); }
void use(const wire::Broadcast& m) {
  (void)runtime::pose_of(m);
  (void)runtime::nanoseconds_of(m.header.stamp);
}
void use(const wire::Ready& m) { (void)runtime::nanoseconds_of(m.until); }

template <class M>
void one(const std::uint8_t* data, std::size_t size) {
  const wire::Decoded<M> d = wire::decode<M>(data, size);
  if (!d.message) {
    if (d.refusal == wire::Refusal::none) breach("no message and no refusal");
    return;
  }
  if (d.refusal != wire::Refusal::none) breach("a message with a refusal");
  if (!wire::is_valid(*d.message)) breach("an accepted message that is_valid refuses");
  use(*d.message);
  // Re-encoded, it decodes to the same bytes again: nothing was half-read.
  const std::vector<std::uint8_t> again = wire::encode(*d.message);
  const wire::Decoded<M> d2 = wire::decode<M>(again.data(), again.size());
  if (!d2.message) breach(std::string("its own encoding refused: ") + wire::refusal_name(d2.refusal));
  if (wire::encode(*d2.message) != again) breach("encode → decode changed the message");
}

}  // namespace

int wire_message(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  try {
    const std::uint8_t* body = data + 1;
    const std::size_t n = size - 1;
    switch (data[0] % 7) {
      case 0: one<wire::Header>(body, n); break;
      case 1: one<wire::Twist>(body, n); break;
      case 2: one<wire::TwistStamped>(body, n); break;
      case 3: one<wire::Odometry>(body, n); break;
      case 4: one<wire::Clock>(body, n); break;
      case 5: one<wire::Broadcast>(body, n); break;
      default: one<wire::Ready>(body, n); break;
    }
  } catch (const std::exception& e) {
    breach(std::string("an exception: ") + e.what());
  } catch (...) {
    breach("a non-standard exception");
  }
  return 0;
}

}  // namespace cotrack::fuzz
