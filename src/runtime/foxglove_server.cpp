#include "cotrack/runtime/foxglove_server.hpp"

#include <fmt/format.h>

#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstring>
#include <map>
#include <mutex>
#include <random>
#include <thread>
#include <unistd.h>

#include "cotrack/error.hpp"

namespace cotrack::runtime {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

json foxglove_server_info(const std::string& name, const std::string& session_id) {
  return {{"op", "serverInfo"},     {"name", name},     {"capabilities", json::array()},
          {"supportedEncodings", json::array()}, {"metadata", json::object()}, {"sessionId", session_id}};
}

json foxglove_advertise(const std::vector<FoxgloveChannel>& channels) {
  json list = json::array();
  for (const FoxgloveChannel& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return {{"op", "advertise"}, {"channels", std::move(list)}};
}

json foxglove_status(int level, const std::string& message) {
  return {{"op", "status"}, {"level", level}, {"message", message}};
}

std::vector<std::uint8_t> foxglove_message_data(std::uint32_t subscription_id, std::uint64_t receive_time_ns,
                                                std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> out(1 + 4 + 8 + payload.size());
  out[0] = 0x01;
  for (int b = 0; b < 4; ++b) out[1 + b] = static_cast<std::uint8_t>(subscription_id >> (8 * b));
  for (int b = 0; b < 8; ++b) out[5 + b] = static_cast<std::uint8_t>(receive_time_ns >> (8 * b));
  if (!payload.empty()) std::memcpy(out.data() + 13, payload.data(), payload.size());
  return out;
}

void FoxgloveFrameQueue::push(Frame f) {
  if (!f.text) {
    if (binary_ >= limit_) {
      for (auto it = frames_.begin(); it != frames_.end(); ++it)
        if (!it->text) {
          frames_.erase(it);
          --binary_;
          ++dropped_;
          break;
        }
    }
    ++binary_;
  }
  frames_.push_back(std::move(f));
}

FoxgloveFrameQueue::Frame FoxgloveFrameQueue::pop() {
  Frame f = std::move(frames_.front());
  frames_.pop_front();
  if (!f.text) --binary_;
  return f;
}

namespace {

std::shared_ptr<const std::vector<std::uint8_t>> text_bytes(const json& j) {
  const std::string s = j.dump();
  return std::make_shared<const std::vector<std::uint8_t>>(s.begin(), s.end());
}

/// Whether a Sec-WebSocket-Protocol list ("a, b") names the protocol.
bool offers_subprotocol(std::string_view list) {
  while (!list.empty()) {
    const std::size_t comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    if (item == kFoxgloveSubprotocol) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

struct Latched {
  std::uint64_t time_ns = 0;
  std::vector<std::uint8_t> payload;
};

}  // namespace

struct Session;

struct FoxgloveServer::Impl {
  FoxgloveServerOptions options;
  std::vector<FoxgloveChannel> channels;
  std::map<std::uint32_t, std::size_t> index_of;  // channel id → position
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  std::once_flag stopped;

  mutable std::mutex mutex;  // guards what follows and every Session's queue, subscriptions, flags
  std::vector<std::shared_ptr<Session>> sessions;
  std::map<std::pair<std::uint32_t, std::uint64_t>, Latched> latched;  // (channel, publisher) → newest
  std::uint64_t dropped_closed = 0;  // by sessions that have ended
  std::atomic<std::uint64_t> sent{0};
  std::uint64_t next_session = 1;

  void accept();
  void remove(const Session* s);  // with the mutex held
};

struct Session : std::enable_shared_from_this<Session> {
  Session(tcp::socket socket, FoxgloveServer::Impl& server)
      : ws(std::move(socket)), server(server), queue(server.options.queue_limit) {}

  websocket::stream<beast::tcp_stream> ws;
  FoxgloveServer::Impl& server;
  beast::flat_buffer buffer;
  http::request<http::string_body> request;
  // Guarded by server.mutex:
  FoxgloveFrameQueue queue;
  std::map<std::uint32_t, std::uint32_t> channel_of;  // subscription id → channel id
  bool open = false;
  bool writing = false;
  std::deque<FoxgloveFrameQueue::Frame> batch;  // taken from the queue, being written (the server's thread only)

  void start() {
    beast::get_lowest_layer(ws).expires_after(std::chrono::seconds(30));
    http::async_read(ws.next_layer(), buffer, request,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  void on_request(beast::error_code ec) {
    if (ec) return;
    const auto offered = request[http::field::sec_websocket_protocol];
    if (!websocket::is_upgrade(request) || !offers_subprotocol(std::string_view(offered.data(), offered.size()))) {
      auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request, request.version());
      res->set(http::field::content_type, "text/plain");
      res->body() = std::string("a Foxglove WebSocket server: connect with the subprotocol ") + kFoxgloveSubprotocol + "\n";
      res->keep_alive(false);
      res->prepare_payload();
      http::async_write(ws.next_layer(), *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
        beast::error_code ignored;
        beast::get_lowest_layer(self->ws).socket().shutdown(tcp::socket::shutdown_both, ignored);
      });
      return;
    }
    beast::get_lowest_layer(ws).expires_never();
    ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kFoxgloveSubprotocol);
      res.set(http::field::server, "cotrack");
    }));
    ws.read_message_max(1 << 20);
    ws.async_accept(request, [self = shared_from_this()](beast::error_code e) { self->on_accept(e); });
  }

