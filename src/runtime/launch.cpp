#include "cotrack/runtime/launch.hpp"

#include <fmt/format.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "cotrack/analysis/convergence.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/io/mcap_writer.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/io/staged_directory.hpp"
#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/cpu_latency.hpp"
#include "cotrack/runtime/launch_report.hpp"
#include "cotrack/runtime/live_bridge.hpp"
#include "cotrack/runtime/mcap_recorder.hpp"
#include "cotrack/runtime/node_report.hpp"
#include "cotrack/runtime/odometry_recorder.hpp"
#include "cotrack/runtime/ros_bindings.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/stop.hpp"
#include "cotrack/runtime/supervisor.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/divergence.hpp"
#include "cotrack/sim/output_schedule.hpp"

namespace cotrack::runtime {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string joined(const std::vector<std::string>& parts, const char* sep = ", ") {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : sep) + p;
  return out;
}

/// "2" or "2, 5" with "robot"/"robots" before it.
std::string robots_text(const std::vector<int>& robots) {
  std::vector<std::string> ids;
  for (const int r : robots) ids.push_back(std::to_string(r));
  return (robots.size() == 1 ? "robot " : "robots ") + joined(ids);
}

/// The last `lines` lines of a process's log, each prefixed with its name.
std::string log_tail(const fs::path& log, const std::string& name, std::size_t lines = 8) {
  std::ifstream in(log);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i)
    out += "  " + name + ": " + all[i] + "\n";
  return out;
}

/// `name` as execve needs it: as given when it holds a '/', else the first executable of that
/// name on PATH, as a shell finds it. InputError ("--prefix") when there is none.
std::string executable_path(const std::string& name) {
  if (name.find('/') != std::string::npos) {
    if (::access(name.c_str(), X_OK) == 0) return name;
  } else if (const char* path = std::getenv("PATH")) {
    std::istringstream dirs(path);
    for (std::string dir; std::getline(dirs, dir, ':');) {
      const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
      if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
    }
  }
  throw InputError({"--prefix", 0, ""}, fmt::format("no executable '{}' (not on PATH, or not executable)", name));
}

/// Every process's prefix command and every --exec-at command resolved to its executable
/// (InputError before anything starts).
void resolve_commands(LaunchPlan& plan) {
  for (PlannedProcess& pp : plan.processes)
    if (!pp.prefix.empty()) pp.prefix.front() = executable_path(pp.prefix.front());
  for (PlannedCommand& c : plan.commands) c.argv.front() = executable_path(c.argv.front());
}

