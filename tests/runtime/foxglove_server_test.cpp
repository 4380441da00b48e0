// The Foxglove WebSocket server (runtime/foxglove_server.hpp): the protocol's framing and
// messages byte by byte, the bounded client queue, and the server on 127.0.0.1 driven by a
// Boost.Beast websocket client (handshake with the subprotocol, serverInfo, advertise,
// subscribe, messageData, latched channels, unsubscribe, a client without the subprotocol),
// a burst gathered into one socket write, Beast's own writes (a pong, the close handshake)
// through the gathering stream, and the server's periodic tick.

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/runtime/foxglove_server.hpp"

namespace cotrack::runtime {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

TEST(FoxgloveProtocol, MessageDataIsOpcodeSubscriptionTimeThenPayloadLittleEndian) {
  const std::vector<std::uint8_t> payload{0x00, 0x01, 0x00, 0x00, 0xAA, 0xBB};
  const auto f = foxglove_message_data(0x04030201u, 0x0C0B0A0908070605ull, payload);
  const std::vector<std::uint8_t> expected{0x01, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09,
                                           0x0A, 0x0B, 0x0C, 0x00, 0x01, 0x00, 0x00, 0xAA, 0xBB};
  EXPECT_EQ(f, expected);
  EXPECT_EQ(foxglove_message_data(7, 0, {}).size(), 13u);
}

TEST(FoxgloveProtocol, AdvertiseNamesEveryFieldOfEachChannel) {
  const std::vector<FoxgloveChannel> channels{
      {3, "/robot1/odom", "cdr", "nav_msgs/msg/Odometry", "std_msgs/Header header\n", "ros2msg", false},
      {9, "/cotrack/errors", "json", "cotrack.FormationErrors", "{}", "jsonschema", false}};
  const json a = foxglove_advertise(channels);
  EXPECT_EQ(a["op"], "advertise");
  ASSERT_EQ(a["channels"].size(), 2u);
  const json& c = a["channels"][0];
  EXPECT_EQ(c["id"], 3);
  EXPECT_EQ(c["topic"], "/robot1/odom");
  EXPECT_EQ(c["encoding"], "cdr");
  EXPECT_EQ(c["schemaName"], "nav_msgs/msg/Odometry");
  EXPECT_EQ(c["schema"], "std_msgs/Header header\n");
  EXPECT_EQ(c["schemaEncoding"], "ros2msg");
  EXPECT_EQ(a["channels"][1]["encoding"], "json");
  const json info = foxglove_server_info("cotrack", "s1");
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "cotrack");
  EXPECT_TRUE(info["capabilities"].is_array());
  EXPECT_EQ(info["sessionId"], "s1");
}

TEST(FoxgloveFrameQueue, DropsTheOldestMessageFrameWhenFullAndKeepsTextFrames) {
  FoxgloveFrameQueue q(3);
  auto frame = [](bool text, std::uint8_t tag) {
    return FoxgloveFrameQueue::Frame{text, std::make_shared<const std::vector<std::uint8_t>>(1, tag)};
  };
  q.push(frame(true, 100));
  for (std::uint8_t i = 0; i < 5; ++i) q.push(frame(false, i));
  EXPECT_EQ(q.dropped(), 2u);
  ASSERT_EQ(q.size(), 4u);
  EXPECT_EQ((*q.pop().bytes)[0], 100);  // the text frame stays, first
  EXPECT_EQ((*q.pop().bytes)[0], 2);    // 0 and 1 were the oldest
  EXPECT_EQ((*q.pop().bytes)[0], 3);
  EXPECT_EQ((*q.pop().bytes)[0], 4);
  EXPECT_TRUE(q.empty());
}

/// A Beast websocket client of the server, with bounded reads.
struct Client {
  asio::io_context ioc;
  websocket::stream<beast::tcp_stream> ws{ioc};
  std::string subprotocol;

  explicit Client(unsigned short port) {
    beast::get_lowest_layer(ws).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    websocket::response_type res;
    ws.set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
      req.set(http::field::sec_websocket_protocol, "other, foxglove.websocket.v1");
    }));
    ws.handshake(res, "127.0.0.1", "/");
    subprotocol = std::string(res[http::field::sec_websocket_protocol]);
  }
  /// The next frame within 5 s (a loopback server answers in well under a millisecond; the
  /// bound is only there so a bug cannot hang the test): {text?, bytes}.
  std::pair<bool, std::string> next() {
    beast::flat_buffer buffer;
    beast::get_lowest_layer(ws).expires_after(std::chrono::seconds(5));
    ws.read(buffer);
    return {ws.got_text(), beast::buffers_to_string(buffer.data())};
  }
  void send(const json& j) { ws.write(asio::buffer(j.dump())); }
};

