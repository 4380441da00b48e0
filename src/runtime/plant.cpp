#include "cotrack/runtime/plant.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "cotrack/error.hpp"
#include "cotrack/model/arc.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/foreign_writers.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/stop.hpp"
#include "cotrack/runtime/tf.hpp"

namespace cotrack::runtime {

Pose SimulatedBase::pose_at(std::int64_t t_ns) const {
  if (timeout_ns_) t_ns = std::min(t_ns, since_ns_ + *timeout_ns_);  // stands still once timed out
  return advance_along_arc(pose_, u_, 1e-9 * static_cast<double>(t_ns - since_ns_));
}

void SimulatedBase::command(const Velocity& u, std::int64_t t_ns) {
  t_ns = std::max(t_ns, since_ns_);
  pose_ = pose_at(t_ns);
  since_ns_ = t_ns;
  if (drive_) {
    const DriveResponse r = apply_drive(*drive_, u);
    u_ = r.applied;
    saturated_ += r.saturated ? 1 : 0;
  } else {
    u_ = u;
  }
}

void validate(const PlantOptions& o, const Scenario& s) {
  if (!(o.odom_rate_hz > 0) || !std::isfinite(o.odom_rate_hz) || o.odom_rate_hz > 10000)
    throw InputError({"--rate", 0, ""}, "expected an odometry rate in (0, 10000] Hz");
  check_odom_lead(o.odom_lead_s, o.odom_rate_hz);
  if (o.clock == ClockSource::sim) {
    if (!(o.clock_step_s >= 1e-6) || !(o.clock_step_s <= 1.0))
      throw InputError({"--clock-step", 0, ""}, "expected a step of the simulated clock in [1e-6, 1] s");
    if (1.0 / o.odom_rate_hz < o.clock_step_s * (1 - 1e-9))
      throw InputError({"--rate", 0, ""}, "the odometry period is shorter than the clock step");
    if (!(o.real_time_factor >= 0) || !std::isfinite(o.real_time_factor))
      throw InputError({"--real-time-factor", 0, ""}, "expected a factor ≥ 0 (0: as fast as possible)");
    if (o.lockstep && (!(o.lockstep_timeout_s > 0) || !(o.lockstep_timeout_s <= 3600)))
      throw InputError({"--lockstep-timeout", 0, ""}, "expected seconds in (0, 3600]");
    if (o.lockstep && (!(o.startup_timeout_s > 0) || !(o.startup_timeout_s <= 3600)))
      throw InputError({"--startup-timeout", 0, ""}, "expected seconds in (0, 3600]");
  } else if (o.lockstep) {
    throw InputError({"--lockstep", 0, ""}, "lockstep needs the plant to be the clock (--sim-time)");
  }
  if (!(o.cmd_vel_timeout_s >= 0) || !std::isfinite(o.cmd_vel_timeout_s))
    throw InputError({"--cmd-vel-timeout", 0, ""}, "expected seconds >= 0 (0: a command is held until the next)");
  if (o.duration_s && (!(*o.duration_s > 0) || !std::isfinite(*o.duration_s)))
    throw InputError({"--duration", 0, ""}, "expected a positive number of seconds");
  for (int id : o.robots)
    if (id < 1 || id > s.num_robots())
      throw InputError({"--robots", 0, ""}, "robot " + std::to_string(id) + " is not in the scenario");
  TopicNames{o.robot_prefix};
}

namespace {

/// Lockstep: what the plant knows of one robot's node.
struct NodeAnswer {
  bool heard = false;             // answered at least once
  bool waited_for = true;         // false: left behind until it answers again
  std::int64_t until = INT64_MIN;  // nothing due before this clock time
  std::uint64_t commands = 0;     // cmd_vel it has sent (its count)
  std::uint64_t taken_base = 0;   // commands applied before this node instance started
};

/// One robot of the plant: its base, its odometry writer and its command reader.
struct PlantRobot {
  int id;
  SimulatedBase base;
  PoseWriter odom;
  CmdVelReader cmd_vel;
  RosBinding binding;  // its pose's frame and source, its base frame (the TF odom → base_link)
  Pose boot;           // source odom: the world pose where it booted, its odometry's origin
  bool was_timed_out = false;
  std::unique_ptr<Reader<wire::Ready>> ready;  // lockstep only
  std::uint64_t taken = 0;                     // commands applied
  NodeAnswer answer;
};

class Plant {
 public:
  Plant(const Participant& p, const Scenario& s, const PlantOptions& o, void (*log)(const std::string&))
      : participant_(p), options_(o), log_(log), accept_foreign_(s.runtime.accept_foreign), waitset_(p), graph_(p),
        tf_(p, TfWriter::Kind::dynamic), foreign_(p) {
    const RosBindings bindings = o.bindings ? *o.bindings : resolve_ros_bindings(s, {o.robot_prefix, o.cmd_vel});
    const TopicNames names = bindings.topics();
    std::vector<int> ids = o.robots;
    if (ids.empty())
      for (int i = 1; i <= s.num_robots(); ++i) ids.push_back(i);
    robots_.reserve(ids.size());
    std::optional<std::int64_t> timeout;
    if (o.cmd_vel_timeout_s > 0) timeout = nanoseconds_from_seconds(o.cmd_vel_timeout_s);
    for (int id : ids) {
      const RobotSpec& spec = s.robots[static_cast<std::size_t>(id - 1)];
      const RosBinding& b = bindings.robot(id);
      PlantRobot r{id,
                   SimulatedBase(spec.initial_pose, 0, spec.drive, timeout),
                   PoseWriter(p, b),
                   CmdVelReader(p, b.cmd_vel_dds(), b.cmd_vel_type),
                   b,
                   b.odom_origin.value_or(spec.initial_pose),
                   false,
                   nullptr,
                   0,
                   NodeAnswer{}};
      r.cmd_vel.attach_to(waitset_);
      // Only robot id's node drives it (runtime/foreign_writers.hpp).
      foreign_.watch(r.cmd_vel.handle(), names.cmd_vel(id), id, names.ros_namespace(id) + "/" + kNodeName,
                     WatchedKind::cmd_vel);
      if (o.lockstep) {
        r.ready = std::make_unique<Reader<wire::Ready>>(p, names.ready(id), QosProfile::ready());
        waitset_.attach(*r.ready);
      }
      robots_.push_back(std::move(r));
    }
    if (o.clock == ClockSource::sim)
      clock_ = std::make_unique<Writer<wire::Clock>>(p, TopicNames::clock(), QosProfile::publish_default());
    // One node per plant process in ROS 2's graph (runtime/ros_graph.hpp), as one driver
    // process with many bases would be.
    node_ = graph_.add_node("/", kPlantNodeName);
    for (const PlantRobot& r : robots_) {
      graph_.add_writer(node_, r.odom.handle());
      graph_.add_reader(node_, r.cmd_vel.handle());
      if (r.ready) graph_.add_reader(node_, r.ready->handle());
    }
    if (clock_) graph_.add_writer(node_, clock_->handle());
    graph_.add_writer(node_, tf_.handle());
    graph_.publish();
  }

