// `cotrack view`: serve a web page that replays run folders (docs/viewer.md).

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "commands.hpp"
#include "cotrack/error.hpp"
#include "cotrack/view/http_server.hpp"
#include "cotrack/view/run_catalog.hpp"

namespace cotrack::cli {
namespace {

namespace fs = std::filesystem;

struct ViewArgs {
  std::vector<std::string> paths;
  int port = -1;  // -1: 8080 or the first free port after it
  std::string address = "127.0.0.1";
  std::string web;
  bool open = false;
};

/// The built web files: --web, else next to the executable (the build tree's web/), else
/// where an install puts them (../share/cotrack/web).
fs::path find_web_root(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "web";
  for (const fs::path& p : {exe.parent_path() / "web", exe.parent_path().parent_path() / "share" / "cotrack" / "web"})
    if (fs::exists(p / "index.html", ec)) return p;
  return exe.parent_path() / "web";
}

bool on_path(const char* program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string_view rest(path);
  while (!rest.empty()) {
    const std::size_t colon = rest.find(':');
    const fs::path dir(std::string(rest.substr(0, colon)));
    if (::access((dir / program).c_str(), X_OK) == 0) return true;
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return false;
}

int view(const ViewArgs& a) {
  if (a.port < -1 || a.port > 65535) throw InputError({"--port", 0, "--port"}, "expected a port 0..65535");
  std::vector<fs::path> paths(a.paths.begin(), a.paths.end());
  std::vector<view::ViewRun> runs = view::catalog_runs(paths);
  for (const view::ViewRun& r : runs)
    for (const auto& note : r.meta["notes"]) fmt::print(stderr, "cotrack view: {}: {}\n", r.label, note.get<std::string>());
  const std::size_t count = runs.size();
  view::ServerOptions options{.address = a.address,
                              .port = static_cast<unsigned short>(a.port < 0 ? 8080 : a.port),
                              .next_free = a.port < 0,
                              .web_root = find_web_root(a.web),
                              .stop_on_signals = true};
  view::ViewServer server(std::move(runs), options);
  const std::string host = a.address.find(':') != std::string::npos ? "[" + a.address + "]" : a.address;
  const std::string url = fmt::format("http://{}:{}/", host, server.port());
  fmt::print("cotrack view: {} run{} at {}  (Ctrl-C stops)\n", count, count == 1 ? "" : "s", url);
  std::fflush(stdout);
  if (a.open) {
    if (on_path("xdg-open"))
      (void)std::system(fmt::format("xdg-open '{}' >/dev/null 2>&1 &", url).c_str());
    else
      fmt::print(stderr, "cotrack view: --open: no xdg-open here; open {} in a browser\n", url);
  }
  server.run();
  return 0;
}

}  // namespace

Action add_view_command(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Serve a page on this machine that replays runs: the formation from above (bodies, headings,\n"
      "trails, the leader's path, the graph's edges, the formation polygon), a time slider, the\n"
      "error curves and the summary; several runs overlaid. Everything it needs is built in; it\n"
      "fetches nothing from the network (docs/viewer.md).\n\n"
      "Examples:\n"
      "  cotrack run --out out/paper && cotrack view out/paper\n"
      "  cotrack view out/paper out/paper-T0.1 --open\n"
      "  cotrack view big-fleet --port 9000");
  cmd->add_option("DIR", args->paths,
                  "Run folders (cotrack run, launch, fleet, compare) or sweep CSV files")
      ->required();
  cmd->add_option("--port", args->port, "Port to serve on (default 8080, or the first free one after it)");
  cmd->add_option("--address", args->address, "Address to bind (default 127.0.0.1, this machine only)");
  cmd->add_option("--web", args->web, "Folder of the built web files (default: found next to the executable)")
      ->type_name("DIR");
  cmd->add_flag("--open", args->open, "Open the page in the desktop's browser (xdg-open), where there is one");
  return [args] { return view(*args); };
}

}  // namespace cotrack::cli
