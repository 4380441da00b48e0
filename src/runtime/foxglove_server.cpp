#include "cotrack/runtime/foxglove_server.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstring>
#include <functional>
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

/// A session's websocket's next layer: its TCP stream, with writes gathered in memory (outside
/// the anonymous namespace: Session, below, holds one). Beast frames each message and writes it
/// with async_write_some; here that write only appends the bytes to `pending_` and completes
/// without a system call. The bytes leave in one socket write: for a burst of messages (between
/// hold() and async_flush()) once the burst is framed; for a write Beast makes by itself (its
/// handshake answer, a pong, a close frame) at once. One socket write is under way at a time,
/// as Asio requires of a stream; what is appended meanwhile goes in the next. Loopback TCP runs
/// the receiver's side of each write in the writer's system call, so one write per message was
/// most of the server's CPU (docs/viewer.md, "What the server costs").
class GatheringTcpStream {
 public:
  using executor_type = beast::tcp_stream::executor_type;
  explicit GatheringTcpStream(tcp::socket socket) : next_(std::move(socket)) {}

  executor_type get_executor() noexcept { return next_.get_executor(); }
  beast::tcp_stream& next_layer() noexcept { return next_; }
  const beast::tcp_stream& next_layer() const noexcept { return next_; }
  /// Whom each socket write keeps alive until it completes (the session owning this stream),
  /// and what counts the socket writes.
  void set_owner(std::weak_ptr<void> owner, std::atomic<std::uint64_t>* writes) {
    owner_ = std::move(owner);
    writes_ = writes;
  }
  /// Forgets the async_flush() callbacks still waiting (the server is stopping: they would
  /// keep their session alive).
  void abandon() { flushed_.clear(); }

  template <class MutableBufferSequence, class ReadHandler>
  auto async_read_some(const MutableBufferSequence& buffers, ReadHandler&& handler) {
    return next_.async_read_some(buffers, std::forward<ReadHandler>(handler));
  }

  template <class ConstBufferSequence, class WriteHandler>
  auto async_write_some(const ConstBufferSequence& buffers, WriteHandler&& handler) {
    return asio::async_initiate<WriteHandler, void(beast::error_code, std::size_t)>(
        [this](auto h, const ConstBufferSequence& b) {
          std::size_t n = 0;
          const beast::error_code ec = error_;
          if (!ec) {
            for (auto it = asio::buffer_sequence_begin(b); it != asio::buffer_sequence_end(b); ++it) {
              const asio::const_buffer c = *it;
              const auto* p = static_cast<const std::uint8_t*>(c.data());
              pending_.insert(pending_.end(), p, p + c.size());
              n += c.size();
            }
            if (!holding_) write_pending();
          }
          complete_soon([h = std::move(h), ec, n]() mutable { std::move(h)(ec, n); });
        },
        handler, buffers);
  }

  /// Appends wait for async_flush() (a burst being framed).
  void hold() noexcept { holding_ = true; }
  /// Ends a hold and writes what waits; `done` runs once every byte appended so far is
  /// written, or with the error that ended the connection.
  void async_flush(std::function<void(beast::error_code)> done) {
    holding_ = false;
    if (error_ || (!writing_ && pending_.empty())) {
      asio::post(next_.get_executor(), [f = std::move(done), ec = error_] { f(ec); });
      return;
    }
    flushed_.push_back(std::move(done));
    write_pending();
  }

 private:
  void write_pending() {
    if (writing_ || pending_.empty() || error_) return;
    std::shared_ptr<void> keep = owner_.lock();
    if (!keep) return;  // the session is going away
    writing_ = true;
    if (writes_) ++*writes_;
    std::swap(pending_, in_flight_);
    asio::async_write(next_, asio::buffer(in_flight_), [this, keep](beast::error_code ec, std::size_t) {
      writing_ = false;
      in_flight_.clear();  // keeps its capacity for the next write
      if (ec) {
        error_ = ec;
        beast::error_code ignored;
        next_.socket().close(ignored);  // the session's read fails and closes it
      } else if (!holding_ && !pending_.empty()) {
        write_pending();
        return;
      }
      if (ec || pending_.empty())
        for (auto& f : std::exchange(flushed_, {})) f(ec);
    });
  }

