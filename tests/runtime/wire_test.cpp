// The wire layer over a real DDS domain (loopback, this test's own domain id): every message
// type round-trips through Cyclone's serialiser, invalid messages are counted and dropped,
// the bytes are XCDR1 with ROS 2's layouts, and DDS failing to start is an InputError.

#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "cotrack/error.hpp"
#include "cotrack/runtime/cdr.hpp"
#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/dds.hpp"
#include "support/loopback_dds.hpp"

namespace cotrack::runtime {
namespace {

using namespace std::chrono_literals;
using cotrack::testing::LoopbackDomain;
using cotrack::testing::wait_for;

template <class M>
std::vector<Received<M>> send_and_receive(const Participant& p, const std::string& topic, const M& m,
                                          QosProfile writer_qos = QosProfile::publish_default(),
                                          QosProfile reader_qos = QosProfile::subscribe_best_effort()) {
  Reader<M> reader(p, topic, reader_qos);
  Writer<M> writer(p, topic, writer_qos);
  EXPECT_TRUE(wait_for([&] { return writer.matched_readers() >= 1; }, 10s));
  writer.write(m);
  std::vector<Received<M>> got;
  EXPECT_TRUE(wait_for([&] {
    for (auto& r : reader.take()) got.push_back(std::move(r));
    return !got.empty();
  }, 10s));
  return got;
}

TEST(Wire, EveryTypeRoundTrips) {
  LoopbackDomain domain;
  const Participant p(domain.id());
  {
    const wire::Twist t{{1.5, -2.25, 1e-300}, {0.0, -0.0, 0.7}};
    const auto got = send_and_receive(p, "rt/robot1/cmd_vel", t);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(std::memcmp(&got[0].message, &t, sizeof t), 0);  // to the bit, −0 included
    EXPECT_GT(got[0].source_timestamp_ns, 0);
  }
  {
    const wire::TwistStamped t{{{12, 345}, "robot1/base_link"}, {{0.1, 0.2, 0.3}, {0.4, 0.5, 0.6}}};
    const auto got = send_and_receive(p, "rt/robot1/cmd_vel_stamped", t);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].message.header.stamp.sec, 12);
    EXPECT_EQ(got[0].message.header.stamp.nanosec, 345u);
    EXPECT_EQ(got[0].message.header.frame_id, "robot1/base_link");
    EXPECT_EQ(got[0].message.twist.angular.z, 0.6);
  }
  {
    wire::Odometry o = odometry_of({3.5, -1.25, 2.5}, {0.8, -0.3}, {1700000000, 999999999}, "world", "robot2/base_link");
    for (int i = 0; i < 36; ++i) {
      o.pose.covariance[static_cast<std::size_t>(i)] = i * 0.5;
      o.twist.covariance[static_cast<std::size_t>(i)] = -i * 0.25;
    }
    const auto got = send_and_receive(p, "rt/robot2/odom", o);
    ASSERT_EQ(got.size(), 1u);
    const wire::Odometry& r = got[0].message;
    EXPECT_EQ(r.header.frame_id, "world");
    EXPECT_EQ(r.child_frame_id, "robot2/base_link");
    EXPECT_EQ(r.header.stamp.sec, 1700000000);
    EXPECT_EQ(r.header.stamp.nanosec, 999999999u);
    EXPECT_EQ(r.pose.pose.position.x, 3.5);
    EXPECT_EQ(r.pose.pose.orientation.z, o.pose.pose.orientation.z);
    EXPECT_EQ(r.pose.pose.orientation.w, o.pose.pose.orientation.w);
    EXPECT_EQ(r.pose.covariance, o.pose.covariance);
    EXPECT_EQ(r.twist.covariance, o.twist.covariance);
    EXPECT_EQ(r.twist.twist.linear.x, 0.8);
    EXPECT_EQ(r.twist.twist.angular.z, -0.3);
  }
  {
    const auto got = send_and_receive(p, "rt/clock", wire::Clock{{42, 7}});
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(nanoseconds_of(got[0].message.clock), 42'000'000'007);
  }
  {
    const wire::Broadcast b = broadcast_msg(4, 1234567890123LL, {-1.0, 2.0, 40.0}, {5, 6});
    const auto got = send_and_receive(p, "rt/robot4/cotrack/broadcast", b, QosProfile::broadcast(), QosProfile::broadcast());
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].message.robot_id, 4);
    EXPECT_EQ(got[0].message.k, 1234567890123LL);
    EXPECT_EQ(got[0].message.theta, 40.0);
    EXPECT_EQ(got[0].message.x, -1.0);
  }
}

