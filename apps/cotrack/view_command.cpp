// `cotrack view`: serve a web page that replays run folders, or with --live watches a running
// fleet over the Foxglove WebSocket protocol (docs/viewer.md).

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "commands.hpp"
#include "cotrack/error.hpp"
#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/live_bridge.hpp"
#include "cotrack/runtime/security/policy.hpp"
#include "cotrack/view/http_server.hpp"
#include "cotrack/view/run_catalog.hpp"
#include "dds_args.hpp"
#include "scenario_args.hpp"

namespace cotrack::cli {
namespace {

namespace fs = std::filesystem;

struct ViewArgs {
  std::vector<std::string> paths;
  int port = -1;  // -1: 8080 or the first free port after it
  std::string address = "127.0.0.1";
  std::string web;
  bool open = false;
  // --live
  bool live = false;
  ScenarioArgs scenario;
  DdsArgs dds;
  std::string cmd_vel = "twist";
  int http_port = -1;  // -1: 8080 or the first free port after it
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

void open_in_browser(bool open, const std::string& url) {
  if (!open) return;
  if (on_path("xdg-open"))
    (void)std::system(fmt::format("xdg-open '{}' >/dev/null 2>&1 &", url).c_str());
  else
    fmt::print(stderr, "cotrack view: --open: no xdg-open here; open {} in a browser\n", url);
}

std::string url_host(const std::string& address) {
  return address.find(':') != std::string::npos ? "[" + address + "]" : address;
}

/// --live: the fleet on DDS served over the Foxglove WebSocket (runtime/live_bridge.hpp), and
/// the page, whose live mode is a client of it.
int view_live(const ViewArgs& a) {
  if (!a.paths.empty())
    throw InputError({"DIR", 0, ""}, "--live watches a running fleet and takes no run folder");
  if (a.http_port < -1 || a.http_port > 65535)
    throw InputError({"--http-port", 0, ""}, "expected a port 0..65535");
  const Scenario scenario = load_scenario(a.scenario);
  runtime::LiveBridgeOptions o;
  o.domain = runtime::resolve_domain_id(a.dds.domain);
  o.robot_prefix = runtime::TopicNames(a.dds.robot_prefix).robot_prefix();
  o.cmd_vel = runtime::parse_cmd_vel_type(a.cmd_vel);
  o.security = participant_security(a.dds, runtime::security::kViewEnclave, "cotrack view");
  o.server = {a.address, static_cast<unsigned short>(a.port < 0 ? runtime::kFoxgloveDefaultPort : a.port),
              "cotrack view", 4096, "--port"};
  o.scenario_json = view::scenario_view_json(scenario).dump();
  runtime::LiveBridge bridge(scenario, o);
  const std::string ws = fmt::format("ws://{}:{}", url_host(a.address), bridge.port());
  view::ServerOptions options{.address = a.address,
                              .port = static_cast<unsigned short>(a.http_port < 0 ? 8080 : a.http_port),
                              .next_free = a.http_port < 0,
                              .web_root = find_web_root(a.web),
                              .stop_on_signals = true};
  view::ViewServer server({}, options);
  const std::string url = fmt::format("http://{}:{}/?live={}", url_host(a.address), server.port(), ws);
  fmt::print("cotrack view: {} on DDS domain {}, live at {} (Foxglove WebSocket: {})  (Ctrl-C stops)\n",
             scenario.name, o.domain, url, ws);
  std::fflush(stdout);
  open_in_browser(a.open, url);
  server.run();
  bridge.stop();
  const runtime::LiveBridgeStats st = bridge.stats();
  fmt::print("cotrack view: {} samples forwarded, {} formation-error samples, {} alarms; {} frames sent, {} dropped "
             "from full client queues\n",
             st.samples, st.errors, st.events, st.sent, st.dropped);
  return 0;
}

int view(const ViewArgs& a) {
  if (a.port < -1 || a.port > 65535) throw InputError({"--port", 0, "--port"}, "expected a port 0..65535");
  if (a.live) return view_live(a);
  if (a.paths.empty()) throw InputError({"DIR", 0, ""}, "expected run folders to replay, or --live");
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
  const std::string url = fmt::format("http://{}:{}/", url_host(a.address), server.port());
  fmt::print("cotrack view: {} run{} at {}  (Ctrl-C stops)\n", count, count == 1 ? "" : "s", url);
  std::fflush(stdout);
  open_in_browser(a.open, url);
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
      "With --live it watches a running fleet instead: it joins the DDS domain, serves every topic\n"
      "of the fleet over the Foxglove WebSocket protocol (foxglove.websocket.v1, on --port, 8765 by\n"
      "default: Foxglove and Lichtblick connect to it as to ROS 2's foxglove_bridge) with the\n"
      "formation errors and the monitor's alarms as JSON channels, and serves the page, whose\n"
      "live mode is a client of that same WebSocket and draws the robots as they move.\n\n"
      "Examples:\n"
      "  cotrack run --out out/paper && cotrack view out/paper\n"
      "  cotrack view out/paper out/paper-T0.1 --open\n"
      "  cotrack view big-fleet --port 9000\n"
      "  cotrack view --live --domain 7 --scenario scenarios/chain20.yaml   # then cotrack launch ... --domain 7");
  cmd->add_option("DIR", args->paths, "Run folders (cotrack run, launch, fleet, compare) or sweep CSV files");
  cmd->add_option("--port", args->port,
                  "Port to serve on (default 8080, or the first free one after it); with --live the\n"
                  "Foxglove WebSocket's port (default 8765, Foxglove's usual; 0 lets the system pick)");
  cmd->add_option("--address", args->address, "Address to bind (default 127.0.0.1, this machine only)");
  cmd->add_option("--web", args->web, "Folder of the built web files (default: found next to the executable)")
      ->type_name("DIR");
  cmd->add_flag("--open", args->open, "Open the page in the desktop's browser (xdg-open), where there is one");
  cmd->add_flag("--live", args->live,
                "Watch a running fleet (cotrack launch, or any fleet on the scenario's topics) instead of\n"
                "replaying folders: Foxglove WebSocket on --port, the page on --http-port");
  cmd->add_option("--scenario", args->scenario.path,
                  "--live: the fleet's scenario (robots, offsets, graph, T0) for the formation errors and the\n"
                  "drawing (default: the paper's example)")
      ->type_name("FILE");
  cmd->add_option("--set", args->scenario.sets, "--live: override a key of --scenario (repeatable)")
      ->type_name("KEY=VALUE");
  cmd->add_option("--cmd-vel", args->cmd_vel, "--live: the robots' cmd_vel type, twist (default) or twist-stamped")
      ->type_name("TYPE");
  cmd->add_option("--http-port", args->http_port,
                  "--live: the page's port (default 8080, or the first free one after it; 0 lets the system pick)")
      ->type_name("PORT");
  add_dds_options(cmd, args->dds);
  return [args] { return view(*args); };
}

}  // namespace cotrack::cli