  // Completions of appends, run by one posted handler per burst rather than one each: posting
  // each would make Asio poll epoll once per frame (it runs its reactor between handlers).
  // Never run from within the call that started the write, as Asio requires; the posted
  // handler owns what waits, so that stopping the io_context destroys it.
  struct Completion {
    virtual ~Completion() = default;
    virtual void operator()() = 0;
  };
  template <class F>
  struct CompletionOf final : Completion {
    explicit CompletionOf(F fn) : f(std::move(fn)) {}
    void operator()() override { std::move(f)(); }
    F f;
  };
  using Completions = std::deque<std::unique_ptr<Completion>>;

  template <class F>
  void complete_soon(F f) {
    std::shared_ptr<Completions> c = completions_.lock();
    if (!c) {
      c = std::make_shared<Completions>();
      completions_ = c;
      asio::post(next_.get_executor(), [c] {
        while (!c->empty()) {  // what these run may append more: run here too, in order
          const std::unique_ptr<Completion> next = std::move(c->front());
          c->pop_front();
          (*next)();
        }
      });
    }
    c->push_back(std::make_unique<CompletionOf<F>>(std::move(f)));
  }

  beast::tcp_stream next_;
  std::weak_ptr<void> owner_;
  std::vector<std::uint8_t> pending_, in_flight_;
  bool holding_ = false, writing_ = false;
  beast::error_code error_;
  std::vector<std::function<void(beast::error_code)>> flushed_;  // async_flush's, waiting
  std::weak_ptr<Completions> completions_;
  std::atomic<std::uint64_t>* writes_ = nullptr;  // the server's count of socket writes
};

/// Beast's websocket ends a connection through these (found by argument-dependent lookup):
/// what waits is written first (the close frame), then the TCP teardown.
template <class TeardownHandler>
void async_teardown(beast::role_type role, GatheringTcpStream& stream, TeardownHandler&& handler) {
  auto h = std::make_shared<std::decay_t<TeardownHandler>>(std::forward<TeardownHandler>(handler));
  stream.async_flush([role, &stream, h](beast::error_code) {
    beast::websocket::async_teardown(role, stream.next_layer().socket(), std::move(*h));
  });
}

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
  std::atomic<std::uint64_t> writes{0};
  std::uint64_t next_session = 1;

  void accept();
  void remove(const Session* s);  // with the mutex held
};

struct Session : std::enable_shared_from_this<Session> {
  Session(tcp::socket socket, FoxgloveServer::Impl& server)
      : ws(std::move(socket)), server(server), queue(server.options.queue_limit) {}

  websocket::stream<GatheringTcpStream> ws;
  FoxgloveServer::Impl& server;
  beast::flat_buffer buffer;
  http::request<http::string_body> request;
  // Guarded by server.mutex:
  FoxgloveFrameQueue queue;
  std::map<std::uint32_t, std::uint32_t> channel_of;  // subscription id → channel id
  std::vector<std::vector<std::uint32_t>> subscriptions_of;  // channel index → its subscription ids
  bool open = false;
  bool writing = false;
  // The server's thread only: the burst taken from the queue, being framed, then flushed.
  std::deque<FoxgloveFrameQueue::Frame> batch;
  std::uint64_t batch_messages = 0;