TEST(Wire, InvalidMessagesAreDroppedAndCounted) {
  LoopbackDomain domain;
  const Participant p(domain.id());
  Reader<wire::Twist> reader(p, "rt/robot1/cmd_vel", QosProfile::subscribe_best_effort());
  Writer<wire::Twist> writer(p, "rt/robot1/cmd_vel", QosProfile::publish_default());
  ASSERT_TRUE(wait_for([&] { return writer.matched_readers() >= 1; }, 10s));
  writer.write(twist_of({std::numeric_limits<double>::quiet_NaN(), 0}));
  writer.write(twist_of({1, std::numeric_limits<double>::infinity()}));
  writer.write(twist_of({1, 2}));
  std::vector<Received<wire::Twist>> got;
  ASSERT_TRUE(wait_for([&] {
    for (auto& r : reader.take()) got.push_back(r);
    return reader.accepted() + reader.rejected() >= 3;
  }, 10s));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].message.linear.x, 1.0);
  EXPECT_EQ(reader.rejected(), 2u);
  EXPECT_EQ(reader.accepted(), 1u);

  Reader<wire::Broadcast> br(p, "rt/robot2/cotrack/broadcast", QosProfile::broadcast());
  Writer<wire::Broadcast> bw(p, "rt/robot2/cotrack/broadcast", QosProfile::broadcast());
  ASSERT_TRUE(wait_for([&] { return bw.matched_readers() >= 1; }, 10s));
  wire::Broadcast bad = broadcast_msg(2, 1, {0, 0, 0}, {0, 0});
  bad.header.stamp.nanosec = 2'000'000'000u;
  bw.write(bad);
  ASSERT_TRUE(wait_for([&] { return !br.take().empty() || br.rejected() == 1; }, 10s));
  EXPECT_EQ(br.rejected(), 1u);
}

/// The serialized sample of the next message on `reader`, encapsulation header included.
std::vector<unsigned char> next_serialized(dds_entity_t reader) {
  std::vector<unsigned char> bytes;
  wait_for([&] {
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    if (dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE) != 1) return false;
    bytes.resize(ddsi_serdata_size(sd));
    ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
    ddsi_serdata_unref(sd);
    return true;
  }, std::chrono::seconds(10));
  return bytes;
}

double double_at(const std::vector<unsigned char>& b, std::size_t offset) {
  double v;
  std::memcpy(&v, b.data() + offset, sizeof v);
  return v;
}