std::vector<FoxgloveChannel> test_channels() {
  return {{1, "/robot1/odom", "cdr", "nav_msgs/msg/Odometry", "x", "ros2msg", false},
          {2, "/cotrack/fleet", "json", "cotrack.Fleet", "{}", "jsonschema", true}};
}

/// Waits (bounded: 5 s) until `done` holds.
template <class F>
bool eventually(F done) {
  for (int i = 0; i < 500; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

TEST(FoxgloveServer, HandshakeAdvertiseSubscribeMessageDataUnsubscribe) {
  FoxgloveServer server(test_channels(), {"127.0.0.1", 0, "test", 16, "--port"});
  ASSERT_NE(server.port(), 0);
  const std::string fleet = R"({"scenario":null})";
  server.publish(2, 42, fleet);  // latched before anyone connects
  server.publish(2, 43, std::string("a"), 5);  // a second publisher: its newest is kept too
  server.publish(2, 44, std::string("b"), 5);
  Client c(server.port());
  EXPECT_EQ(c.subprotocol, kFoxgloveSubprotocol);
  const auto info = c.next();
  ASSERT_TRUE(info.first);
  EXPECT_EQ(json::parse(info.second)["op"], "serverInfo");
  const auto adv = c.next();
  ASSERT_TRUE(adv.first);
  const json a = json::parse(adv.second);
  EXPECT_EQ(a, foxglove_advertise(test_channels()));
  ASSERT_TRUE(eventually([&] { return server.clients() == 1; }));

  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", 1}}, {{"id", 8}, {"channelId", 2}}}}});
  // The latched message comes at once, to subscription 8.
  const auto latched = c.next();
  ASSERT_FALSE(latched.first);
  const std::vector<std::uint8_t> fleet_bytes(fleet.begin(), fleet.end());
  const auto expected_latched = foxglove_message_data(8, 42, fleet_bytes);
  EXPECT_EQ(latched.second, std::string(expected_latched.begin(), expected_latched.end()));
  const auto latched_b = c.next();
  const auto expected_b = foxglove_message_data(8, 44, std::vector<std::uint8_t>{'b'});
  EXPECT_EQ(latched_b.second, std::string(expected_b.begin(), expected_b.end()));
  // The latched message came back: the subscriptions are in place.
  const std::vector<std::uint8_t> cdr{0x00, 0x01, 0x00, 0x00, 1, 2, 3, 4};
  server.publish(1, 1234567890123ull, cdr);
  const auto m = c.next();
  ASSERT_FALSE(m.first);
  const auto expected = foxglove_message_data(7, 1234567890123ull, cdr);
  EXPECT_EQ(m.second, std::string(expected.begin(), expected.end()));
  EXPECT_TRUE(eventually([&] { return server.sent() == 3; }));

  // A bad request: a status warning, and the connection stays.
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 9}, {"channelId", 99}}}}});
  const auto status = c.next();
  ASSERT_TRUE(status.first);
  EXPECT_EQ(json::parse(status.second)["op"], "status");
  EXPECT_EQ(json::parse(status.second)["level"], 1);

  c.send({{"op", "unsubscribe"}, {"subscriptionIds", {7}}});
  // After the unsubscribe is handled, channel 1 reaches nobody; channel 2 still does.
  c.send({{"op", "nonsense"}});  // answered with a status: proof that the unsubscribe before it was handled
  ASSERT_TRUE(c.next().first);
  server.publish(1, 1, cdr);
  server.publish(2, 2, fleet);
  const auto after = c.next();
  ASSERT_FALSE(after.first);
  const auto expected_after = foxglove_message_data(8, 2, fleet_bytes);
  EXPECT_EQ(after.second, std::string(expected_after.begin(), expected_after.end()));
  EXPECT_EQ(server.dropped(), 0u);
}

TEST(FoxgloveServer, AClientThatDoesNotReadLosesItsOldestMessagesAndBlocksNoOne) {
  FoxgloveServer server(test_channels(), {"127.0.0.1", 0, "test", 8, "--port"});
  Client c(server.port());
  c.next(), c.next();
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", 1}}}}});
  c.send({{"op", "nonsense"}});
  ASSERT_TRUE(c.next().first);  // the subscription is in place
  // 64 MB the client never reads: far beyond what the socket buffers take (a few MB on
  // loopback), so the queue must fill and drop; publish() must still return at once.
  const std::vector<std::uint8_t> big(1 << 20, 0x55);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 64; ++i) server.publish(1, static_cast<std::uint64_t>(i), big);
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(eventually([&] { return server.dropped() > 0; }));
  // Not a speed claim: a publish that waited on the socket would block for good (the client
  // never reads), so the bound only has to separate "returns" from "hangs". Each publish
  // copies 1 MB once: the 64 took 0.043-0.045 s here (3 runs, optimised), 220 times under
  // the 10 s bound, which leaves room for ASan and a loaded machine.
  EXPECT_LT(elapsed_s, 10.0);
}