  void on_accept(beast::error_code ec) {
    if (ec) return;
    {
      const std::lock_guard lock(server.mutex);
      open = true;
      const std::string id = fmt::format("{}-{}", ::getpid(), server.next_session++);
      queue.push({true, text_bytes(foxglove_server_info(server.options.name, id))});
      queue.push({true, text_bytes(foxglove_advertise(server.channels))});
      server.sessions.push_back(shared_from_this());
      kick();
    }
    read();
  }

  void read() {
    ws.async_read(buffer, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      const std::lock_guard lock(server.mutex);
      close_locked();
      return;
    }
    const std::string text = beast::buffers_to_string(buffer.data());
    buffer.consume(buffer.size());
    {
      const std::lock_guard lock(server.mutex);
      if (ws.got_text()) handle(text);
      else queue.push({true, text_bytes(foxglove_status(1, "binary client messages are not supported"))});
      kick();
    }
    read();
  }

  /// A client's JSON operation (with the mutex held).
  void handle(const std::string& text) {
    const json j = json::parse(text, nullptr, false);
    const std::string op = j.is_object() && j.contains("op") && j["op"].is_string() ? j["op"].get<std::string>() : "";
    auto warn = [&](const std::string& m) { queue.push({true, text_bytes(foxglove_status(1, m))}); };
    if (op == "subscribe" && j.contains("subscriptions") && j["subscriptions"].is_array()) {
      for (const json& s : j["subscriptions"]) {
        if (!s.is_object() || !s.contains("id") || !s["id"].is_number_unsigned() || !s.contains("channelId") ||
            !s["channelId"].is_number_unsigned()) {
          warn("subscribe: expected {id, channelId} with unsigned integers");
          continue;
        }
        const auto sub = s["id"].get<std::uint32_t>();
        const auto ch = s["channelId"].get<std::uint32_t>();
        if (!server.index_of.count(ch)) {
          warn(fmt::format("subscribe: no channel {}", ch));
          continue;
        }
        if (channel_of.count(sub)) {
          warn(fmt::format("subscribe: subscription id {} is in use", sub));
          continue;
        }
        channel_of[sub] = ch;
        for (auto it = server.latched.lower_bound({ch, 0}); it != server.latched.end() && it->first.first == ch; ++it)
          queue.push({false, std::make_shared<const std::vector<std::uint8_t>>(
                                 foxglove_message_data(sub, it->second.time_ns, it->second.payload))});
      }
    } else if (op == "unsubscribe" && j.contains("subscriptionIds") && j["subscriptionIds"].is_array()) {
      for (const json& id : j["subscriptionIds"])
        if (id.is_number_unsigned()) channel_of.erase(id.get<std::uint32_t>());
    } else {
      warn(op.empty() ? "expected a JSON object with an op" : fmt::format("unsupported op '{}'", op));
    }
  }

  /// Starts writing if frames wait and no write is under way (with the mutex held).
  void kick() {
    if (!open || writing || queue.empty()) return;
    writing = true;
    asio::post(ws.get_executor(), [self = shared_from_this()] { self->write_next(); });
  }