  PlantReport run() {
    if (options_.clock == ClockSource::system) return run_real();
    return options_.lockstep ? run_lockstep() : run_sim();
  }

 private:
  /// Applies every command waiting; at_ns: when (nullopt: when each was taken).
  void take_commands(std::optional<std::int64_t> at_ns) {
    for (const ForeignWriter& f : foreign_.poll()) {
      say("cotrack plant: " + foreign_writer_line(f));
      ++report_.foreign_writers;
    }
    for (PlantRobot& r : robots_) {
      for (const CmdVelReader::Command& c : r.cmd_vel.take()) {
        if (!accept_foreign_ && !foreign_.accepts(r.cmd_vel.handle(), c.publication_handle)) {
          ++report_.refused_foreign;
          continue;
        }
        r.base.command(c.u, at_ns ? *at_ns : c.taken_at_ns);
        ++report_.commands;
        ++r.taken;
      }
    }
  }

  /// The odometry of t_ns, and each base's <pose frame> → <base frame> on /tf as a real base's
  /// driver publishes it, stamped alike (t_ns is never ahead of the clock here). By default the
  /// odometry is in the base's own odom frame, from zero where it booted (the nodes publish
  /// world → odom on /tf_static); with `pose.source: world` or `pose` it is the world pose. A
  /// repeat of the same instant (lockstep) repeats the odometry but not the TF: tf2 warns of a
  /// transform repeated with the same stamp.
  void publish_odometry(std::int64_t t_ns) {
    last_odometry_ns_ = t_ns;
    const wire::Time stamp = time_from_nanoseconds(t_ns);
    const bool tf_due = t_ns > last_tf_ns_;
    wire::TFMessage tf;
    for (PlantRobot& r : robots_) {
      const bool timed_out = r.base.timed_out(t_ns) && (r.base.velocity().v != 0 || r.base.velocity().omega != 0);
      if (timed_out && !r.was_timed_out) {
        ++report_.timed_out;
        say(fmt::format("cotrack plant: t = {:.3f} s: robot {}'s last command is {} s old: stopped (cmd_vel timeout)",
                        1e-9 * static_cast<double>(t_ns), r.id, options_.cmd_vel_timeout_s));
      }
      r.was_timed_out = timed_out;
      const Pose world = r.base.pose_at(t_ns);
      const Pose pose = r.binding.pose_source == PoseSource::odom ? odom_of(r.boot, world) : world;
      r.odom.write(pose, r.base.velocity_at(t_ns), stamp);
      ++report_.odometry;
      if (tf_due) tf.transforms.push_back(planar_transform(pose, stamp, r.binding.pose_frame, r.binding.base_frame));
    }
    if (tf_due) {
      tf_.write(tf);
      last_tf_ns_ = t_ns;
    }
  }

