#include "cotrack/view/http_server.hpp"

#include <fmt/format.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/version.hpp>
#include <map>
#include <optional>

#include "cotrack/error.hpp"

namespace cotrack::view {

namespace fs = std::filesystem;
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

std::optional<std::string> percent_decode(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    if (i + 2 >= text.size()) return std::nullopt;
    const int hi = hex(text[i + 1]), lo = hex(text[i + 2]);
    if (hi < 0 || lo < 0) return std::nullopt;
    const char c = static_cast<char>(hi * 16 + lo);
    if (c == '\0') return std::nullopt;
    out += c;
    i += 2;
  }
  return out;
}

namespace {

std::string_view content_type(const fs::path& path) {
  static const std::map<std::string, std::string_view> types = {
      {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},   {".json", "application/json"},
      {".csv", "text/csv; charset=utf-8"},   {".yaml", "text/yaml; charset=utf-8"},
      {".txt", "text/plain; charset=utf-8"}, {".log", "text/plain; charset=utf-8"},
      {".png", "image/png"},                 {".svg", "image/svg+xml"},
      {".gif", "image/gif"},                 {".map", "application/json"}};
  const auto it = types.find(path.extension().string());
  return it == types.end() ? std::string_view("application/octet-stream") : it->second;
}

/// The web folder's regular files by their path relative to it ("viewer.js", "assets/x.css").
std::map<std::string, fs::path> web_files(const fs::path& root) {
  std::map<std::string, fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const fs::file_status st = fs::symlink_status(it->path(), ec);
    if (ec || !fs::is_regular_file(st)) continue;
    files.emplace(fs::relative(it->path(), root).generic_string(), it->path());
  }
  return files;
}

/// Host names a page served from this machine's loopback uses.
bool loopback_host(std::string_view host) {
  if (host.empty()) return true;  // HTTP/1.0 without Host
  std::string_view name = host;
  if (name.front() == '[') {
    const std::size_t close = name.find(']');
    if (close == std::string_view::npos) return false;
    name = name.substr(0, close + 1);
  } else if (const std::size_t colon = name.rfind(':'); colon != std::string_view::npos) {
    name = name.substr(0, colon);
  }
  return name == "127.0.0.1" || name == "localhost" || name == "[::1]";
}

}  // namespace

struct ViewServer::Impl {
  std::vector<ViewRun> runs;
  ServerOptions options;
  std::map<std::string, fs::path> web;
  std::string runs_body;
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  std::optional<asio::signal_set> signals;

  struct Answer {
    http::status status = http::status::ok;
    std::string body;        ///< used when `file` is empty
    std::string_view type = "text/plain; charset=utf-8";
    fs::path file;
    bool no_store = false;
  };
  static Answer text(http::status status, std::string body) {
    Answer a;
    a.status = status;
    a.body = std::move(body);
    return a;
  }

  Answer route(const http::request<http::empty_body>& req) const {
    if (req.method() != http::verb::get && req.method() != http::verb::head)
      return text(http::status::method_not_allowed, "only GET and HEAD\n");
    const beast::string_view host = req[http::field::host];
    if (options.address == "127.0.0.1" && !loopback_host(std::string_view(host.data(), host.size())))
      return text(http::status::forbidden, "not a loopback host name\n");
    std::string_view target(req.target().data(), req.target().size());
    if (const std::size_t q = target.find_first_of("?#"); q != std::string_view::npos) target = target.substr(0, q);
    const std::optional<std::string> decoded = percent_decode(target);
    if (!decoded || decoded->empty() || decoded->front() != '/') return text(http::status::bad_request, "bad path\n");
    const std::string path = decoded->substr(1);
    if (path.empty()) return file_answer(web.at("index.html"));
    if (path == "api/runs") {
      Answer a = text(http::status::ok, runs_body);
      a.type = "application/json";
      a.no_store = true;
      return a;
    }
    constexpr std::string_view prefix = "api/runs/";
    if (path.compare(0, prefix.size(), prefix) == 0) {
      // ID/files/NAME, NAME without a folder part: looked up in the run's list, never joined.
      const std::string rest = path.substr(prefix.size());
      const std::size_t slash = rest.find('/');
      constexpr std::string_view files = "/files/";
      if (slash != std::string::npos && rest.compare(slash, files.size(), files) == 0) {
        const std::string id = rest.substr(0, slash);
        const std::string name = rest.substr(slash + files.size());
        for (const ViewRun& r : runs)
          if (r.id == id)
            if (const ServedFile* f = r.file(name)) {
              Answer a = file_answer(f->path);
              a.no_store = true;
              return a;
            }
      }
      return text(http::status::not_found, "no such run file\n");
    }
    if (const auto it = web.find(path); it != web.end()) return file_answer(it->second);
    return text(http::status::not_found, "not found\n");
  }