TEST(FoxgloveServer, ABurstGoesOutInOrderInOneSocketWriteAndBeastsOwnWritesStillFlow) {
  FoxgloveServer server(test_channels(), {"127.0.0.1", 0, "test", 1024, "--port"});
  Client c(server.port());
  c.next(), c.next();  // serverInfo, advertise
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 3}, {"channelId", 1}}}}});
  c.send({{"op", "nonsense"}});
  ASSERT_TRUE(c.next().first);  // the status: the subscription is in place, and written
  ASSERT_TRUE(eventually([&] { return server.socket_writes() > 0; }));

  // A pong is a write Beast makes by itself, outside any burst: it must leave at once.
  std::atomic<bool> pong{false};
  c.ws.control_callback([&](websocket::frame_type kind, beast::string_view) {
    if (kind == websocket::frame_type::pong) pong = true;
  });
  c.ws.ping({});
  c.send({{"op", "nonsense"}});  // read after the ping: its status is written after the pong
  ASSERT_TRUE(c.next().first);   // read() handles the pong on its way to the status
  EXPECT_TRUE(pong);
  server.publish(1, 7, std::vector<std::uint8_t>{9});
  const auto first = c.next();
  const auto expected_first = foxglove_message_data(3, 7, std::vector<std::uint8_t>{9});
  EXPECT_EQ(first.second, std::string(expected_first.begin(), expected_first.end()));
  ASSERT_TRUE(eventually([&] { return server.sent() == 1; }));

  // 300 messages published at once are queued under one lock before the server's thread
  // looks, so it takes them together: framed one by one (Beast), written in one socket write.
  const std::uint64_t writes_before = server.socket_writes();
  std::vector<std::vector<std::uint8_t>> payloads;
  for (int i = 0; i < 300; ++i) payloads.push_back({0x00, 0x01, 0x00, 0x00, static_cast<std::uint8_t>(i), 0x5a});
  std::vector<FoxgloveMessage> burst;
  for (int i = 0; i < 300; ++i) burst.push_back({1, static_cast<std::uint64_t>(1000 + i), payloads[i], 0});
  server.publish(burst);
  for (int i = 0; i < 300; ++i) {
    const auto m = c.next();
    ASSERT_FALSE(m.first);
    const auto expected = foxglove_message_data(3, static_cast<std::uint64_t>(1000 + i), payloads[i]);
    ASSERT_EQ(m.second, std::string(expected.begin(), expected.end())) << "message " << i;
  }
  EXPECT_TRUE(eventually([&] { return server.sent() == 301; }));
  EXPECT_EQ(server.socket_writes() - writes_before, 1u);

  // The client closes: Beast answers with its close frame (through the stream) and tears the
  // connection down; the server forgets the client.
  beast::get_lowest_layer(c.ws).expires_after(std::chrono::seconds(5));
  c.ws.close(websocket::close_code::normal);
  EXPECT_TRUE(eventually([&] { return server.clients() == 0; }));
  EXPECT_EQ(server.dropped(), 0u);
}

TEST(FoxgloveServer, RunsItsTickOnItsThreadUntilStopped) {
  FoxgloveServer server(test_channels(), {"127.0.0.1", 0, "test", 8, "--port"});
  std::atomic<int> ticks{0};
  std::atomic<bool> elsewhere{false};
  const std::thread::id caller = std::this_thread::get_id();
  server.every(std::chrono::milliseconds(5), [&] {
    if (std::this_thread::get_id() == caller) elsewhere = true;
    ++ticks;
  });
  EXPECT_TRUE(eventually([&] { return ticks >= 3; }));
  EXPECT_FALSE(elsewhere);  // never on the caller's thread
  server.stop();
  const int at_stop = ticks;
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // six periods: none may come
  EXPECT_EQ(ticks, at_stop);
}

TEST(FoxgloveServer, RefusesAClientWithoutTheSubprotocolAndAPortInUse) {
  FoxgloveServer server(test_channels(), {"127.0.0.1", 0, "test", 8, "--port"});
  asio::io_context ioc;
  websocket::stream<beast::tcp_stream> ws{ioc};
  beast::get_lowest_layer(ws).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server.port()));
  beast::get_lowest_layer(ws).expires_after(std::chrono::seconds(5));
  EXPECT_THROW(ws.handshake("127.0.0.1", "/"), beast::system_error);
  try {
    FoxgloveServer second(test_channels(), {"127.0.0.1", server.port(), "test", 8, "--view"});
    ADD_FAILURE() << "bound a port in use";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "--view");
  }
}

}  // namespace
}  // namespace cotrack::runtime
