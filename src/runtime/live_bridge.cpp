#include "cotrack/runtime/live_bridge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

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

// How often the bridge takes what DDS has for it: every sample waits at most this long, and a
// 20-robot fleet's ~3400 samples a second are framed and written ~70 at a time, in one wake-up
// of one thread. 10 ms cost ~0.4 % of a core more on the bench for half the wait (docs/viewer.md,
// "What the server costs").
constexpr std::chrono::milliseconds kTick{20};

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

  /// What one tick forwards, handed to the server at once: the messages, their payloads one
  /// after the other in `burst_bytes`.
  struct Queued {
    std::uint32_t channel;
    std::uint64_t time_ns;
    std::size_t offset, size;
    std::uint64_t publisher;
  };
  std::vector<Queued> burst;
  std::vector<std::uint8_t> burst_bytes;
  std::vector<FoxgloveMessage> messages;

  double seconds_since_origin(std::int64_t ns) const { return 1e-9 * static_cast<double>(ns - origin->ns); }
  void queue(std::uint32_t channel, std::uint64_t time_ns, std::span<const std::uint8_t> bytes, std::uint64_t publisher);
  void queue_text(std::uint32_t channel, const std::string& text);
  void on_sample(std::size_t topic, std::span<const std::uint8_t> bytes, std::int64_t taken_ns, std::uint64_t publisher);
  void publish_sample(const MonitorSample& s);
  /// On the server's thread, every kTick: takes what waits, feeds the monitor, publishes.
  void tick();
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
  st.server->every(kTick, [&st] { st.tick(); });
}

LiveBridge::~LiveBridge() {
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
  state_->server->stop();
  if (state_->error) std::rethrow_exception(std::exchange(state_->error, nullptr));
}

void LiveBridge::State::queue(std::uint32_t channel, std::uint64_t time_ns, std::span<const std::uint8_t> bytes,
                              std::uint64_t publisher) {
  burst.push_back({channel, time_ns, burst_bytes.size(), bytes.size(), publisher});
  burst_bytes.insert(burst_bytes.end(), bytes.begin(), bytes.end());
}

void LiveBridge::State::queue_text(std::uint32_t channel, const std::string& text) {
  queue(channel, static_cast<std::uint64_t>(system_now_ns()),
        std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), 0);
}

void LiveBridge::State::on_sample(std::size_t ti, std::span<const std::uint8_t> bytes, std::int64_t taken_ns,
                                  std::uint64_t publisher) {
  queue(static_cast<std::uint32_t>(ti + 1), static_cast<std::uint64_t>(taken_ns), bytes, publisher);
  ++samples;
  const FleetTopic& t = readers.topics()[ti];
  switch (t.kind) {
    case FleetTopicKind::clock:
      if (const auto c = wire::decode<wire::Clock>(bytes.data(), bytes.size()); c.message)
        clock_ns = std::max(clock_ns.value_or(INT64_MIN), nanoseconds_of(c.message->clock));
      break;
    case FleetTopicKind::origin:
      if (const auto o = wire::decode<wire::Origin>(bytes.data(), bytes.size()); o.message && !origin)
        origin = TimeOrigin{nanoseconds_of(o.message->stamp),
                            o.message->clock == wire::Origin::kSim ? ClockSource::sim : ClockSource::system};
      break;
    case FleetTopicKind::odometry:
      if (!origin) break;
      if (const auto m = wire::decode<wire::Odometry>(bytes.data(), bytes.size()); m.message)
        if (const auto p = planar_of(*m.message); p && node_of_robot.count(t.robot)) {
          const double t_s = seconds_since_origin(p->stamp_ns);
          Pose world{p->x, p->y, p->yaw};
          if (const auto in = inputs.find(t.robot); in != inputs.end()) {
            const PoseInput::Result r = in->second.take(m.message->header.frame_id, world, t_s);
            if (r.verdict != PoseInput::Verdict::used) break;
            world = r.world;
          }
          monitor.on_odometry(node_of_robot[t.robot], t_s, world.x, world.y, world.theta, p->velocity);
        }
      break;
    case FleetTopicKind::broadcast:
      if (!origin) break;
      if (const auto m = wire::decode<wire::Broadcast>(bytes.data(), bytes.size()); m.message) {
        const bool sim = origin->source == ClockSource::sim;
        if (sim && !clock_ns) break;
        const double taken_s = seconds_since_origin(sim ? *clock_ns : taken_ns);
        monitor.on_broadcast(m.message->robot_id, m.message->k,
                             seconds_since_origin(nanoseconds_of(m.message->header.stamp)), taken_s);
      }
      break;
    case FleetTopicKind::tf_static:
      if (const auto m = wire::decode<wire::TFMessage>(bytes.data(), bytes.size()); m.message)
        for (const wire::TransformStamped& tr : m.message->transforms) {
          const std::optional<double> yaw = yaw_from_quaternion(tr.transform.rotation);
          if (tr.header.frame_id != kWorldFrame || !yaw) continue;
          for (auto& [robot, in] : inputs)
            if (!in.origin() && in.binding().pose_source == PoseSource::odom && in.binding().pose_frame == tr.child_frame_id)
              in.set_origin(Pose{tr.transform.translation.x, tr.transform.translation.y, *yaw});
        }
      break;
    default: break;
  }
}

void LiveBridge::State::publish_sample(const MonitorSample& s) {
  json list = json::array();
  for (std::size_t i = 0; i < s.errors.size(); ++i) {
    const FormationError& e = s.errors[i];
    list.push_back({{"robot", scenario.robots[i].id}, {"ex", e.ex}, {"ey", e.ey}, {"etheta", e.etheta},
                    {"norm", formation_error_norm(e)}});
  }
  const json j = {{"t", s.t}, {"E", s.max_error}, {"errors", std::move(list)}};
  queue_text(errors_channel, j.dump());
  ++errors;
}

void LiveBridge::State::tick() {
  if (error) return;
  try {
    // Only the readers the waitset names have samples (a 20-robot fleet has ~110 readers).
    readers.take(readers.wait(0), [this](std::size_t ti, std::span<const std::uint8_t> bytes, std::int64_t,
                                         std::int64_t taken_ns, std::uint64_t publisher) {
      on_sample(ti, bytes, taken_ns, publisher);
    });
    if (origin)
      if (const std::optional<std::int64_t> now =
              origin->source == ClockSource::sim ? clock_ns : std::optional(system_now_ns()))
        for (const MonitorEvent& e :
             monitor.advance(seconds_since_origin(*now), [this](const MonitorSample& s) { publish_sample(s); })) {
          queue_text(events_channel, to_json(e).dump());
          ++events;
        }
    if (burst.empty()) return;
    messages.clear();
    for (const Queued& q : burst)
      messages.push_back({q.channel, q.time_ns, std::span<const std::uint8_t>(burst_bytes.data() + q.offset, q.size),
                          q.publisher});
    server->publish(messages);
    burst.clear();
    burst_bytes.clear();
  } catch (...) {
    error = std::current_exception();  // stop() throws it; the server serves on, without samples
  }
}

}  // namespace cotrack::runtime
