#pragma once
// The HTTP server of `cotrack view` (Boost.Beast over Asio, one thread): it serves the
// viewer's built web files, the runs' metadata as JSON and the runs' files, streamed from
// disk — nothing else. Every path it answers is in an allow-list fixed at start (the web
// folder's files, each run's ServedFile list), so no request can reach a file outside them,
// whatever dots, slashes or percent-escapes it holds. Bound to 127.0.0.1 by default, it also
// refuses a Host header that is not a loopback name (a page elsewhere cannot read it
// through DNS rebinding).
//
//   GET /                          web/index.html
//   GET /NAME                      a file of the web folder (viewer.js, viewer.css, …)
//   GET /api/runs                  runs_json (run_catalog.hpp)
//   GET /api/runs/ID/files/NAME    a run's file, streamed (CSV, JSON, YAML, PNG)

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <string>
#include <vector>

#include "cotrack/view/run_catalog.hpp"

namespace cotrack::view {

struct ServerOptions {
  std::string address = "127.0.0.1";
  /// The port to bind; 0 takes one the system picks.
  unsigned short port = 8080;
  /// If `port` is taken, try the next ones (up to 20) instead of failing.
  bool next_free = false;
  /// The viewer's built files (index.html, viewer.js, …).
  std::filesystem::path web_root;
  /// Stop on SIGINT or SIGTERM (the command line); tests stop it with stop().
  bool stop_on_signals = false;
};

class ViewServer {
 public:
  /// Binds and listens. InputError (key "--port") if the address cannot be bound, (key
  /// "--web") if web_root has no index.html.
  ViewServer(std::vector<ViewRun> runs, ServerOptions options);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  /// The port bound (the one picked when options.port was 0 or taken).
  unsigned short port() const;
  /// Serves until stop() (or a signal, with stop_on_signals).
  void run();
  /// Thread-safe: makes run() return.
  void stop();

  struct Impl;  // Beast's types stay in http_server.cpp

 private:
  std::unique_ptr<Impl> impl_;
};

/// "/a%20b/c" → "/a b/c"; nullopt on a malformed escape or an escaped NUL.
std::optional<std::string> percent_decode(std::string_view text);

}  // namespace cotrack::view