  void finish(double ran_s) {
    report_.ran_s = ran_s;
    for (const PlantRobot& r : robots_) report_.rejected += r.cmd_vel.rejected(), report_.saturated += r.base.saturated();
  }

  PlantReport run_real() {
    const std::int64_t t0 = system_now_ns();
    for (PlantRobot& r : robots_) r.base.command(Velocity{}, t0);  // at rest from the start on
    const std::int64_t period = odom_period_ns();
    const std::int64_t end =
        options_.duration_s ? t0 + nanoseconds_from_seconds(*options_.duration_s) : INT64_MAX;
    // The odometry instants: t0 + n·period until the leader's origin is heard, then on the
    // fleet's grid origin + m·period, so that with a rate that divides 1/T0 every t_k has
    // odometry stamped t_k (a node then uses it as is, without advancing an older one).
    OriginListener origin(participant_);
    graph_.add_reader(node_, origin.handle());  // a new endpoint: ROS 2's graph hears of it
    graph_.publish();
    std::int64_t phase = t0;
    bool aligned = false;
    std::int64_t n = 0;
    std::int64_t now = t0;
    while (!stop_requested() && now < end) {
      if (!aligned) {
        if (const std::optional<TimeOrigin> o = origin.poll(); o && o->source == ClockSource::system) {
          aligned = true;
          phase = o->ns - nanoseconds_from_seconds(options_.odom_lead_s);
          const std::int64_t since = system_now_ns() - phase;
          n = since >= 0 ? since / period + 1 : -((-since) / period);
        }
      }
      const std::int64_t target = std::min(phase + n * period, end);
      while (!stop_requested() && (now = system_now_ns()) < target) {
        waitset_.wait(std::chrono::nanoseconds(std::min<std::int64_t>(target - now, 50'000'000)));
        take_commands(std::nullopt);
      }
      if (stop_requested()) break;
      // The odometry of the instant `target`, stamped with it: each base's pose there is exact
      // as long as no command taken after `target` has moved it on (those wait until after).
      bool exact = target <= end;
      for (const PlantRobot& r : robots_) exact = exact && r.base.since_ns() <= target;
      publish_odometry(exact ? target : system_now_ns());
      take_commands(std::nullopt);
      now = system_now_ns();
      // The next multiple of the period after now (falling behind skips instants, never bunches them).
      n = std::max(n + 1, now >= phase ? (now - phase) / period + 1 : n + 1);
    }
    finish(1e-9 * static_cast<double>(system_now_ns() - t0));
    return report_;
  }