  /// Writes what waits: every frame queued is taken at once (one lock for a burst, not one per
  /// frame), then written one after the other; then it looks again.
  void write_next() {
    if (batch.empty()) {
      const std::lock_guard lock(server.mutex);
      if (!open || queue.empty()) {
        writing = false;
        return;
      }
      while (!queue.empty()) batch.push_back(queue.pop());
    }
    const FoxgloveFrameQueue::Frame f = std::move(batch.front());
    batch.pop_front();
    ws.text(f.text);
    ws.async_write(asio::buffer(*f.bytes), [self = shared_from_this(), f](beast::error_code ec, std::size_t) {
      if (ec) {
        const std::lock_guard lock(self->server.mutex);
        self->writing = false;
        self->close_locked();
        return;
      }
      if (!f.text) ++self->server.sent;
      self->write_next();
    });
  }

  void close_locked() {
    if (!open) return;
    open = false;
    server.remove(this);
  }
};

void FoxgloveServer::Impl::remove(const Session* s) {
  for (auto it = sessions.begin(); it != sessions.end(); ++it)
    if (it->get() == s) {
      dropped_closed += (*it)->queue.dropped();
      sessions.erase(it);
      return;
    }
}

void FoxgloveServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // closed: stopping
    // Each message is a frame of its own, written at once: no Nagle delay (40 ms with the
    // peer's delayed ACK) between a small frame and the next.
    beast::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);
    std::make_shared<Session>(std::move(socket), *this)->start();
    accept();
  });
}

FoxgloveServer::FoxgloveServer(std::vector<FoxgloveChannel> channels, FoxgloveServerOptions options)
    : impl_(std::make_shared<Impl>()) {
  Impl& m = *impl_;
  m.options = std::move(options);
  m.channels = std::move(channels);
  for (std::size_t i = 0; i < m.channels.size(); ++i) m.index_of[m.channels[i].id] = i;
  beast::error_code ec;
  const asio::ip::address address = asio::ip::make_address(m.options.address, ec);
  if (ec) throw InputError({"--address", 0, ""}, fmt::format("'{}' is not an IP address", m.options.address));
  const tcp::endpoint endpoint(address, m.options.port);
  m.acceptor.open(endpoint.protocol(), ec);
  if (!ec) m.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(endpoint, ec);
  if (!ec) m.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw InputError({m.options.key, 0, ""},
                     fmt::format("cannot serve the Foxglove WebSocket on {}:{}: {}", m.options.address, m.options.port,
                                 ec.message()));
  m.accept();
  m.thread = std::thread([&m] { m.ioc.run(); });
}

FoxgloveServer::~FoxgloveServer() { stop(); }

void FoxgloveServer::stop() {
  Impl& m = *impl_;
  std::call_once(m.stopped, [&m] {
    m.ioc.stop();
    if (m.thread.joinable()) m.thread.join();
    const std::lock_guard lock(m.mutex);
    for (const auto& s : m.sessions) {
      s->open = false;
      m.dropped_closed += s->queue.dropped();
    }
    m.sessions.clear();
  });
}

unsigned short FoxgloveServer::port() const noexcept {
  beast::error_code ec;
  const tcp::endpoint e = impl_->acceptor.local_endpoint(ec);
  return ec ? 0 : e.port();
}

const std::vector<FoxgloveChannel>& FoxgloveServer::channels() const noexcept { return impl_->channels; }

void FoxgloveServer::publish(std::uint32_t channel_id, std::uint64_t receive_time_ns,
                             std::span<const std::uint8_t> payload, std::uint64_t publisher) {
  Impl& m = *impl_;
  const auto at = m.index_of.find(channel_id);
  if (at == m.index_of.end()) return;
  const std::lock_guard lock(m.mutex);
  if (m.channels[at->second].latched)
    m.latched[{channel_id, publisher}] = {receive_time_ns, {payload.begin(), payload.end()}};
  for (const auto& s : m.sessions)
    for (const auto& [sub, ch] : s->channel_of)
      if (ch == channel_id) {
        s->queue.push({false, std::make_shared<const std::vector<std::uint8_t>>(
                                  foxglove_message_data(sub, receive_time_ns, payload))});
        s->kick();
      }
}

void FoxgloveServer::publish(std::uint32_t channel_id, std::uint64_t receive_time_ns, const std::string& text,
                             std::uint64_t publisher) {
  publish(channel_id, receive_time_ns,
          std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), publisher);
}

std::size_t FoxgloveServer::clients() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->sessions.size();
}

std::uint64_t FoxgloveServer::dropped() const {
  const std::lock_guard lock(impl_->mutex);
  std::uint64_t n = impl_->dropped_closed;
  for (const auto& s : impl_->sessions) n += s->queue.dropped();
  return n;
}

std::uint64_t FoxgloveServer::sent() const { return impl_->sent.load(); }

}  // namespace cotrack::runtime
