// `cotrack launch`: the leader, the plant and one node per robot on this machine, like
// `ros2 launch`; it records the odometry it hears and writes the outputs of `cotrack run`.
//
// Timing: everything runs on the fleet's clock (system, or rt/clock under --sim-time); the
// launch ends when that clock passes --duration or stands still for --clock-timeout seconds
// of wall time. It stops every process it started on exit, on Ctrl-C and when any of them
// fails (runtime/supervisor.hpp: by pid, bounded waits, PR_SET_PDEATHSIG for the case it dies).

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/io/staged_directory.hpp"
#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/node_process.hpp"
#include "cotrack/runtime/plant.hpp"
#include "cotrack/runtime/stop.hpp"
#include "cotrack/runtime/supervisor.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "control_thread_args.hpp"
#include "dds_args.hpp"

namespace cotrack::cli {
namespace {

namespace fs = std::filesystem;

struct LaunchArgs {
  ScenarioArgs scenario;
  DdsArgs dds;
  std::string out;
  double duration = std::numeric_limits<double>::quiet_NaN();
  bool sim_time = false;
  bool no_plant = false;
  std::string cmd_vel = "twist";
  double rate = 50.0;
  double loss = 0.0;
  std::uint64_t seed = 0;
  double clock_timeout = 5.0;
  double real_time_factor = 1.0;
  bool paced = false;
  double origin_wait = 30.0;
  ControlThreadArgs control;        // each node's and the leader's control threads
  int nodes_per_process = 1;        // robots' controllers hosted by one node process
  std::optional<double> odom_lead;  // the plant's --odom-lead (its default when absent)
  std::vector<std::string> kill_nodes, restart_nodes;  // ROBOT@T
};

/// A planned fault: robot's node killed (or restarted) once the fleet's clock passes t_s.
struct Fault {
  int robot;
  double t_s;
  bool restart;
  bool done = false;
};

/// "3@10.5" → robot 3 at 10.5 s (InputError naming `option` otherwise).
Fault parse_fault(const std::string& text, const char* option, int num_robots, bool restart) {
  const auto at = text.find('@');
  int robot = 0;
  double t = NAN;
  try {
    std::size_t used = 0;
    if (at != std::string::npos) {
      robot = std::stoi(text.substr(0, at), &used);
      if (used != at) robot = 0;
      const std::string ts = text.substr(at + 1);
      t = std::stod(ts, &used);
      if (used != ts.size()) t = NAN;
    }
  } catch (const std::exception&) {
    robot = 0;
  }
  if (robot < 1 || robot > num_robots || !(t >= 0) || !std::isfinite(t))
    throw InputError({option, 0, ""}, fmt::format("expected ROBOT@SECONDS with a robot in 1..{} and seconds ≥ 0, got '{}'",
                                                  num_robots, text));
  return {robot, t, restart};
}

std::vector<Fault> parse_faults(const LaunchArgs& a, int num_robots) {
  std::vector<Fault> faults;
  for (const std::string& k : a.kill_nodes) faults.push_back(parse_fault(k, "--kill-node", num_robots, false));
  for (const std::string& r : a.restart_nodes) {
    const Fault f = parse_fault(r, "--restart-node", num_robots, true);
    const bool killed_before = std::any_of(faults.begin(), faults.end(),
                                           [&](const Fault& k) { return !k.restart && k.robot == f.robot && k.t_s < f.t_s; });
    if (!killed_before)
      throw InputError({"--restart-node", 0, ""},
                       fmt::format("robot {}'s node is restarted at {} s but not killed before (--kill-node)", f.robot, f.t_s));
    faults.push_back(f);
  }
  std::sort(faults.begin(), faults.end(), [](const Fault& x, const Fault& y) { return x.t_s < y.t_s; });
  return faults;
}

struct Heard {
  double t;
  Pose pose;
  Velocity u;
};

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the cotrack executable (/proc/self/exe)");
  return p.string();
}

/// The pose heard at t: the message stamped t, or linear between the two around it.
std::optional<Heard> at(const std::vector<Heard>& h, double t) {
  auto it = std::lower_bound(h.begin(), h.end(), t, [](const Heard& a, double x) { return a.t < x - 1e-6; });
  if (it == h.end()) return std::nullopt;
  if (std::abs(it->t - t) <= 1e-6) return *it;
  if (it == h.begin()) return std::nullopt;
  const Heard& a = *(it - 1);
  const Heard& b = *it;
  const double f = (t - a.t) / (b.t - a.t);
  auto mix = [f](double x, double y) { return x + f * (y - x); };
  return Heard{t, {mix(a.pose.x, b.pose.x), mix(a.pose.y, b.pose.y), mix(a.pose.theta, b.pose.theta)}, a.u};
}

int run(const LaunchArgs& a) {
  const Scenario s = load_scenario(a.scenario);
  refuse_continuous_with_imperfections(s);
  refuse_off_network_laws(s, "launch");
  if (a.out.empty()) throw InputError({"--out", 0, ""}, "an output folder is required");
  const double duration = std::isnan(a.duration) ? s.simulation.t_final_s : a.duration;
  if (!(duration > 0) || !std::isfinite(duration)) throw InputError({"--duration", 0, ""}, "expected positive seconds");
  if (!(a.clock_timeout > 0)) throw InputError({"--clock-timeout", 0, ""}, "expected positive seconds");
  if (!(a.real_time_factor >= 0) || !(a.real_time_factor <= 100) || (a.paced && a.real_time_factor == 0))
    throw InputError({"--real-time-factor", 0, ""},
                     a.paced ? "expected a factor in (0, 100] for a paced clock"
                             : "expected a factor in [0, 100] (0: as fast as the nodes answer)");
  if (a.paced && !a.sim_time) throw InputError({"--paced", 0, ""}, "a paced clock needs --sim-time");
  runtime::parse_cmd_vel_type(a.cmd_vel);
  a.control.options();  // checked here, before any process starts
  runtime::check_command_rate(a.rate);
  if (a.odom_lead) {
    runtime::check_odom_lead(*a.odom_lead, runtime::PlantOptions{}.odom_rate_hz);
    if (a.sim_time || a.no_plant)
      throw InputError({"--odom-lead", 0, ""}, a.sim_time ? "under --sim-time odometry falls on the clock's instants"
                                                          : "with --no-plant there is no plant to lead");
  }
  if (a.nodes_per_process < 1)
    throw InputError({"--nodes-per-process", 0, ""}, "expected a number of robots per node process, 1 or more");
  std::vector<Fault> faults = parse_faults(a, s.num_robots());
  if (a.nodes_per_process > 1 && !faults.empty())
    throw InputError({a.kill_nodes.empty() ? "--restart-node" : "--kill-node", 0, ""},
                     "a killed node would take the other robots of its process with it: faults need "
                     "--nodes-per-process 1");
  const std::uint32_t domain = runtime::resolve_domain_id(a.dds.domain);
  StagedDirectory staged(a.out);  // fails early (exit 2) if it cannot be written
  const fs::path logs = staged.staging() / "logs";
  fs::create_directories(logs);

  runtime::install_stop_handlers();
  const runtime::Participant participant(domain);
  const runtime::TopicNames topics(a.dds.robot_prefix);
  const int n = s.num_robots();
  std::vector<runtime::Reader<runtime::wire::Odometry>> odom;
  odom.emplace_back(participant, runtime::TopicNames::leader_odom(), runtime::QosProfile::subscribe_best_effort(2000));
  for (int i = 1; i <= n; ++i)
    odom.emplace_back(participant, topics.odom(i), runtime::QosProfile::subscribe_best_effort(2000));
  runtime::OriginListener origin_listener(participant);
  runtime::FleetClock clock(participant, a.sim_time ? runtime::ClockSource::sim : runtime::ClockSource::system);

  // The processes, all reading the same scenario.
  std::vector<std::string> common{"--domain", std::to_string(domain)};
  std::vector<std::string> scen;
  if (!a.scenario.path.empty()) scen.push_back(a.scenario.path);
  for (const std::string& set : a.scenario.sets) scen.insert(scen.end(), {"--set", set});
  const std::string exe = self_exe();
  auto argv = [&](std::vector<std::string> head, const std::vector<std::string>& extra) {
    head.insert(head.begin(), exe);
    head.insert(head.end(), scen.begin(), scen.end());
    head.insert(head.end(), common.begin(), common.end());
    head.insert(head.end(), extra.begin(), extra.end());
    if (a.sim_time) head.push_back("--sim-time");
    return head;
  };
  // Odometry between the sampling instants' bursts unless told otherwise (runtime/plant.hpp).
  const double odom_lead_s =
      a.odom_lead.value_or(runtime::odom_lead_between_bursts_s(runtime::PlantOptions{}.odom_rate_hz, a.rate));
  runtime::Supervisor sup;
  if (!a.no_plant)
    sup.start("plant",
              argv({"plant"}, [&] {
                std::vector<std::string> v{"--cmd-vel", a.cmd_vel, "--robot-prefix", a.dds.robot_prefix};
                if (a.sim_time) v.insert(v.end(), {"--real-time-factor", fmt::format("{}", a.real_time_factor)});
                if (!a.sim_time) v.insert(v.end(), {"--odom-lead", fmt::format("{}", odom_lead_s)});
                if (a.sim_time && !a.paced) v.insert(v.end(), {"--lockstep", "--odom-readers", "2"});
                return v;
              }()),
              logs / "plant.log");
  // One node process per robot, or per --nodes-per-process consecutive robots (a container).
  std::vector<std::size_t> node_index(static_cast<std::size_t>(n + 1));
  for (int first = 1; first <= n; first += a.nodes_per_process) {
    const int last = std::min(n, first + a.nodes_per_process - 1);
    const bool alone = first == last;
    const std::string ids = alone ? std::to_string(first) : fmt::format("{}-{}", first, last);
    std::vector<std::string> node_args{alone ? "--robot" : "--robots", ids, "--rate", fmt::format("{}", a.rate),
                                       "--cmd-vel", a.cmd_vel, "--robot-prefix", a.dds.robot_prefix, "--loss",
                                       fmt::format("{}", a.loss), "--seed", std::to_string(a.seed), "--report",
                                       (logs / "node-{}.json").string()};
    for (const std::string& arg : a.control.argv()) node_args.push_back(arg);
    const std::size_t index =
        sup.start(fmt::format("node {}", ids), argv({"node"}, node_args), logs / fmt::format("node-{}.log", ids));
    for (int i = first; i <= last; ++i) node_index[static_cast<std::size_t>(i)] = index;
  }
  // Nothing moves before the leader fixes t = 0. It is started once this launch's recorder has
  // discovered every base's odometry (a DDS reader drops what a writer it has not matched yet
  // sends), and it fixes t = 0 once its pinned nodes and the recorder subscribe to it.
  {
    const auto limit = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.origin_wait);
    auto recorder_ready = [&] {
      for (std::size_t r = 1; r < odom.size(); ++r)
        if (odom[r].matched_writers() < 1) return false;
      return true;
    };
    while (!recorder_ready() && !runtime::stop_requested() && std::chrono::steady_clock::now() < limit)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  {
    std::vector<std::string> leader_args{"--subscriber-wait", "30", "--odom-readers", "1", "--report",
                                         (logs / "leader.json").string()};
    for (const std::string& arg : a.control.argv()) leader_args.push_back(arg);
    sup.start("leader", argv({"leader"}, leader_args), logs / "leader.log");
  }
  std::string pids;
  for (const pid_t p : sup.pids()) pids += (pids.empty() ? "" : " ") + std::to_string(p);
  const int node_processes = (n + a.nodes_per_process - 1) / a.nodes_per_process;
  fmt::print("cotrack launch: {} on DDS domain {}: {}leader and {} node(s){}, {} clock, for {} s (logs in {}/logs; "
             "pids {})\n",
             s.name, domain, a.no_plant ? "" : "plant, ", n,
             node_processes == n ? std::string() : fmt::format(" in {} process(es)", node_processes),
             !a.sim_time ? "system" : a.no_plant ? "sim" : a.paced ? "sim (paced)" : "sim (lockstep)", duration, a.out,
             pids);
  std::fflush(stdout);

  std::string failure;
  std::string failed_log;
  auto check_children = [&] {
    if (const auto e = sup.poll_exit(); e && failure.empty()) {
      failure = fmt::format("{} exited with status {}", e->name, e->status);
      // Its log goes with the staged folder: keep its last lines in the message.
      const fs::path log = logs / (e->name == "plant" || e->name == "leader"
                                       ? e->name + ".log"
                                       : fmt::format("node-{}.log", e->name.substr(5)));
      std::ifstream in(log);
      std::vector<std::string> lines;
      for (std::string line; std::getline(in, line);) lines.push_back(line);
      for (std::size_t i = lines.size() > 8 ? lines.size() - 8 : 0; i < lines.size(); ++i)
        failed_log += "  " + e->name + ": " + lines[i] + "\n";
    }
  };
  // The origin.
  std::optional<runtime::TimeOrigin> origin;
  const auto origin_deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.origin_wait);
  while (!origin && failure.empty() && !runtime::stop_requested()) {
    origin = origin_listener.wait(std::chrono::milliseconds(100));
    check_children();
    if (!origin && std::chrono::steady_clock::now() > origin_deadline) failure = "the leader announced no time origin";
  }
  std::vector<std::vector<Heard>> heard(static_cast<std::size_t>(n + 1));
  std::vector<runtime::HeadingUnwrapper> unwrap(static_cast<std::size_t>(n + 1));
  bool clock_stalled = false;
  if (origin) {
    auto last_change = std::chrono::steady_clock::now();
    std::int64_t last_ns = INT64_MIN;
    auto record = [&] {
      for (std::size_t r = 0; r < odom.size(); ++r)
        for (const auto& m : odom[r].take())
          if (const auto p = runtime::planar_of(m.message)) {
            const double t = 1e-9 * static_cast<double>(p->stamp_ns - origin->ns);
            if (t < -1e-9 || (!heard[r].empty() && t <= heard[r].back().t)) continue;
            heard[r].push_back({t, {p->x, p->y, unwrap[r].feed(p->yaw)}, p->velocity});
          }
    };
    while (failure.empty() && !runtime::stop_requested()) {
      record();
      check_children();
      const std::optional<std::int64_t> now = clock.wait_until(INT64_MAX, std::chrono::milliseconds(5));
      if (now && *now != last_ns) last_ns = *now, last_change = std::chrono::steady_clock::now();
      for (Fault& f : faults) {
        if (f.done || !now || 1e-9 * static_cast<double>(*now - origin->ns) < f.t_s) continue;
        const std::size_t index = node_index[static_cast<std::size_t>(f.robot)];
        if (f.restart) sup.restart(index);
        else sup.kill(index);
        f.done = true;
        fmt::print("cotrack launch: t = {:.3f} s: {} node {}{}\n", 1e-9 * static_cast<double>(*now - origin->ns),
                   f.restart ? "restarted" : "killed", f.robot,
                   f.restart ? fmt::format(" (pid {})", sup.pids()[index]) : std::string());
        std::fflush(stdout);
      }
      if (now && 1e-9 * static_cast<double>(*now - origin->ns) > duration) {
        // The odometry of the last instants may still be on its way (the leader publishes its
        // own once it sees the clock): a short, bounded last look.
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        record();
        break;
      }
      if (std::chrono::steady_clock::now() - last_change > std::chrono::duration<double>(a.clock_timeout)) {
        clock_stalled = true;
        break;
      }
    }
  }
  const bool interrupted = runtime::stop_requested();
  sup.stop_all();
  if (!failure.empty()) {
    fmt::print(stderr, "cotrack launch: {}; stopped every process (nothing written)\n{}", failure, failed_log);
    return 1;
  }