  /// Sim time: the odometry due at t (when t reaches the next multiple of the odometry period),
  /// then the clock message of t — so a process woken by the clock finds that odometry there.
  void publish_instant(std::int64_t t) {
    if (t >= next_odom_ns_) {
      publish_odometry(t);
      next_odom_ns_ = ++odom_index_ * odom_period_ns();
    }
    publish_clock(t);
  }

  void publish_clock(std::int64_t t) {
    clock_->write(wire::Clock{time_from_nanoseconds(t)});
    ++report_.clock;
  }

  std::int64_t odom_period_ns() const { return std::llround(1e9 / options_.odom_rate_hz); }

  /// Sim time, paced: waits until the wall clock reaches sim time `next` at real_time_factor
  /// (none when 0), applying the commands (and lockstep answers) that arrive meanwhile from
  /// `t`, where sim time still stands.
  void pace_until(std::chrono::steady_clock::time_point wall0, std::int64_t t, std::int64_t next) {
    if (options_.real_time_factor > 0) {
      const auto wall = wall0 + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                    static_cast<double>(next) / options_.real_time_factor));
      while (!stop_requested() && std::chrono::steady_clock::now() < wall)
        if (waitset_.wait(std::min<std::chrono::nanoseconds>(wall - std::chrono::steady_clock::now(),
                                                             std::chrono::milliseconds(50)))) {
          take_commands(t);
          if (options_.lockstep) take_answers();
        }
    }
    take_commands(t);  // a command that arrives while sim time stands at t applies from t on
  }

  std::int64_t end_ns() const {
    return options_.duration_s ? nanoseconds_from_seconds(*options_.duration_s) : INT64_MAX;
  }

  PlantReport run_sim() {
    const std::int64_t step = nanoseconds_from_seconds(options_.clock_step_s);
    const std::int64_t end = end_ns();
    const auto wall0 = std::chrono::steady_clock::now();
    std::int64_t t = 0;
    for (;;) {
      publish_instant(t);
      if (t >= end || stop_requested()) break;
      pace_until(wall0, t, t + step);
      t = std::min(t + step, end);
      if (stop_requested()) break;
    }
    finish(1e-9 * static_cast<double>(t));
    return report_;
  }

  void say(const std::string& line) const {
    if (log_) log_(line);
  }

  /// Lockstep: reads the nodes' answers.
  void take_answers() {
    for (PlantRobot& r : robots_) {
      for (const Received<wire::Ready>& m : r.ready->take()) {
        NodeAnswer& a = r.answer;
        ++report_.ready;
        // A count that went down is a new instance of the node (restarted): its commands so
        // far are taken to be those applied since the previous answer.
        if (a.heard && m.message.commands < a.commands) a.taken_base = r.taken - std::min(r.taken, m.message.commands);
        a.until = nanoseconds_of(m.message.until);
        a.commands = m.message.commands;
        if (a.heard && !a.waited_for) say(fmt::format("cotrack plant: robot {}'s node answers the clock again", r.id));
        a.heard = true;
        a.waited_for = true;
      }
    }
  }

  /// Lockstep: whether robot r's node lets the clock leave t.
  static bool released(const PlantRobot& r, std::int64_t t) {
    const NodeAnswer& a = r.answer;
    return !a.waited_for || (a.heard && a.until > t && r.taken - a.taken_base >= a.commands);
  }

