#include "cotrack/runtime/plant.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "cotrack/error.hpp"
#include "cotrack/model/arc.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/stop.hpp"

namespace cotrack::runtime {

Pose SimulatedBase::pose_at(std::int64_t t_ns) const {
  return advance_along_arc(pose_, u_, 1e-9 * static_cast<double>(t_ns - since_ns_));
}

void SimulatedBase::command(const Velocity& u, std::int64_t t_ns) {
  t_ns = std::max(t_ns, since_ns_);
  pose_ = pose_at(t_ns);
  since_ns_ = t_ns;
  u_ = u;
}

void validate(const PlantOptions& o, const Scenario& s) {
  if (!(o.odom_rate_hz > 0) || !std::isfinite(o.odom_rate_hz) || o.odom_rate_hz > 10000)
    throw InputError({"--rate", 0, ""}, "expected an odometry rate in (0, 10000] Hz");
  if (o.clock == ClockSource::sim) {
    if (!(o.clock_step_s >= 1e-6) || !(o.clock_step_s <= 1.0))
      throw InputError({"--clock-step", 0, ""}, "expected a step of the simulated clock in [1e-6, 1] s");
    if (1.0 / o.odom_rate_hz < o.clock_step_s * (1 - 1e-9))
      throw InputError({"--rate", 0, ""}, "the odometry period is shorter than the clock step");
    if (!(o.real_time_factor >= 0) || !std::isfinite(o.real_time_factor))
      throw InputError({"--real-time-factor", 0, ""}, "expected a factor ≥ 0 (0: as fast as possible)");
  }
  if (o.duration_s && (!(*o.duration_s > 0) || !std::isfinite(*o.duration_s)))
    throw InputError({"--duration", 0, ""}, "expected a positive number of seconds");
  for (int id : o.robots)
    if (id < 1 || id > s.num_robots())
      throw InputError({"--robots", 0, ""}, "robot " + std::to_string(id) + " is not in the scenario");
  TopicNames{o.robot_prefix};
}

namespace {

/// One robot of the plant: its base, its odometry writer and its command reader.
struct PlantRobot {
  int id;
  SimulatedBase base;
  Writer<wire::Odometry> odom;
  CmdVelReader cmd_vel;
  std::string child_frame;
};

class Plant {
 public:
  Plant(const Participant& p, const Scenario& s, const PlantOptions& o) : options_(o), waitset_(p) {
    const TopicNames names(o.robot_prefix);
    std::vector<int> ids = o.robots;
    if (ids.empty())
      for (int i = 1; i <= s.num_robots(); ++i) ids.push_back(i);
    robots_.reserve(ids.size());
    for (int id : ids) {
      PlantRobot r{id, SimulatedBase(s.robots[static_cast<std::size_t>(id - 1)].initial_pose, 0),
                   Writer<wire::Odometry>(p, names.odom(id), QosProfile::publish_default()),
                   CmdVelReader(p, names.cmd_vel(id), o.cmd_vel), names.robot_name(id) + "/base_link"};
      r.cmd_vel.attach_to(waitset_);
      robots_.push_back(std::move(r));
    }
    if (o.clock == ClockSource::sim)
      clock_ = std::make_unique<Writer<wire::Clock>>(p, TopicNames::clock(), QosProfile::publish_default());
  }

  PlantReport run() { return options_.clock == ClockSource::sim ? run_sim() : run_real(); }

 private:
  /// Applies every command waiting; at_ns: when (nullopt: when each was taken).
  void take_commands(std::optional<std::int64_t> at_ns) {
    for (PlantRobot& r : robots_) {
      for (const CmdVelReader::Command& c : r.cmd_vel.take()) {
        r.base.command(c.u, at_ns ? *at_ns : c.taken_at_ns);
        ++report_.commands;
      }
    }
  }

  void publish_odometry(std::int64_t t_ns) {
    const wire::Time stamp = time_from_nanoseconds(t_ns);
    for (PlantRobot& r : robots_) {
      r.odom.write(odometry_of(r.base.pose_at(t_ns), r.base.velocity(), stamp, "world", r.child_frame));
      ++report_.odometry;
    }
  }

  void finish(double ran_s) {
    report_.ran_s = ran_s;
    for (const PlantRobot& r : robots_) report_.rejected += r.cmd_vel.rejected();
  }

  PlantReport run_real() {
    const std::int64_t t0 = system_now_ns();
    for (PlantRobot& r : robots_) r.base = SimulatedBase(r.base.pose_at(r.base.since_ns()), t0);
    const auto period = static_cast<std::int64_t>(std::llround(1e9 / options_.odom_rate_hz));
    const std::int64_t end =
        options_.duration_s ? t0 + nanoseconds_from_seconds(*options_.duration_s) : INT64_MAX;
    std::int64_t n = 0;
    std::int64_t now = t0;
    while (!stop_requested() && now < end) {
      const std::int64_t target = std::min(t0 + n * period, end);
      while (!stop_requested() && (now = system_now_ns()) < target) {
        waitset_.wait(std::chrono::nanoseconds(std::min<std::int64_t>(target - now, 50'000'000)));
        take_commands(std::nullopt);
      }
      if (stop_requested()) break;
      take_commands(std::nullopt);
      now = system_now_ns();
      publish_odometry(now);
      // The next multiple of the period after now (falling behind skips instants, never bunches them).
      n = std::max(n + 1, (now - t0) / period + 1);
    }
    finish(1e-9 * static_cast<double>(system_now_ns() - t0));
    return report_;
  }

  PlantReport run_sim() {
    const std::int64_t step = nanoseconds_from_seconds(options_.clock_step_s);
    const std::int64_t period = static_cast<std::int64_t>(std::llround(1e9 / options_.odom_rate_hz));
    const std::int64_t end = options_.duration_s ? nanoseconds_from_seconds(*options_.duration_s) : INT64_MAX;
    const auto wall0 = std::chrono::steady_clock::now();
    std::int64_t t = 0;
    std::int64_t next_odom = 0;
    std::int64_t odom_index = 0;
    for (;;) {
      if (t >= next_odom) {
        publish_odometry(t);
        next_odom = ++odom_index * period;
      }
      clock_->write(wire::Clock{time_from_nanoseconds(t)});
      ++report_.clock;
      if (t >= end || stop_requested()) break;
      if (options_.real_time_factor > 0) {
        const auto wall = wall0 + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                      static_cast<double>(t + step) / options_.real_time_factor));
        while (!stop_requested() && std::chrono::steady_clock::now() < wall)
          if (waitset_.wait(std::min<std::chrono::nanoseconds>(wall - std::chrono::steady_clock::now(),
                                                               std::chrono::milliseconds(50))))
            take_commands(t);
      }
      take_commands(t);  // a command that arrives while sim time stands at t applies from t on
      t = std::min(t + step, end);
      if (stop_requested()) break;
    }
    finish(1e-9 * static_cast<double>(t));
    return report_;
  }

  PlantOptions options_;
  WaitSet waitset_;
  std::vector<PlantRobot> robots_;
  std::unique_ptr<Writer<wire::Clock>> clock_;
  PlantReport report_;
};

}  // namespace

PlantReport run_plant(const Participant& participant, const Scenario& scenario, const PlantOptions& options) {
  validate(options, scenario);
  Plant plant(participant, scenario, options);
  return plant.run();
}

}  // namespace cotrack::runtime