  // The outputs, at the scenario's output times the odometry covers.
  Scenario rec = s;
  rec.simulation.t_final_s = duration;
  RunWriter writer(rec, staged.staging());
  // The output times the odometry of every node covers, first: the last one is the run
  // metrics' horizon (they then hold nothing per sample).
  std::vector<double> times;
  for (std::size_t j = 0;; ++j) {
    const double t = static_cast<double>(j) * s.simulation.output_period_s;
    if (t > duration + 1e-9) break;
    bool all = true;
    for (std::size_t r = 0; r <= static_cast<std::size_t>(n) && all; ++r) all = at(heard[r], t).has_value();
    if (all) times.push_back(t);
  }
  if (times.empty()) {
    writer.close();
    fmt::print(stderr, "cotrack launch: no output time was covered by the odometry of every robot and the leader\n");
    return 1;
  }
  RunMetrics metrics(RunMetricsOptions{.horizon_s = times.back()});
  std::vector<Pose> world(static_cast<std::size_t>(n + 1)), shifted(world.size());
  std::vector<Velocity> inputs(world.size());
  std::vector<std::vector<Pose>> recorded;  // for the comparison with the in-process run below
  recorded.reserve(times.size());
  for (const double t : times) {
    for (std::size_t r = 0; r <= static_cast<std::size_t>(n); ++r) {
      const Heard h = *at(heard[r], t);
      world[r] = h.pose;
      inputs[r] = h.u;
      shifted[r] = r == 0 ? h.pose : shift_by_offset(h.pose, s.robots[r - 1].offset);
    }
    recorded.push_back(world);
    const Sample sample{t, world, shifted, inputs, inputs};  // no drive: applied = commanded
    writer.add(sample);
    metrics.add(t, shifted);
  }
  writer.close();

