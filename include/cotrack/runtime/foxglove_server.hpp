#pragma once
// A server of the Foxglove WebSocket protocol (`foxglove.websocket.v1`, foxglove/ws-protocol
// docs/spec.md), as ROS 2's foxglove_bridge speaks it, on Boost.Beast's websocket (its framing,
// masking and handshake; nothing hand-written): Foxglove, Lichtblick and the viewer's live
// mode (web/src/data/live_source.js) connect to it unchanged.
//
// - Handshake: a WebSocket upgrade whose Sec-WebSocket-Protocol lists foxglove.websocket.v1;
//   the answer names it (a client that offers no such subprotocol is refused, 400).
// - Then, as text frames: serverInfo {op, name, capabilities [], supportedEncodings [],
//   metadata {}, sessionId}, and advertise {op, channels: [{id, topic, encoding, schemaName,
//   schema, schemaEncoding}]} with every channel (they are fixed at construction).
// - The client's subscribe {op, subscriptions: [{id, channelId}]} and unsubscribe {op,
//   subscriptionIds: [...]}; anything else, or a bad one, is answered with a status message
//   (level 1 warning) and otherwise ignored, as foxglove_bridge does.
// - Each message published on a channel goes to every subscription of it as a binary frame
//   (little-endian): 0x01 | u32 subscription id | u64 receive timestamp (ns) | payload. For
//   `cdr` channels the payload is the serialized sample with its 4-byte encapsulation header,
//   as foxglove_bridge forwards it; for `json` channels the JSON text.
// - A latched channel (transient-local topics: the origin, /tf_static, the fleet's
//   description) keeps the newest message of each publisher and hands them to each new
//   subscription at once (/tf_static has one message per node).
//
// Slow clients never block the publisher: publish() only appends to each subscribed client's
// queue under a mutex and wakes the server's thread. A queue holds at most `queue_limit`
// message frames; when full, its oldest message frame is dropped and counted (dropped()).
// The server's one thread (Asio) does every socket operation; stop() or the destructor ends it.
// What a client's queue holds when its previous socket write completes is framed by Beast, one
// message after the other, into memory and written in one socket write (a burst of a fleet's
// tick is one system call, not one per message: on loopback each write also runs the
// receiver's side of TCP in this thread).
//
// Bound to 127.0.0.1 unless told otherwise. As with foxglove_bridge, anything that can reach
// the port may read every channel (it is read-only: no client publishing, services or
// parameters are offered).

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

namespace cotrack::runtime {

inline constexpr const char* kFoxgloveSubprotocol = "foxglove.websocket.v1";
/// Foxglove's usual port (foxglove_bridge's default).
inline constexpr unsigned short kFoxgloveDefaultPort = 8765;

struct FoxgloveChannel {
  std::uint32_t id = 0;
  std::string topic;            ///< "/robot1/odom"
  std::string encoding;         ///< "cdr" or "json"
  std::string schema_name;      ///< "nav_msgs/msg/Odometry"
  std::string schema;           ///< the ros2msg text, or a JSON schema
  std::string schema_encoding;  ///< "ros2msg" or "jsonschema"
  bool latched = false;         ///< keep the newest message for new subscriptions
};

/// The serverInfo message (text frame).
nlohmann::json foxglove_server_info(const std::string& name, const std::string& session_id);
/// The advertise message of `channels` (text frame).
nlohmann::json foxglove_advertise(const std::vector<FoxgloveChannel>& channels);
/// A status message (op "status"; level 0 info, 1 warning, 2 error).
nlohmann::json foxglove_status(int level, const std::string& message);
/// A messageData frame: 0x01, subscription id (u32 LE), receive time (u64 LE, ns), payload.
std::vector<std::uint8_t> foxglove_message_data(std::uint32_t subscription_id, std::uint64_t receive_time_ns,
                                                std::span<const std::uint8_t> payload);

/// One client's outgoing frames, bounded: at most `limit` message frames (binary); pushing one
/// more drops the oldest message frame (counted). Text frames (serverInfo, advertise, status)
/// are never dropped and do not count against the limit. Not thread-safe (the server locks).
class FoxgloveFrameQueue {
 public:
  struct Frame {
    bool text = false;
    std::shared_ptr<const std::vector<std::uint8_t>> bytes;
  };
  explicit FoxgloveFrameQueue(std::size_t limit) : limit_(limit == 0 ? 1 : limit) {}
  void push(Frame f);
  bool empty() const noexcept { return frames_.empty(); }
  std::size_t size() const noexcept { return frames_.size(); }
  Frame pop();
  std::uint64_t dropped() const noexcept { return dropped_; }

 private:
  std::size_t limit_;
  std::size_t binary_ = 0;
  std::deque<Frame> frames_;
  std::uint64_t dropped_ = 0;
};

/// One message for FoxgloveServer::publish (the payload is copied before publish returns).
struct FoxgloveMessage {
  std::uint32_t channel_id = 0;
  std::uint64_t receive_time_ns = 0;
  std::span<const std::uint8_t> payload;
  std::uint64_t publisher = 0;  ///< tells a latched channel's senders apart
};

struct FoxgloveServerOptions {
  std::string address = "127.0.0.1";
  unsigned short port = kFoxgloveDefaultPort;  ///< 0: one the system picks
  std::string name = "cotrack";
  /// Message frames each client may have waiting (~ 2 s of a 20-robot fleet's topics at 25 Hz).
  std::size_t queue_limit = 4096;
  std::string key = "--port";  ///< the option that named the port, for error messages
};

class FoxgloveServer {
 public:
  /// Binds, listens and starts its thread. InputError naming options.key if it cannot bind.
  FoxgloveServer(std::vector<FoxgloveChannel> channels, FoxgloveServerOptions options);
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  unsigned short port() const noexcept;
  const std::vector<FoxgloveChannel>& channels() const noexcept;
  /// Thread-safe, never blocks on a socket: queues `payload` for every subscription of
  /// `channel_id` (unknown ids are ignored). `publisher` tells a latched channel's senders apart.
  void publish(std::uint32_t channel_id, std::uint64_t receive_time_ns, std::span<const std::uint8_t> payload,
               std::uint64_t publisher = 0);
  void publish(std::uint32_t channel_id, std::uint64_t receive_time_ns, const std::string& text,
               std::uint64_t publisher = 0);
  /// A burst of messages, in order: one lock and one wake-up of the server's thread for all
  /// (a fleet's tick is ~170 samples for 20 robots).
  void publish(std::span<const FoxgloveMessage> messages);
  /// Runs `tick` on the server's thread every `period` (at a fixed rate; a tick that comes late
  /// is not made up), until stop(). The live bridge takes its DDS samples there, so that they are
  /// framed and written in the same wake-up of the same thread, with no hand-over between threads.
  void every(std::chrono::nanoseconds period, std::function<void()> tick);
  /// Clients connected now.
  std::size_t clients() const;
  /// Message frames dropped from full client queues, over every client so far.
  std::uint64_t dropped() const;
  /// Message frames sent (written to a socket), over every client so far.
  std::uint64_t sent() const;
  /// Socket writes made, over every client so far: the frames queued for a client when its
  /// previous write completes go out together, in one write.
  std::uint64_t socket_writes() const;
  /// Ends the thread and closes every connection (the destructor does it too).
  void stop();

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace cotrack::runtime