TEST(Wire, BytesAreXcdr1WithRos2Layouts) {
  LoopbackDomain domain;
  const Participant p(domain.id());
  {
    Reader<wire::Twist> reader(p, "rt/robot1/cmd_vel", QosProfile::subscribe_best_effort());
    Writer<wire::Twist> writer(p, "rt/robot1/cmd_vel", QosProfile::publish_default());
    ASSERT_TRUE(wait_for([&] { return writer.matched_readers() >= 1; }, 10s));
    writer.write({{1, 2, 3}, {4, 5, 6}});
    const std::vector<unsigned char> b = next_serialized(reader.handle());
    // Encapsulation CDR_LE (XCDR1, little endian) = 00 01, options 00 00; then six doubles.
    ASSERT_EQ(b.size(), 4u + 48u);
    EXPECT_EQ(b[0], 0x00);
    EXPECT_EQ(b[1], 0x01);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(double_at(b, 4 + 8 * i), i + 1.0);
  }
  {
    // A Broadcast tells XCDR1 from XCDR2: after header (stamp 8 bytes, frame_id "" as length
    // 1 and a NUL: 5 bytes) and robot_id at 16, the int64 k is aligned to 8 in XCDR1 (at 24),
    // to 4 in XCDR2 (at 20).
    Reader<wire::Broadcast> reader(p, "rt/robot3/cotrack/broadcast", QosProfile::broadcast());
    Writer<wire::Broadcast> writer(p, "rt/robot3/cotrack/broadcast", QosProfile::broadcast());
    ASSERT_TRUE(wait_for([&] { return writer.matched_readers() >= 1; }, 10s));
    writer.write(broadcast_msg(3, 77, {0.5, -0.5, 9.0}, {1, 2}));
    const std::vector<unsigned char> b = next_serialized(reader.handle());
    ASSERT_EQ(b.size(), 4u + 56u);
    EXPECT_EQ(b[1], 0x01);
    const unsigned char* d = b.data() + 4;
    std::int32_t sec, robot;
    std::uint32_t nsec, len;
    std::int64_t k;
    std::memcpy(&sec, d + 0, 4);
    std::memcpy(&nsec, d + 4, 4);
    std::memcpy(&len, d + 8, 4);
    std::memcpy(&robot, d + 16, 4);
    std::memcpy(&k, d + 24, 8);
    EXPECT_EQ(sec, 1);
    EXPECT_EQ(nsec, 2u);
    EXPECT_EQ(len, 1u);
    EXPECT_EQ(d[12], 0);
    EXPECT_EQ(robot, 3);
    EXPECT_EQ(k, 77);
    EXPECT_EQ(double_at(b, 4 + 32), 0.5);
    EXPECT_EQ(double_at(b, 4 + 40), -0.5);
    EXPECT_EQ(double_at(b, 4 + 48), 9.0);
  }
}

TEST(Wire, TheOriginReachesALateJoiner) {
  LoopbackDomain domain;
  const Participant leader(domain.id());
  const OriginAnnouncer announcer(leader, {1'700'000'003'000'000'000, ClockSource::system});
  std::this_thread::sleep_for(200ms);  // announced well before the listener exists
  const Participant late(domain.id());
  OriginListener listener(late);
  const std::optional<TimeOrigin> o = listener.wait(10s);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->ns, 1'700'000'003'000'000'000);
  EXPECT_EQ(o->source, ClockSource::system);
}

TEST(Wire, SimClockFollowsRtClock) {
  LoopbackDomain domain;
  const Participant p(domain.id());
  FleetClock clock(p, ClockSource::sim);
  EXPECT_FALSE(clock.now_ns());  // nothing until the first /clock
  Writer<wire::Clock> sim(p, "rt/clock", QosProfile::publish_default());
  ASSERT_TRUE(wait_for([&] { return sim.matched_readers() >= 1; }, 10s));
  std::thread ticker([&] {
    for (int i = 1; i <= 50; ++i) {
      sim.write({time_from_nanoseconds(i * 10'000'000LL)});
      std::this_thread::sleep_for(2ms);
    }
  });
  const std::optional<std::int64_t> t = clock.wait_until(300'000'000, 10s);
  ticker.join();
  ASSERT_TRUE(t);
  EXPECT_GE(*t, 300'000'000);
  // A wait for a time the clock never reaches ends at its bound.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_LT(*clock.wait_until(10'000'000'000, 200ms), 10'000'000'000);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
  FleetClock system(p, ClockSource::system);
  EXPECT_NEAR(1e-9 * static_cast<double>(*system.now_ns() - system_now_ns()), 0.0, 0.1);
}