  static Answer file_answer(const fs::path& p) {
    Answer a;
    a.type = content_type(p);
    a.file = p;
    return a;
  }
};

namespace {

/// One connection: read a request, answer, until the client closes or 60 s of silence.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, const ViewServer::Impl& server) : stream_(std::move(socket)), server_(server) {}
  void start() { read(); }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(16 * 1024);
    parser_->body_limit(1024);
    stream_.expires_after(std::chrono::seconds(60));
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) return close();
    const http::request<http::empty_body>& req = parser_->get();
    ViewServer::Impl::Answer a = server_.route(req);
    const bool keep = req.keep_alive();
    const bool head = req.method() == http::verb::head;
    if (!a.file.empty()) {
      http::file_body::value_type body;
      beast::error_code open_ec;
      body.open(a.file.c_str(), beast::file_mode::scan, open_ec);
      if (!open_ec) {
        auto res = std::make_shared<http::response<http::file_body>>(
            std::piecewise_construct, std::make_tuple(std::move(body)), std::make_tuple(http::status::ok, req.version()));
        decorate(*res, a, keep);
        res->prepare_payload();
        return send(res, head);
      }
      a = ViewServer::Impl::text(http::status::not_found, "cannot open the file\n");
    }
    auto res = std::make_shared<http::response<http::string_body>>(a.status, req.version());
    res->body() = std::move(a.body);
    decorate(*res, a, keep);
    res->prepare_payload();
    send(res, head);
  }

  template <class Response>
  static void decorate(Response& res, const ViewServer::Impl::Answer& a, bool keep) {
    res.set(http::field::server, "cotrack-view");
    res.set(http::field::content_type, beast::string_view(a.type.data(), a.type.size()));
    res.set("X-Content-Type-Options", "nosniff");
    if (a.no_store) res.set(http::field::cache_control, "no-store");
    res.keep_alive(keep);
  }

  template <class Response>
  void send(const std::shared_ptr<Response>& res, bool head) {
    stream_.expires_after(std::chrono::seconds(600));  // a large CSV on a slow page
    auto done = [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec || !res->keep_alive()) return self->close();
      self->read();
    };
    if (head) {
      auto serializer = std::make_shared<http::response_serializer<typename Response::body_type>>(*res);
      http::async_write_header(stream_, *serializer,
                               [serializer, done](beast::error_code ec, std::size_t n) { done(ec, n); });
    } else {
      http::async_write(stream_, *res, done);
    }
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  beast::tcp_stream stream_;
  const ViewServer::Impl& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::empty_body>> parser_;
};

void accept(ViewServer::Impl& server) {
  server.acceptor.async_accept(asio::make_strand(server.io), [&server](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (!ec) std::make_shared<Session>(std::move(socket), server)->start();
    accept(server);
  });
}

}  // namespace

ViewServer::ViewServer(std::vector<ViewRun> runs, ServerOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->runs = std::move(runs);
  impl_->options = std::move(options);
  const ServerOptions& o = impl_->options;
  impl_->web = web_files(o.web_root);
  if (!impl_->web.count("index.html"))
    throw InputError({o.web_root.string(), 0, "--web"},
                     "the viewer's web files are not there (no index.html): build them with Node and npm present "
                     "(docs/viewer.md), or name their folder with --web");
  impl_->runs_body = runs_json(impl_->runs).dump();

  beast::error_code ec;
  const asio::ip::address address = asio::ip::make_address(o.address, ec);
  if (ec) throw InputError({"--address", 0, "--address"}, "not an IP address: " + o.address);
  const int tries = o.next_free && o.port != 0 ? 20 : 1;
  for (int k = 0; k < tries; ++k) {
    const tcp::endpoint endpoint(address, static_cast<unsigned short>(o.port + k));
    impl_->acceptor.close(ec);
    impl_->acceptor.open(endpoint.protocol(), ec);
    if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) impl_->acceptor.bind(endpoint, ec);
    if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
    if (!ec) break;
  }
  if (ec)
    throw InputError({"--port", 0, "--port"},
                     fmt::format("cannot listen on {}:{}{}: {}", o.address, o.port,
                                 tries > 1 ? fmt::format(" nor the {} ports after it", tries - 1) : "", ec.message()));
  if (o.stop_on_signals) {
    impl_->signals.emplace(impl_->io, SIGINT, SIGTERM);
    impl_->signals->async_wait([this](beast::error_code, int) { impl_->io.stop(); });
  }
  accept(*impl_);
}

ViewServer::~ViewServer() = default;

unsigned short ViewServer::port() const { return impl_->acceptor.local_endpoint().port(); }

void ViewServer::run() { impl_->io.run(); }

void ViewServer::stop() {
  asio::post(impl_->io, [this] { impl_->io.stop(); });
}

}  // namespace cotrack::view