  // The in-process simulation of the same scenario at the same times.
  double deviation = 0.0;
  {
    Scenario ref = s;
    ref.simulation.t_final_s = times.back();
    if (a.loss > 0) {
      // The nodes drop on receipt with the simulator's own channel, on the same key
      // (sender, receiver, k) and seed: the reference loses exactly the same messages.
      ref.imperfections.network.loss_model = LossModel::bernoulli;
      ref.imperfections.network.loss_probability = a.loss;
      ref.seed = a.seed;
    }
    std::size_t m = 0;
    simulate(ref, [&](const Sample& x) {
      while (m < times.size() && times[m] < x.t - 1e-9) ++m;
      if (m < times.size() && std::abs(times[m] - x.t) <= 1e-9)
        for (std::size_t r = 0; r < x.poses.size(); ++r)
          deviation = std::max(deviation, std::hypot(x.poses[r].x - recorded[m][r].x, x.poses[r].y - recorded[m][r].y));
    });
  }
  nlohmann::ordered_json summary = summary_json(rec, metrics.summary(), RunFacts{"network", n, false, "", true});
  nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
  double lat50 = 0, lat99 = 0, jit99 = 0, lag99 = 0;
  int realtime_nodes = 0;
  std::size_t control_threads = 0;  // the most any node process ran
  int sliced_nodes = 0;
  std::uint64_t received = 0, dropped = 0, missed = 0, samples = 0;
  for (int i = 1; i <= n; ++i) {
    std::ifstream in(logs / fmt::format("node-{}.json", i));
    if (!in) continue;
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(in, nullptr, false);
    if (j.is_discarded()) continue;
    lat50 = std::max(lat50, j.value("odom_to_cmd_vel_p50_s", 0.0));
    lat99 = std::max(lat99, j.value("odom_to_cmd_vel_p99_s", 0.0));
    jit99 = std::max(jit99, j.value("sample_jitter_p99_s", 0.0));
    lag99 = std::max(lag99, j.value("latch_lag_p99_s", 0.0));
    received += j.value("received", std::uint64_t{0});
    dropped += j.value("dropped", std::uint64_t{0});
    missed += j.value("missed", std::uint64_t{0});
    samples += j.value("samples", std::uint64_t{0});
    realtime_nodes += j.value("realtime", false) ? 1 : 0;
    control_threads = std::max(control_threads, j.value("control_threads", std::size_t{1}));
    sliced_nodes += j.value("sched_slice_s", 0.0) > 0 ? 1 : 0;
    nodes.push_back(j);
  }
  // The leader's send delays (send time − t_k): robot 1 latches without the leader's sample
  // once its gather (T0/10) has passed.
  nlohmann::ordered_json leader(nullptr);
  if (std::ifstream in(logs / "leader.json"); in) {
    leader = nlohmann::ordered_json::parse(in, nullptr, false);
    if (leader.is_discarded()) leader = nullptr;
  }
  summary["launch"] = {{"clock", !a.sim_time ? "system" : a.no_plant ? "sim" : a.paced ? "sim, paced" : "sim, lockstep"},
                       {"command_rate_hz", a.rate},
                       {"odom_lead_s", a.sim_time || a.no_plant ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(odom_lead_s)},
                       {"duration_s", duration},
                       {"ended", interrupted ? "interrupted" : clock_stalled ? "clock stopped" : "duration reached"},
                       {"outputs", times.size()},
                       {"deviation_from_simulation_m", deviation},
                       {"reference", a.loss > 0 ? "cotrack run with network.loss = --loss, seed = --seed" : "cotrack run"},
                       {"messages", {{"received", received}, {"dropped", dropped}, {"missed_at_latch", missed},
                                     {"samples", samples}}},
                       {"odom_to_cmd_vel_p50_s", lat50},
                       {"odom_to_cmd_vel_p99_s", lat99},
                       {"sample_jitter_p99_s", jit99},
                       {"latch_lag_p99_s", lag99},
                       {"rt_priority", a.control.rt_priority},
                       {"nodes_per_process", a.nodes_per_process},
                       {"nodes_under_sched_fifo", realtime_nodes},
                       {"control_threads", control_threads},
                       {"sched_slice_s", a.control.sched_slice},
                       {"nodes_with_sched_slice", sliced_nodes},
                       {"leader", leader},
                       {"odometry_heard", [&] {
                          nlohmann::ordered_json o = nlohmann::ordered_json::array();
                          for (std::size_t r = 0; r < heard.size(); ++r)
                            o.push_back({{"node", r}, {"messages", heard[r].size()},
                                         {"first_t_s", heard[r].empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(heard[r].front().t)},
                                         {"last_t_s", heard[r].empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(heard[r].back().t)}});
                          return o;
                        }()},
                       {"faults", [&] {
                          nlohmann::ordered_json f = nlohmann::ordered_json::array();
                          for (const Fault& x : faults)
                            f.push_back({{"robot", x.robot}, {"t_s", x.t_s}, {"action", x.restart ? "restart" : "kill"},
                                         {"done", x.done}});
                          return f;
                        }()},
                       {"nodes", nodes}};
  write_json(staged.file("summary.json"), summary);
  staged.commit();
  fmt::print("cotrack launch: {} output times; final max formation error {:.3e} m; deviation from `cotrack run` "
             "{:.3e} m; odom→cmd_vel p50 {:.3g} ms, p99 {:.3g} ms; sampling jitter p99 {:.3g} ms{}\n",
             times.size(), summary["final_max_error"].get<double>(), deviation, 1e3 * lat50, 1e3 * lat99, 1e3 * jit99,
             clock_stalled ? " (the clock stopped)" : "");
  return 0;
}

}  // namespace

