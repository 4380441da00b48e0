#include "cotrack/runtime/live_bridge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "cotrack/runtime/cdr.hpp"
#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/fleet_monitor.hpp"
#include "cotrack/runtime/fleet_topics.hpp"
#include "cotrack/runtime/monitor_report.hpp"
#include "cotrack/runtime/ros2_mcap.hpp"
#include "cotrack/runtime/ros_bindings.hpp"
#include "cotrack/runtime/tf.hpp"

namespace cotrack::runtime {
namespace {

using nlohmann::json;

constexpr std::chrono::milliseconds kGather{2};

const char* kFleetSchema = R"({"type":"object","properties":{"scenario":{"type":["object","null"]},)"
                           R"("odometry":{"type":"object","additionalProperties":{"type":"integer"}},)"
                           R"("errors":{"type":"string"},"events":{"type":"string"}}})";
const char* kErrorsSchema =
    R"({"type":"object","properties":{"t":{"type":"number"},"E":{"type":"number"},"errors":{"type":"array","items":)"
    R"({"type":"object","properties":{"robot":{"type":"integer"},"ex":{"type":"number"},"ey":{"type":"number"},)"
    R"("etheta":{"type":"number"},"norm":{"type":"number"}}}}}})";
const char* kEventsSchema = R"({"type":"object","properties":{"t_s":{"type":"number"},"robot":{"type":"integer"},)"
                            R"("rule":{"type":"string"},"value":{"type":"number"},"limit":{"type":"number"}}})";

std::vector<int> robot_ids_of(const Scenario& s) {
  std::vector<int> ids;
  for (const RobotSpec& r : s.robots) ids.push_back(r.id);
  return ids;
}

FleetTopicOptions topic_options(const LiveBridgeOptions& o, const RosBindings& bindings) {
  FleetTopicOptions t;
  t.bindings = bindings;
  t.robot_prefix = o.robot_prefix;
  t.cmd_vel = o.cmd_vel;
  t.clock = true;  // the monitor's clock under sim time; a channel of its own
  t.ready = false;
  t.started = false;
  t.tf = true;
  return t;
}

}  // namespace

struct LiveBridge::State {
  State(const Scenario& s, const LiveBridgeOptions& o)
      : scenario(s),
        bindings(resolve_ros_bindings(scenario, {o.robot_prefix, o.cmd_vel})),
        participant(o.domain, RosDistro::jazzy, o.security),
        readers(participant, robot_ids_of(scenario), topic_options(o, bindings)),
        monitor(scenario, MonitorLimits::of(scenario)) {
    for (const RosBinding& b : bindings.robots)
      inputs.emplace(b.robot, PoseInput(b, scenario.robots.at(static_cast<std::size_t>(b.robot - 1)).initial_pose));
  }
  Scenario scenario;  // the monitor refers to it
  RosBindings bindings;
  /// Each robot's poses made world poses as its node makes them (REP 105: the odom frame's
  /// origin from its node's /tf_static, or fixed by the same rule from its first odometry).
  std::map<int, PoseInput> inputs;
  Participant participant;
  FleetTopicReaders readers;
  FleetMonitor monitor;
  std::unique_ptr<FoxgloveServer> server;
  std::uint32_t fleet_channel = 0, errors_channel = 0, events_channel = 0;
  std::map<int, int> node_of_robot;  // robot id → the monitor's node (0 the leader)
  std::optional<TimeOrigin> origin;
  std::optional<std::int64_t> clock_ns;
  std::atomic<std::uint64_t> samples{0}, errors{0}, events{0};
  std::exception_ptr error;
};

LiveBridge::LiveBridge(const Scenario& scenario, LiveBridgeOptions options)
    : state_(std::make_unique<State>(scenario, options)) {
  State& st = *state_;
  std::vector<FoxgloveChannel> channels;
  json odometry = json::object();
  const auto& topics = st.readers.topics();
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const FleetTopic& t = topics[i];
    const bool latched = t.offered.durability == QosProfile::Durability::transient_local;
    channels.push_back({static_cast<std::uint32_t>(i + 1), ros_topic_of(t.dds_topic), "cdr", t.ros_type,
                        ros2msg_definition(t.ros_type), "ros2msg", latched});
    if (t.kind == FleetTopicKind::odometry) odometry[ros_topic_of(t.dds_topic)] = t.robot;
  }
  st.node_of_robot[0] = 0;
  for (std::size_t r = 0; r < st.scenario.robots.size(); ++r) st.node_of_robot[st.scenario.robots[r].id] = static_cast<int>(r + 1);
  const auto next = static_cast<std::uint32_t>(topics.size() + 1);
  st.fleet_channel = next, st.errors_channel = next + 1, st.events_channel = next + 2;
  channels.push_back({st.fleet_channel, kLiveFleetTopic, "json", "cotrack.Fleet", kFleetSchema, "jsonschema", true});
  channels.push_back({st.errors_channel, kLiveErrorsTopic, "json", "cotrack.FormationErrors", kErrorsSchema, "jsonschema", false});
  channels.push_back({st.events_channel, kLiveEventsTopic, "json", "cotrack.MonitorEvent", kEventsSchema, "jsonschema", false});
  st.server = std::make_unique<FoxgloveServer>(std::move(channels), options.server);
  const json fleet = {{"scenario", options.scenario_json.empty() ? json() : json::parse(options.scenario_json)},
                      {"odometry", odometry},
                      {"errors", kLiveErrorsTopic},
                      {"events", kLiveEventsTopic}};
  st.server->publish(st.fleet_channel, static_cast<std::uint64_t>(system_now_ns()), fleet.dump());
  thread_ = std::thread([this] { run(); });
}