  void start() {
    ws.next_layer().set_owner(weak_from_this(), &server.writes);
    subscriptions_of.resize(server.channels.size());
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
      http::async_write(beast::get_lowest_layer(ws), *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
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
        subscriptions_of[server.index_of.at(ch)].push_back(sub);
        for (auto it = server.latched.lower_bound({ch, 0}); it != server.latched.end() && it->first.first == ch; ++it)
          queue.push({false, std::make_shared<const std::vector<std::uint8_t>>(
                                 foxglove_message_data(sub, it->second.time_ns, it->second.payload))});
      }
    } else if (op == "unsubscribe" && j.contains("subscriptionIds") && j["subscriptionIds"].is_array()) {
      for (const json& id : j["subscriptionIds"]) {
        if (!id.is_number_unsigned()) continue;
        const auto at = channel_of.find(id.get<std::uint32_t>());
        if (at == channel_of.end()) continue;
        std::vector<std::uint32_t>& subs = subscriptions_of[server.index_of.at(at->second)];
        subs.erase(std::find(subs.begin(), subs.end(), at->first));
        channel_of.erase(at);
      }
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
  /// frame), framed by Beast one after the other into the stream's memory, and flushed in one
  /// socket write; once that is written, it looks again. A slow client's frames thus wait in
  /// its bounded queue, never in memory of their own.
  void write_next() {
    {
      const std::lock_guard lock(server.mutex);
      if (!open || queue.empty()) {
        writing = false;
        return;
      }
      while (!queue.empty()) batch.push_back(queue.pop());
    }
    batch_messages = 0;
    ws.next_layer().hold();
    frame_next();
  }

  void frame_next() {
    if (batch.empty()) {
      // Weak: the socket write under way keeps the session alive, not the stream's own callback.
      ws.next_layer().async_flush([weak = weak_from_this()](beast::error_code ec) {
        const std::shared_ptr<Session> self = weak.lock();
        if (!self) return;
        if (ec) return self->fail();
        self->server.sent += self->batch_messages;
        self->write_next();
      });
      return;
    }
    const FoxgloveFrameQueue::Frame f = std::move(batch.front());
    batch.pop_front();
    if (!f.text) ++batch_messages;
    ws.text(f.text);
    ws.async_write(asio::buffer(*f.bytes), [self = shared_from_this(), f](beast::error_code ec, std::size_t) {
      if (ec) return self->fail();
      self->frame_next();
    });
  }

  void fail() {
    batch.clear();
    const std::lock_guard lock(server.mutex);
    writing = false;
    close_locked();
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
      s->ws.next_layer().abandon();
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

void FoxgloveServer::publish(std::span<const FoxgloveMessage> messages) {
  Impl& m = *impl_;
  const std::lock_guard lock(m.mutex);
  for (const FoxgloveMessage& msg : messages) {
    const auto at = m.index_of.find(msg.channel_id);
    if (at == m.index_of.end()) continue;
    if (m.channels[at->second].latched)
      m.latched[{msg.channel_id, msg.publisher}] = {msg.receive_time_ns, {msg.payload.begin(), msg.payload.end()}};
    for (const auto& s : m.sessions)
      for (const std::uint32_t sub : s->subscriptions_of[at->second])
        s->queue.push({false, std::make_shared<const std::vector<std::uint8_t>>(
                                  foxglove_message_data(sub, msg.receive_time_ns, msg.payload))});
  }
  // One wake-up of the server's thread for the lot.
  for (const auto& s : m.sessions) s->kick();
}

void FoxgloveServer::publish(std::uint32_t channel_id, std::uint64_t receive_time_ns,
                             std::span<const std::uint8_t> payload, std::uint64_t publisher) {
  const FoxgloveMessage message{channel_id, receive_time_ns, payload, publisher};
  publish(std::span<const FoxgloveMessage>(&message, 1));
}

void FoxgloveServer::publish(std::uint32_t channel_id, std::uint64_t receive_time_ns, const std::string& text,
                             std::uint64_t publisher) {
  publish(channel_id, receive_time_ns,
          std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), publisher);
}

void FoxgloveServer::every(std::chrono::nanoseconds period, std::function<void()> tick) {
  struct Ticker : std::enable_shared_from_this<Ticker> {
    Ticker(asio::io_context& ioc, std::chrono::nanoseconds p, std::function<void()> f)
        : timer(ioc), period(p), tick(std::move(f)) {}
    asio::steady_timer timer;
    std::chrono::nanoseconds period;
    std::function<void()> tick;
    void arm(std::chrono::steady_clock::time_point at) {
      timer.expires_at(at);
      timer.async_wait([self = shared_from_this()](beast::error_code ec) {
        if (ec) return;
        self->tick();
        const auto now = std::chrono::steady_clock::now();
        auto next = self->timer.expiry() + self->period;
        if (next <= now) next = now + self->period;  // late: not made up
        self->arm(next);
      });
    }
  };
  auto t = std::make_shared<Ticker>(impl_->ioc, period, std::move(tick));
  asio::post(impl_->ioc, [t] { t->arm(std::chrono::steady_clock::now() + t->period); });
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

std::uint64_t FoxgloveServer::socket_writes() const { return impl_->writes.load(); }

}  // namespace cotrack::runtime