Action add_launch_command(CLI::App& app) {
  auto args = std::make_shared<LaunchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "launch",
      "Start the leader, the plant (simulated bases) and one node per robot on this machine, record\n"
      "the odometry and write trajectory.csv, errors.csv (the formats of `cotrack run`) and\n"
      "summary.json (final error, deviation from `cotrack run`, messages, odom→cmd_vel latency,\n"
      "sampling jitter). Every process is stopped on exit, on Ctrl-C and when one fails.\n\n"
      "Under --sim-time the plant is the clock and moves it in lockstep with the nodes: it goes on\n"
      "from t only once every node has done what was due at t (cotrack plant --lockstep), so the\n"
      "run does not depend on the machine's speed.\n\n"
      "Examples:\n"
      "  cotrack launch scenarios/paper.yaml --out out/net --sim-time --duration 30\n"
      "  cotrack launch scenarios/paper.yaml --out out/fast --sim-time --real-time-factor 0   # unpaced\n"
      "  cotrack launch scenarios/paper.yaml --out out/rt --duration 20 --rate 100\n"
      "  cotrack launch tb3.yaml --out out/lab --no-plant --robot-prefix tb3_   # real bases' odometry");
  cmd->add_option("SCENARIO", args->scenario.path, "Scenario file (YAML; default: the paper's example)");
  cmd->add_option("--set", args->scenario.sets, "Override a scenario key (repeatable)")->type_name("KEY=VALUE");
  cmd->add_option("--out", args->out, "Output folder (required)")->required()->type_name("DIR");
  cmd->add_option("--duration", args->duration, "Seconds of the fleet's clock (default: simulation.t_final)")
      ->type_name("S");
  cmd->add_flag("--sim-time", args->sim_time, "Every process follows rt/clock; the plant publishes it");
  cmd->add_flag("--no-plant", args->no_plant, "Odometry comes from real robots or another simulator");
  cmd->add_option("--cmd-vel", args->cmd_vel, "twist (default) or twist-stamped")->type_name("TYPE");
  cmd->add_option("--rate", args->rate, "Each node's cmd_vel rate in Hz (default 50)")->type_name("HZ");
  cmd->add_option("--nodes-per-process", args->nodes_per_process,
                  "Host M consecutive robots' controllers in each node process (default 1: one process\n"
                  "per robot). Fewer processes wake at each t_k on a machine shared by many robots\n"
                  "(docs/runtime.md, \"Jitter\"); each robot keeps its own controller, topics and report")
      ->type_name("M");
  cmd->add_option("--odom-lead", args->odom_lead,
                  "System clock: the plant's odometry this many seconds before each t_k (default\n"
                  "min(half an odometry period, a quarter of a command period): 5 ms at 50 Hz, midway\n"
                  "between the sampling instants; see docs/runtime.md, \"Jitter\")")
      ->type_name("S");
  add_control_thread_options(cmd, args->control, "each node's and the leader's ", "the sample");
  cmd->add_option("--loss", args->loss, "Fraction of broadcasts each node drops on receipt, seeded (default 0)")
      ->type_name("P");
  cmd->add_option("--seed", args->seed, "Seed of --loss")->type_name("S");
  cmd->add_option("--clock-timeout", args->clock_timeout,
                  "End when the fleet's clock stands still this many wall seconds (default 5)")
      ->type_name("S");
  cmd->add_option("--real-time-factor", args->real_time_factor,
                  "Sim time: at most this many sim seconds per wall second (default 1; 0: as fast as\n"
                  "the nodes answer the clock, lockstep only)")
      ->type_name("F");
  cmd->add_flag("--paced", args->paced,
                "Sim time: the plant steps its clock by wall time (1 ms steps at --real-time-factor)\n"
                "instead of in lockstep with the nodes; a node that answers late then acts late");
  cmd->add_option("--kill-node", args->kill_nodes,
                  "A planned fault: SIGKILL robot I's node once the fleet's clock passes T s\n"
                  "(repeatable), e.g. --kill-node 3@10")
      ->type_name("I@T");
  cmd->add_option("--restart-node", args->restart_nodes,
                  "Start a killed node again at T s (repeatable), e.g. --restart-node 3@15")
      ->type_name("I@T");
  add_dds_options(cmd, args->dds);
  cmd->footer(kDdsFooter);
  return [args] { return run(*args); };
}

}  // namespace cotrack::cli