/// Runs an --exec-at command to its end, its output appended to `log`: at most `limit` (then
/// SIGKILL). Its exit status, or −1 when it did not exit by itself.
int run_command(const std::vector<std::string>& argv, const fs::path& log, std::chrono::milliseconds limit) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {  // only async-signal-safe calls until exec
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) ::dup2(fd, 1), ::dup2(fd, 2);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  const auto deadline = Clock::now() + limit;
  int raw = 0;
  while (::waitpid(pid, &raw, WNOHANG) == 0) {
    if (Clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &raw, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

/// The processes a launch runs and the first failure among them.
struct Processes {
  Supervisor sup;
  const LaunchPlan& plan;
  fs::path logs;
  std::string failure, failed_log;

  void start(std::size_t p, const std::string& exe) {
    const PlannedProcess& pp = plan.processes[p];
    std::vector<std::string> argv = pp.prefix;  // --prefix: e.g. ip netns exec ns1
    argv.push_back(exe);
    argv.insert(argv.end(), pp.args.begin(), pp.args.end());
    const std::size_t index = sup.start(pp.name, argv, logs / pp.log, pp.env);
    (void)index;  // the supervisor's index is the plan's: both count the processes started, in order
  }
  /// Records the first child that exits, with its log's last lines.
  void check() {
    if (const auto e = sup.poll_exit(); e && failure.empty()) {
      failure = fmt::format("{} exited with status {}", e->name, e->status);
      // Its log goes with the staged folder: keep its last lines in the message.
      failed_log += log_tail(logs / plan.processes[e->index].log, e->name);
    }
  }
};

}  // namespace

int run_launch(const Scenario& s, const LaunchOptions& o, const fs::path& out, const std::string& exe,
               const LaunchConsole& console, const std::function<void(LaunchPlan&)>& adjust) {
  {
    LaunchPlan checked = plan_launch(s, o, "logs");  // the options checked before anything is created
    resolve_commands(checked);
  }
  StagedDirectory staged(out);  // fails early (exit 2) if it cannot be written
  const fs::path logs = staged.staging() / "logs";
  LaunchPlan plan = plan_launch(s, o, logs);
  if (adjust) adjust(plan);
  resolve_commands(plan);
  fs::create_directories(logs);
  const double duration = plan.duration_s;
  const int n = s.num_robots();

  install_stop_handlers();
  // Every process reads the same scenario and command-line defaults, so resolves the same
  // bindings (runtime/ros_bindings.hpp); the recorder makes the robots' poses world poses as
  // their nodes do.
  const RosBindings bindings =
      resolve_ros_bindings(s, {o.robot_prefix, parse_cmd_vel_type(o.cmd_vel), parse_ros_distro(o.ros_distro)});
  const Participant participant(o.domain, bindings.distro, o.security);
  const TopicNames topics = bindings.topics();
  OdometryRecorder recorder(participant, bindings, s);
  OriginListener origin_listener(participant);
  FleetClock clock(participant, o.sim_time ? ClockSource::sim : ClockSource::system);
  // Each robot's node announces itself once up (transient-local: heard however late we look).
  std::vector<Reader<wire::Ready>> started;
  for (int i = 1; i <= n; ++i) started.emplace_back(participant, topics.started(i), QosProfile::started());
  // --mcap: a recorder of every topic, subscribed before any process starts (docs/recording.md).
  std::optional<McapRecorder> mcap;
  if (!o.mcap_path.empty()) {
    std::vector<int> ids;
    for (const RobotSpec& r : s.robots) ids.push_back(r.id);
    mcap.emplace(o.domain, ids, staged_output_path(o.mcap_path, staged),
                 McapRecorderOptions{o.robot_prefix, parse_cmd_vel_type(o.cmd_vel), o.sim_time, true, o.recorder_security,
                                     bindings});
  }
  // --view PORT: the fleet over the Foxglove WebSocket protocol, subscribed before any process starts.
  std::optional<LiveBridge> live;
  if (o.view_port >= 0) {
    FoxgloveServerOptions server{o.view_address, static_cast<unsigned short>(o.view_port), "cotrack launch", 4096, "--view"};
    live.emplace(s, LiveBridgeOptions{o.domain, o.robot_prefix, parse_cmd_vel_type(o.cmd_vel), o.recorder_security, server,
                                      o.view_scenario_json});
    console.info(fmt::format("cotrack launch: Foxglove WebSocket (foxglove.websocket.v1) at ws://{}:{}", o.view_address,
                             live->port()));
  }
  // /cotrack_launch in ROS 2's graph with its readers (runtime/ros_graph.hpp).
  RosGraph graph(participant);
  {
    const std::size_t node = graph.add_node("/", kLaunchNodeName);
    for (dds_entity_t r : recorder.handles()) graph.add_reader(node, r);
    graph.add_reader(node, origin_listener.handle());
    if (clock.handle()) graph.add_reader(node, clock.handle());
    for (const auto& r : started) graph.add_reader(node, r.handle());
    graph.publish();
  }

  // On the system clock the CPUs are kept from deep idle while the fleet runs
  // (runtime/cpu_latency.hpp): a wake-up from a halted virtual CPU waits for its host.
  const CpuLatencyRequest cpu_latency(o.sim_time ? std::nullopt : o.cpu_latency_us);
  if (!cpu_latency.why_not().empty())
    console.info("cotrack launch: no CPU wake-up latency request (" + cpu_latency.why_not() +
                 "); the CPUs keep their idle states");
  console.info("cotrack launch: layout " + plan.layout.why);
  if (!plan.layout.warning.empty()) console.error("cotrack launch: warning: " + plan.layout.warning);
  Processes procs{{}, plan, logs, {}, {}};
  // 1. The plant and the nodes, then each of them ready (runtime/launch.hpp).
  for (std::size_t p = 0; p < plan.leader(); ++p) procs.start(p, exe);
  {
    WaitSet woken(participant);
    recorder.attach_matched(woken);
    for (const auto& r : started) woken.attach(r);
    std::vector<bool> up(static_cast<std::size_t>(n + 1), false);
    std::vector<std::size_t> unready;  // processes not ready, in plan order
    std::string odometry_missing;
    auto still_unready = [&] {
      for (std::size_t r = 0; r < started.size(); ++r)
        for (const auto& m : started[r].take())
          if (m.message.robot_id == static_cast<std::int32_t>(r + 1)) up[r + 1] = true;
      unready.clear();
      const std::vector<int> unheard = recorder.robots_unheard();
      odometry_missing = unheard.empty() ? "" : "no odometry of " + robots_text(unheard);
      for (std::size_t p = 0; p < plan.leader(); ++p) {
        const PlannedProcess& pp = plan.processes[p];
        bool ready = true;
        // The plant is ready once every base's odometry is matched, by --mcap's recorder too.
        if (pp.role == LaunchRole::plant)
          ready = unheard.empty() && (!mcap || mcap->robot_odometry_matched() == static_cast<std::size_t>(n)) &&
                  (!live || live->robot_odometry_matched() == static_cast<std::size_t>(n));
        for (int i = pp.first_robot; pp.role == LaunchRole::node && i <= pp.last_robot; ++i)
          ready = ready && up[static_cast<std::size_t>(i)];
        if (!ready) unready.push_back(p);
      }
      return !unready.empty() || (o.no_plant && !unheard.empty());
    };
    const Clock::time_point limit =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.ready_wait_s));
    while (still_unready() && procs.failure.empty() && !stop_requested()) {
      if (Clock::now() >= limit) {
        std::vector<std::string> who;
        for (const std::size_t p : unready) {
          const PlannedProcess& pp = plan.processes[p];
          who.push_back(pp.role == LaunchRole::plant ? "the plant (" + odometry_missing + ")" : pp.name);
          procs.failed_log += log_tail(logs / pp.log, pp.name, 4);
        }
        if (o.no_plant && !odometry_missing.empty())
          who.push_back(fmt::format("the bases ({} on rt/{}I/odom)", odometry_missing, o.robot_prefix));
        procs.failure = fmt::format("not ready after {} s: {}", o.ready_wait_s, joined(who, "; "));
        break;
      }
      // Woken by a match or an announcement; at most 100 ms, to see a process that exits.
      woken.wait(std::min<Clock::duration>(limit - Clock::now(), std::chrono::milliseconds(100)));
      procs.check();
    }
  }
  // The leader fixes t = 0 once its pinned nodes and the recorder subscribe to it.
  if (procs.failure.empty() && !stop_requested()) {
    procs.start(plan.leader(), exe);
    std::string pids;
    for (const pid_t p : procs.sup.pids()) pids += (pids.empty() ? "" : " ") + std::to_string(p);
    console.info(fmt::format(
        "cotrack launch: {} on DDS domain {}: {}leader and {} node(s){}, {} clock, for {} s (logs in {}/logs; pids {})",
        s.name, o.domain, o.no_plant ? "" : "plant, ", n,
        plan.node_processes == static_cast<std::size_t>(n) ? std::string()
                                                           : fmt::format(" in {} process(es)", plan.node_processes),
        !o.sim_time ? "system" : o.no_plant ? "sim" : o.paced ? "sim (paced)" : "sim (lockstep)", duration,
        out.string(), pids));
  }
  // The leader is ready when it announces the origin.
  std::optional<TimeOrigin> origin;
  {
    const auto limit = Clock::now() + std::chrono::duration<double>(o.ready_wait_s);
    while (!origin && procs.failure.empty() && !stop_requested()) {
      origin = origin_listener.wait(std::chrono::milliseconds(100));
      procs.check();
      if (!origin && Clock::now() > limit) {
        procs.failure = fmt::format("not ready after {} s: the leader (no time origin on {})", o.ready_wait_s,
                                    TopicNames::origin());
        procs.failed_log += log_tail(logs / plan.processes[plan.leader()].log, "leader", 4);
      }
    }
  }

  // 2. The run.
  std::vector<LaunchReport::Fault> faults;
  for (const PlannedFault& f : plan.faults) faults.push_back({f, false});
  std::vector<LaunchReport::Command> commands;
  for (const PlannedCommand& c : plan.commands) commands.push_back({c, std::nullopt, -1});
  bool clock_stalled = false;
  if (origin) {
    auto last_change = Clock::now();
    std::int64_t last_ns = INT64_MIN;
    while (procs.failure.empty() && !stop_requested()) {
      recorder.take(origin->ns);
      procs.check();
      const std::optional<std::int64_t> now = clock.wait_until(INT64_MAX, std::chrono::milliseconds(5));
      if (now && *now != last_ns) last_ns = *now, last_change = Clock::now();
      const double t = now ? 1e-9 * static_cast<double>(*now - origin->ns) : 0.0;
      for (LaunchReport::Fault& f : faults) {
        if (f.done || !now || t < f.planned.t_s) continue;
        // A restarted node gets its odometry origin back from the launch (the one its first
        // instance fixed, which the recorder fixed alike from the same odometry): after t_0 it
        // cannot fix it again, the robot being elsewhere by then.
        if (f.planned.restart) {
          std::vector<std::string> extra;
          if (const std::optional<Pose>& origin = recorder.odom_origin(f.planned.robot))
            extra = {"--odom-origin", odom_origin_text(f.planned.robot, *origin)};
          procs.sup.restart(f.planned.process, extra);
        }
        else procs.sup.kill(f.planned.process);
        f.done = true;
        console.info(fmt::format("cotrack launch: t = {:.3f} s: {} node {}{}", t,
                                 f.planned.restart ? "restarted" : "killed", f.planned.robot,
                                 f.planned.restart ? fmt::format(" (pid {})", procs.sup.pids()[f.planned.process])
                                                   : std::string()));
      }
      for (LaunchReport::Command& c : commands) {
        if (c.ran_at_s || !now || t < c.planned.t_s) continue;
        c.ran_at_s = t;
        c.status = run_command(c.planned.argv, logs / "exec-at.log", std::chrono::seconds(10));
        console.info(fmt::format("cotrack launch: t = {:.3f} s: ran '{}' (status {})", t,
                                 c.planned.text.substr(c.planned.text.find('=') + 1), c.status));
      }
      if (now && t > duration) {
        // The odometry of the last instants may still be on its way (the leader publishes its
        // own once it sees the clock): a short, bounded last look.
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        recorder.take(origin->ns);
        break;
      }
      if (Clock::now() - last_change > std::chrono::duration<double>(o.clock_timeout_s)) {
        clock_stalled = true;
        break;
      }
    }
  }
  const bool interrupted = stop_requested();
  procs.sup.stop_all();
  if (!procs.failure.empty()) {
    std::string message = fmt::format("cotrack launch: {}; stopped every process (nothing written)\n{}",
                                      procs.failure, procs.failed_log);
    if (message.back() == '\n') message.pop_back();
    console.error(message);
    return 1;
  }
  if (mcap) mcap->close();
  if (live) {
    live->stop();
    const LiveBridgeStats st = live->stats();
    console.info(fmt::format("cotrack launch: --view: {} samples forwarded, {} frames sent, {} dropped", st.samples,
                             st.sent, st.dropped));
  }

  // 3. The outputs, at the scenario's output times the odometry covers.
  const std::vector<OdometryTrack>& heard = recorder.tracks();
  Scenario rec = s;
  rec.simulation.t_final_s = duration;
  RunWriter writer(rec, staged.staging());
  // The output times the odometry of every node covers, first: the last one is the run
  // metrics' horizon (they then hold nothing per sample).
  std::vector<double> times;
  const OutputSchedule schedule = OutputSchedule::unclamped(s.simulation.output_period_s, duration);
  for (std::size_t j = 0; j < schedule.size(); ++j) {
    const double t = schedule.time(j);
    bool all = true;
    for (std::size_t r = 0; r <= static_cast<std::size_t>(n) && all; ++r) all = heard[r].at(t).has_value();
    if (all) times.push_back(t);
  }
  if (times.empty()) {
    writer.close();
    console.error("cotrack launch: no output time was covered by the odometry of every robot and the leader");
    return 1;
  }
  RunMetrics metrics(RunMetricsOptions{.settle_threshold = convergence_threshold(s), .horizon_s = times.back()});
  // The network's run is judged by the one divergence rule (sim/divergence.hpp), as every run is.
  const DivergenceRule rule{s.simulation.divergence_bound};
  RunFacts facts{.engine = "network", .num_robots = n, .diverged = false, .diverged_at_s = 0.0, .diverged_reason = "",
                 .per_robot = true};
  std::vector<Pose> world(static_cast<std::size_t>(n + 1)), shifted(world.size());
  std::vector<Velocity> inputs(world.size());
  std::vector<std::vector<Pose>> recorded;  // for the comparison with the in-process run below
  recorded.reserve(times.size());
  for (const double t : times) {
    for (std::size_t r = 0; r <= static_cast<std::size_t>(n); ++r) {
      const HeardOdometry h = *heard[r].at(t);
      world[r] = h.pose;
      inputs[r] = h.u;
      shifted[r] = r == 0 ? h.pose : shift_by_offset(h.pose, s.robots[r - 1].offset);
    }
    recorded.push_back(world);
    const Sample sample{t, world, shifted, inputs, inputs};  // no drive: applied = commanded
    writer.add(sample);
    metrics.add(t, shifted);
    if (!facts.diverged && rule.first_breaking(shifted))
      facts.diverged = true, facts.diverged_at_s = t, facts.diverged_reason = rule.message(t, shifted);
  }
  writer.close();

  // The in-process simulation of the same scenario at the same times.
  double deviation = 0.0;
  std::optional<double> reference_diverged_at_s;
  {
    Scenario ref = s;
    ref.simulation.t_final_s = times.back();
    if (o.loss > 0) {
      // The nodes drop on receipt with the simulator's own channel, on the same key
      // (sender, receiver, k) and seed: the reference loses exactly the same messages.
      ref.imperfections.network.loss_model = LossModel::bernoulli;
      ref.imperfections.network.loss_probability = o.loss;
      ref.seed = o.seed;
    }
    std::size_t m = 0;
    try {
      simulate(ref, [&](const Sample& x) {
        while (m < times.size() && times[m] < x.t - 1e-9) ++m;
        if (m < times.size() && std::abs(times[m] - x.t) <= 1e-9)
          for (std::size_t r = 0; r < x.poses.size(); ++r)
            deviation = std::max(deviation, std::hypot(x.poses[r].x - recorded[m][r].x, x.poses[r].y - recorded[m][r].y));
      });
    } catch (const SimulationDiverged& e) {  // the reference broke the rule: compared up to there
      reference_diverged_at_s = e.time();
    }
  }

  LaunchReport report;
  report.clock = plan.clock;
  report.command_rate_hz = o.rate_hz;
  report.odom_lead_s = plan.odom_lead_s;
  report.duration_s = duration;
  report.ended = interrupted ? "interrupted" : clock_stalled ? "clock stopped" : "duration reached";
  report.outputs = times.size();
  report.deviation_from_simulation_m = deviation;
  report.reference = o.loss > 0 ? "cotrack run with network.loss = --loss, seed = --seed" : "cotrack run";
  report.rt_priority = o.control.rt_priority;
  report.nodes_per_process = plan.layout.robots_per_process;
  report.layout = plan.layout.automatic ? "auto" : "given";
  report.sched_slice_s = o.control.sched_slice_s;
  report.cpu_latency_us = cpu_latency.held_us();
  for (int i = 1; i <= n; ++i)
    if (auto r = read_node_report(logs / fmt::format("node-{}.json", i))) report.nodes.push_back(std::move(*r));
  // The leader's send delays (send time − t_k): robot 1 latches without the leader's sample
  // once its gather (T0/10) has passed.
  report.leader = nullptr;
  if (std::ifstream in(logs / "leader.json"); in) {
    report.leader = nlohmann::ordered_json::parse(in, nullptr, false);
    if (report.leader.is_discarded()) report.leader = nullptr;
  }
  report.plant = nullptr;
  if (std::ifstream in(logs / "plant.json"); in) {
    report.plant = nlohmann::ordered_json::parse(in, nullptr, false);
    if (report.plant.is_discarded()) report.plant = nullptr;
  }
  for (std::size_t r = 0; r < heard.size(); ++r) {
    const auto& h = heard[r].heard();
    report.odometry_heard.push_back({r, h.size(), h.empty() ? std::nullopt : std::optional<double>(h.front().t),
                                     h.empty() ? std::nullopt : std::optional<double>(h.back().t)});
  }
  report.faults = faults;
  report.commands = commands;
  const NodeTotals totals = node_totals(report.nodes);
  nlohmann::ordered_json summary = summary_json(rec, metrics.summary(), facts);
  summary["launch"] = to_json(report);
  if (reference_diverged_at_s) summary["launch"]["reference_diverged_at_s"] = *reference_diverged_at_s;
  write_json(staged.file("summary.json"), summary);
  // The scenario as it ran (docs/outputs.md): the fleet's clock ran to `duration`.
  std::vector<std::string> sets = o.scenario_sets;
  sets.push_back(fmt::format("simulation.t_final={}", duration));
  write_scenario_yaml(staged.file("scenario.yaml"), o.scenario_path, sets);
  staged.commit();
  const bool sim_latencies = latencies_clock(report.clock) == "sim";
  console.info(fmt::format("cotrack launch: {} output times; final max formation error {:.3e} m; deviation from "
                           "`cotrack run` {:.3e} m; odom→cmd_vel p50 {:.3g} ms, p99 {:.3g} ms; sampling jitter p99 "
                           "{:.3g} ms{}; broadcasts missed at a latch {}{}",
                           times.size(), summary["final_max_error"].get<double>(), deviation,
                           1e3 * totals.odom_to_cmd_vel_p50_s, 1e3 * totals.odom_to_cmd_vel_p99_s,
                           1e3 * totals.sample_jitter_p99_s,
                           sim_latencies ? " (latencies and jitter in sim time)" : "", totals.missed_at_latch,
                           clock_stalled ? " (the clock stopped)" : ""));
  if (reference_diverged_at_s)
    console.info(fmt::format("cotrack launch: the reference run diverged at t = {} s (compared up to there)",
                             *reference_diverged_at_s));
  if (facts.diverged) {
    console.info(fmt::format("cotrack launch: DIVERGED at t = {} s: {}", facts.diverged_at_s, facts.diverged_reason));
    return 1;  // as `cotrack run`: the outputs are kept
  }
  return 0;
}

}  // namespace cotrack::runtime