TEST(Wire, CmdVelAsTwistOrTwistStamped) {
  LoopbackDomain domain;
  const Participant p(domain.id());
  for (CmdVelType type : {CmdVelType::twist, CmdVelType::twist_stamped}) {
    const std::string topic = std::string("rt/robot1/cmd_vel_") + (type == CmdVelType::twist ? "a" : "b");
    CmdVelReader reader(p, topic, type);
    CmdVelWriter writer(p, topic, type, "robot1/base_link");
    ASSERT_TRUE(wait_for([&] { return writer.matched_readers() >= 1; }, 10s));
    writer.write({0.75, -0.125}, {3, 4});
    std::vector<CmdVelReader::Command> got;
    ASSERT_TRUE(wait_for([&] {
      for (auto& c : reader.take()) got.push_back(c);
      return !got.empty();
    }, 10s));
    EXPECT_EQ(got[0].u.v, 0.75);
    EXPECT_EQ(got[0].u.omega, -0.125);
    if (type == CmdVelType::twist_stamped) {
      ASSERT_TRUE(got[0].stamp_ns);
      EXPECT_EQ(*got[0].stamp_ns, 3'000'000'004);
    } else {
      EXPECT_FALSE(got[0].stamp_ns);
    }
    EXPECT_EQ(reader.rejected(), 0u);
  }
  // The two are different DDS types on one topic name: a Twist reader never matches a
  // TwistStamped writer, so a base and its node must agree on --cmd-vel.
  Reader<wire::Twist> twist(p, "rt/robot2/cmd_vel", QosProfile::subscribe_best_effort());
  CmdVelWriter stamped(p, "rt/robot2/cmd_vel", CmdVelType::twist_stamped);
  const auto until = std::chrono::steady_clock::now() + 300ms;
  while (std::chrono::steady_clock::now() < until) {
    stamped.write({1, 1}, {0, 0});
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(stamped.matched_readers(), 0u);
  EXPECT_TRUE(twist.take().empty());
  EXPECT_EQ(twist.rejected(), 0u);
}

// A caller that computes "deadline − now" gets a negative timeout when it is preempted between
// its check and its wait; Cyclone refuses those (BAD_PARAMETER), which once killed the plant.
TEST(Wire, AWaitWhoseDeadlineHasPassedOnlyLooks) {
  LoopbackDomain domain;
  const Participant p(domain.id());
  Reader<wire::Clock> reader(p, "rt/clock", QosProfile::clock_subscribe());
  WaitSet waitset(p);
  waitset.attach(reader);
  EXPECT_FALSE(reader.wait(-1ns));
  EXPECT_FALSE(reader.wait(std::chrono::nanoseconds(-5'000'000'000)));
  EXPECT_FALSE(waitset.wait(-1ns));
  Writer<wire::Clock> sim(p, "rt/clock", QosProfile::publish_default());
  ASSERT_TRUE(wait_for([&] { return sim.matched_readers() >= 1; }, 10s));
  sim.write({time_from_nanoseconds(7)});
  ASSERT_TRUE(wait_for([&] { return waitset.wait(-1ns); }, 10s)) << "a sample waiting is seen at once";
  EXPECT_TRUE(reader.wait(-1ns));
}

// ---- the decoder of the bytes a reader is handed (runtime/cdr.hpp) ------------------------

/// One sample of each wire type, with every field set and strings of several lengths.
struct Samples {
  wire::Header header{{1'700'000'003, 250'000'000}, "system"};
  wire::Twist twist{{0.75, -0.0, 1e-300}, {0.0, 2.5e-3, -0.4}};
  wire::TwistStamped stamped{{{12, 345}, "robot1/base_link"}, {{0.1, 0.2, 0.3}, {0.4, 0.5, 0.6}}};
  wire::Odometry odom = [] {
    wire::Odometry o = odometry_of({3.5, -1.25, 2.5}, {0.8, -0.3}, {1'700'000'000, 999'999'999}, "world", "robot2/base_link");
    for (std::size_t i = 0; i < 36; ++i) o.pose.covariance[i] = 0.5 * static_cast<double>(i), o.twist.covariance[i] = -0.25 * static_cast<double>(i);
    return o;
  }();
  wire::Clock clock{{42, 7}};
  wire::Broadcast broadcast = broadcast_msg(4, -1234567890123LL, {-1.0, 2.0, 40.0}, {5, 6});
  wire::Ready ready{{{3, 4}, "robot7"}, 7, {5, 999'999'999}, 18'446'744'073'709'551'615ULL};
};

/// The bytes a Cyclone reader hands over for `m`, sent on its own topic.
template <class M>
std::vector<unsigned char> wire_bytes(const Participant& p, const std::string& topic, const M& m) {
  Reader<M> reader(p, topic, QosProfile::subscribe_best_effort());
  Writer<M> writer(p, topic, QosProfile::publish_default());
  EXPECT_TRUE(wait_for([&] { return writer.matched_readers() >= 1; }, 10s));
  writer.write(m);
  return next_serialized(reader.handle());
}

/// COTRACK_WIRE_CORPUS=DIR writes the fuzz seeds (tests/fuzz/corpus/wire_message): byte 0
/// names the type (tests/fuzz/wire_target.cpp), then the bytes as handed over.
void write_seed(const char* name, int type, const std::vector<unsigned char>& bytes) {
  const char* dir = std::getenv("COTRACK_WIRE_CORPUS");
  if (!dir) return;
  std::ofstream out(std::filesystem::path(dir) / name, std::ios::binary);
  out.put(static_cast<char>(type));
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

template <class M>
void check_decoder(const Participant& p, const std::string& topic, const M& m, const char* name, int type) {
  SCOPED_TRACE(name);
  const std::vector<unsigned char> got = wire_bytes(p, topic, m);
  ASSERT_FALSE(got.empty());
  write_seed((std::string(name) + "-le").c_str(), type, got);
  // encode() writes exactly what Cyclone's writer put on the wire...
  EXPECT_EQ(wire::encode(m), got);
  // ...and decode() reads it back to the same message (compared through its encoding, to the bit).
  const wire::Decoded<M> d = wire::decode<M>(got.data(), got.size());
  ASSERT_TRUE(d.message) << wire::refusal_name(d.refusal);
  EXPECT_EQ(d.refusal, wire::Refusal::none);
  EXPECT_EQ(wire::encode(*d.message), got);
  // Big-endian (another host's writer): the same message.
  const std::vector<std::uint8_t> be = wire::encode(m, wire::ByteOrder::big);
  EXPECT_EQ(be[1], 0x00);
  EXPECT_NE(be, got);
  write_seed((std::string(name) + "-be").c_str(), type, be);
  const wire::Decoded<M> dbe = wire::decode<M>(be.data(), be.size());
  ASSERT_TRUE(dbe.message);
  EXPECT_EQ(wire::encode(*dbe.message), got);
  // Every truncation is refused (the 4-byte header alone too), never read past.
  for (std::size_t n = 0; n < got.size() - (got[3] & 3); ++n) {
    const std::vector<unsigned char> cut(got.begin(), got.begin() + static_cast<std::ptrdiff_t>(n));
    const wire::Decoded<M> c = wire::decode<M>(cut.data(), cut.size());
    EXPECT_FALSE(c.message) << "accepted " << n << " of " << got.size() << " bytes";
  }
}

TEST(Wire, TheDecoderReadsExactlyTheBytesAReaderIsHanded) {
  LoopbackDomain domain;
  const Participant p(domain.id());
  const Samples s;
  check_decoder(p, "rt/cotrack/origin_test", s.header, "header", 0);
  check_decoder(p, "rt/robot1/cmd_vel", s.twist, "twist", 1);
  check_decoder(p, "rt/robot1/cmd_vel_stamped", s.stamped, "twist-stamped", 2);
  check_decoder(p, "rt/robot2/odom", s.odom, "odometry", 3);
  check_decoder(p, "rt/clock", s.clock, "clock", 4);
  check_decoder(p, "rt/robot4/cotrack/broadcast", s.broadcast, "broadcast", 5);
  check_decoder(p, "rt/robot7/cotrack/ready", s.ready, "ready", 6);
}

TEST(Wire, TheDecoderRefusesAndSaysWhy) {
  const Samples s;
  const std::vector<std::uint8_t> ok = wire::encode(s.broadcast);
  auto refusal = [](std::vector<std::uint8_t> b) { return wire::decode<wire::Broadcast>(b.data(), b.size()).refusal; };
  EXPECT_EQ(refusal({}), wire::Refusal::short_header);
  EXPECT_EQ(refusal({0x00, 0x01, 0x00}), wire::Refusal::short_header);
  EXPECT_EQ(refusal({0x00, 0x01, 0x00, 0x03}), wire::Refusal::short_header);  // 3 bytes of padding, no body
  auto with = [&](std::size_t at, std::uint8_t v) {
    std::vector<std::uint8_t> b = ok;
    b[at] = v;
    return b;
  };
  EXPECT_EQ(refusal(with(1, 0x03)), wire::Refusal::encoding);  // PL_CDR_LE: a mutable type's encoding
  EXPECT_EQ(refusal(with(0, 0x01)), wire::Refusal::encoding);
  EXPECT_EQ(refusal(with(1, 0x07)), wire::Refusal::encoding);  // XCDR2 (src/runtime/cdr.cpp says why)
  // frame_id's length (at body offset 8) beyond the bytes, or without its NUL.
  EXPECT_EQ(refusal(with(4 + 8, 0xff)), wire::Refusal::body);
  EXPECT_EQ(refusal(with(4 + 12, 'x')), wire::Refusal::body);
  std::vector<std::uint8_t> big(wire::kMaxSerializedSize + 1, 0);
  big[1] = 0x01;
  EXPECT_EQ(refusal(big), wire::Refusal::too_large);
  // Decoded, but not a message a reader may use: what wire::is_valid refuses.
  wire::Broadcast nan = s.broadcast;
  nan.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refusal(wire::encode(nan)), wire::Refusal::invalid);
  wire::Broadcast late = s.broadcast;
  late.header.stamp.nanosec = 1'000'000'000u;
  EXPECT_EQ(refusal(wire::encode(late)), wire::Refusal::invalid);
  EXPECT_EQ(refusal(ok), wire::Refusal::none);
}

TEST(Wire, AReaderRefusesAnXcdr2SampleThatCyclonesDeserializerWouldOverrun) {
  // The wire_message fuzz target's crash (tests/fuzz/corpus/wire_message/crash-xcdr2-odometry-
  // overread): an Odometry in an XCDR2 encapsulation that Cyclone 0.10.2 accepts on receipt
  // and whose deserialization (dds_take) reads 288 bytes past the sample. Written here as raw
  // serialized data, as a peer would send it; the reader decodes it with wire::decode, which
  // refuses it and counts it.
  std::ifstream in(std::filesystem::path(COTRACK_SOURCE_DIR) / "tests/fuzz/corpus/wire_message/crash-xcdr2-odometry-overread",
                   std::ios::binary);
  const std::vector<unsigned char> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(file.size(), 5u);
  ASSERT_EQ(file[0] % 7, 3) << "the seed's type byte names Odometry";
  ASSERT_EQ(file[2], 0x07) << "CDR2_LE";
  LoopbackDomain domain;
  const Participant p(domain.id());
  Reader<wire::Odometry> reader(p, "rt/robot1/odom", QosProfile::subscribe_best_effort());
  Writer<wire::Odometry> writer(p, "rt/robot1/odom", QosProfile::publish_default());
  ASSERT_TRUE(wait_for([&] { return writer.matched_readers() >= 1; }, 10s));
  // A genuine sample first, for the topic's sertype (Cyclone 0.10 has no public getter).
  writer.write(odometry_of({1, 2, 0.5}, {0.1, 0.0}, {1, 0}, "world", "robot1/base_link"));
  ddsi_serdata* genuine = nullptr;
  dds_sample_info_t info;
  ASSERT_TRUE(wait_for([&] { return dds_takecdr(reader.handle(), &genuine, 1, &info, DDS_ANY_STATE) == 1; }, 10s));
  ddsrt_iovec_t iov{const_cast<unsigned char*>(file.data() + 1), file.size() - 1};
  ddsi_serdata* bad = ddsi_serdata_from_ser_iov(genuine->type, SDK_DATA, 1, &iov, file.size() - 1);
  ddsi_serdata_unref(genuine);
  ASSERT_NE(bad, nullptr) << "Cyclone accepts these bytes on receipt";
  ASSERT_EQ(dds_writecdr(writer.handle(), bad), DDS_RETCODE_OK);  // takes over the reference
  ASSERT_TRUE(wait_for([&] {
    EXPECT_TRUE(reader.take().empty());
    return reader.rejected() == 1;
  }, 10s));
  EXPECT_EQ(reader.accepted(), 0u);
}

TEST(Participant, BadConfigurationIsAnInputError) {
  LoopbackDomain domain;  // a domain of its own, then a configuration Cyclone refuses
  ::setenv("CYCLONEDDS_URI", "<CycloneDDS><Domain id=\"any\"><General><NoSuchSetting/></General></Domain></CycloneDDS>", 1);
  try {
    const Participant p(domain.id());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where().file, "CYCLONEDDS_URI");
    EXPECT_NE(what.find("DDS cannot start"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;  // one line
  }
}

}  // namespace
}  // namespace cotrack::runtime