LiveBridge::~LiveBridge() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (state_->server) state_->server->stop();
}

unsigned short LiveBridge::port() const noexcept { return state_->server->port(); }

std::size_t LiveBridge::robot_odometry_matched() const { return state_->readers.robot_odometry_matched(); }

LiveBridgeStats LiveBridge::stats() const {
  const State& st = *state_;
  return {st.samples.load(), st.errors.load(), st.events.load(), st.server->sent(), st.server->dropped(),
          st.server->clients()};
}

void LiveBridge::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  state_->server->stop();
  if (state_->error) std::rethrow_exception(std::exchange(state_->error, nullptr));
}

void LiveBridge::run() {
  State& st = *state_;
  const auto& topics = st.readers.topics();
  auto seconds_since_origin = [&](std::int64_t ns) { return 1e-9 * static_cast<double>(ns - st.origin->ns); };
  auto on_sample = [&](std::size_t ti, std::span<const std::uint8_t> bytes, std::int64_t, std::int64_t taken_ns,
                       std::uint64_t publisher) {
    st.server->publish(static_cast<std::uint32_t>(ti + 1), static_cast<std::uint64_t>(taken_ns), bytes, publisher);
    ++st.samples;
    const FleetTopic& t = topics[ti];
    switch (t.kind) {
      case FleetTopicKind::clock:
        if (const auto c = wire::decode<wire::Clock>(bytes.data(), bytes.size()); c.message)
          st.clock_ns = std::max(st.clock_ns.value_or(INT64_MIN), nanoseconds_of(c.message->clock));
        break;
      case FleetTopicKind::origin:
        if (const auto o = wire::decode<wire::Origin>(bytes.data(), bytes.size()); o.message && !st.origin)
          st.origin = TimeOrigin{nanoseconds_of(o.message->stamp),
                                 o.message->clock == wire::Origin::kSim ? ClockSource::sim : ClockSource::system};
        break;
      case FleetTopicKind::odometry:
        if (!st.origin) break;
        if (const auto m = wire::decode<wire::Odometry>(bytes.data(), bytes.size()); m.message)
          if (const auto p = planar_of(*m.message); p && st.node_of_robot.count(t.robot)) {
            const double t_s = seconds_since_origin(p->stamp_ns);
            Pose world{p->x, p->y, p->yaw};
            if (const auto in = st.inputs.find(t.robot); in != st.inputs.end()) {
              const PoseInput::Result r = in->second.take(m.message->header.frame_id, world, t_s);
              if (r.verdict != PoseInput::Verdict::used) break;
              world = r.world;
            }
            st.monitor.on_odometry(st.node_of_robot[t.robot], t_s, world.x, world.y, world.theta, p->velocity);
          }
        break;
      case FleetTopicKind::broadcast:
        if (!st.origin) break;
        if (const auto m = wire::decode<wire::Broadcast>(bytes.data(), bytes.size()); m.message) {
          const bool sim = st.origin->source == ClockSource::sim;
          if (sim && !st.clock_ns) break;
          const double taken_s = seconds_since_origin(sim ? *st.clock_ns : taken_ns);
          st.monitor.on_broadcast(m.message->robot_id, m.message->k,
                                  seconds_since_origin(nanoseconds_of(m.message->header.stamp)), taken_s);
        }
        break;
      case FleetTopicKind::tf_static:
        if (const auto m = wire::decode<wire::TFMessage>(bytes.data(), bytes.size()); m.message)
          for (const wire::TransformStamped& tr : m.message->transforms) {
            const std::optional<double> yaw = yaw_from_quaternion(tr.transform.rotation);
            if (tr.header.frame_id != kWorldFrame || !yaw) continue;
            for (auto& [robot, in] : st.inputs)
              if (!in.origin() && in.binding().pose_source == PoseSource::odom && in.binding().pose_frame == tr.child_frame_id)
                in.set_origin(Pose{tr.transform.translation.x, tr.transform.translation.y, *yaw});
          }
        break;
      default: break;
    }
  };
  auto publish_sample = [&](const MonitorSample& s) {
    json errors = json::array();
    for (std::size_t i = 0; i < s.errors.size(); ++i) {
      const FormationError& e = s.errors[i];
      errors.push_back({{"robot", st.scenario.robots[i].id}, {"ex", e.ex}, {"ey", e.ey}, {"etheta", e.etheta},
                        {"norm", formation_error_norm(e)}});
    }
    const json j = {{"t", s.t}, {"E", s.max_error}, {"errors", std::move(errors)}};
    st.server->publish(st.errors_channel, static_cast<std::uint64_t>(system_now_ns()), j.dump());
    ++st.errors;
  };
  try {
    while (!stop_) {
      // A fleet publishes in bursts (every robot at each tick): once woken, a short gather lets
      // the burst arrive, so that it is taken and written together — one wake-up of this thread
      // and of the server's per burst rather than per sample (a 20-robot fleet sends ~3000
      // samples a second). It adds at most kGather to the latency.
      if (!st.readers.wait(DDS_MSECS(20)).empty()) {
        std::this_thread::sleep_for(kGather);
        st.readers.take(st.readers.wait(0), on_sample);
      }
      if (!st.origin) continue;
      std::optional<std::int64_t> now = st.origin->source == ClockSource::sim ? st.clock_ns : system_now_ns();
      if (!now) continue;
      for (const MonitorEvent& e : st.monitor.advance(seconds_since_origin(*now), publish_sample)) {
        st.server->publish(st.events_channel, static_cast<std::uint64_t>(system_now_ns()), to_json(e).dump());
        ++st.events;
      }
    }
  } catch (...) {
    st.error = std::current_exception();
  }
}

}  // namespace cotrack::runtime