  /// Lockstep: waits (bounded) until every node waited for has released t, applying the
  /// commands that arrive meanwhile from t on.
  void wait_for_nodes(std::int64_t t) {
    using Wall = std::chrono::steady_clock;
    const auto began = Wall::now();
    auto repeated = began;
    for (;;) {
      take_answers();
      take_commands(t);
      bool all = true, any_unheard = false;
      for (const PlantRobot& r : robots_) {
        all = all && released(r, t);
        any_unheard = any_unheard || (!r.answer.heard && r.answer.waited_for);
        if (!started_ && r.odom.matched_readers() < options_.odom_readers) all = false, any_unheard = true;
      }
      if (all) started_ = true;
      if (all || stop_requested()) return;
      const auto now = Wall::now();
      const double limit = any_unheard ? options_.startup_timeout_s : options_.lockstep_timeout_s;
      if (now - began > std::chrono::duration<double>(limit)) {
        started_ = true;
        for (PlantRobot& r : robots_)
          if (!released(r, t)) {
            r.answer.waited_for = false;
            ++report_.left_behind;
            say(fmt::format("cotrack plant: t = {:.3f} s: robot {}'s node did not answer the clock for {} s: "
                            "going on without it until it does",
                            1e-9 * static_cast<double>(t), r.id, limit));
          }
        return;
      }
      // A process that joins (or rejoins) late has missed the messages of t: repeat them (a
      // node ignores odometry it already has).
      if (now - repeated > std::chrono::milliseconds(50)) {
        if (t == last_odometry_ns_) publish_odometry(t);
        publish_clock(t);
        repeated = now;
      }
      waitset_.wait(std::chrono::milliseconds(10));
    }
  }

  PlantReport run_lockstep() {
    const std::int64_t end = end_ns();
    const auto wall0 = std::chrono::steady_clock::now();
    std::int64_t t = 0;
    for (;;) {
      publish_instant(t);
      if (t >= end || stop_requested()) break;
      wait_for_nodes(t);
      if (stop_requested()) break;
      // Straight to the next instant anything is due.
      std::int64_t next = std::min(next_odom_ns_, end);
      for (const PlantRobot& r : robots_)
        if (r.answer.waited_for && r.answer.heard) next = std::min(next, r.answer.until);
      next = std::max(next, t + 1);
      pace_until(wall0, t, next);
      t = next;
    }
    finish(1e-9 * static_cast<double>(t));
    return report_;
  }

  const Participant& participant_;
  PlantOptions options_;
  void (*log_)(const std::string&);
  bool accept_foreign_;
  std::int64_t last_odometry_ns_ = INT64_MIN;
  std::int64_t last_tf_ns_ = INT64_MIN;
  std::int64_t next_odom_ns_ = 0;  // sim time: the next odometry instant, odom_index_ periods on
  std::int64_t odom_index_ = 0;
  bool started_ = false;  // lockstep: the clock has left 0
  WaitSet waitset_;
  std::vector<PlantRobot> robots_;
  std::unique_ptr<Writer<wire::Clock>> clock_;
  RosGraph graph_;
  std::size_t node_ = 0;
  TfWriter tf_;
  ForeignWriterWatch foreign_;
  PlantReport report_;
};

}  // namespace

PlantReport run_plant(const Participant& participant, const Scenario& scenario, const PlantOptions& options,
                      void (*log)(const std::string&)) {
  validate(options, scenario);
  Plant plant(participant, scenario, options, log);
  return plant.run();
}

nlohmann::ordered_json to_json(const PlantReport& r) {
  return {{"commands", r.commands},
          {"rejected", r.rejected},
          {"saturated", r.saturated},
          {"odometry", r.odometry},
          {"clock", r.clock},
          {"ready", r.ready},
          {"left_behind", r.left_behind},
          {"foreign_writers", r.foreign_writers},
          {"refused_foreign", r.refused_foreign},
          {"ran_s", r.ran_s}};
}

void check_odom_lead(double lead_s, double odom_rate_hz) {
  const double period_s = 1.0 / odom_rate_hz;
  if (!(lead_s >= 0) || !(lead_s < period_s))
    throw InputError({"--odom-lead", 0, ""}, fmt::format("expected seconds in [0, {}) (one odometry period)", period_s));
}

double odom_lead_between_bursts_s(double odom_rate_hz, double command_rate_hz) {
  return std::min(0.5 / odom_rate_hz, 0.25 / command_rate_hz);  // see the header
}

}  // namespace cotrack::runtime
