#pragma once
// A running fleet, live, over the Foxglove WebSocket protocol (runtime/foxglove_server.hpp):
// `cotrack view --live` and `cotrack launch --view PORT` (docs/viewer.md, "Live").
//
// A participant of its own subscribes to every topic of the fleet (runtime/fleet_topics.hpp,
// with rt/clock and rt/tf, rt/tf_static) and forwards each sample, the bytes as they came
// over DDS, on a `cdr` channel of its ROS name with the `ros2msg` schema a recording carries
// (runtime/ros2_mcap.hpp's ros2msg_definition: the text rosbag2 and foxglove_bridge give).
// Channel id = 1 + the topic's index in FleetTopicReaders::topics(). The transient-local
// topics (the origin, /tf_static) are latched: a client that subscribes later still gets the
// newest message of each of their publishers.
//
// It also feeds what it hears to a FleetMonitor (runtime/fleet_monitor.hpp, the computation of
// `cotrack monitor`) and publishes cotrack's own `json` channels:
//   /cotrack/fleet    latched: {"scenario": the scenario as the viewer draws it (given by the
//                     caller; null if not), "odometry": {ROS topic: robot id, 0 the leader},
//                     "errors": "/cotrack/errors", "events": "/cotrack/events"}
//   /cotrack/errors   one per sampling instant t_k = k·T0 the odometry of every node covers:
//                     {"t": t_k (s since the origin), "E": E(t_k), "errors": [{"robot", "ex",
//                     "ey", "etheta", "norm"}]} — errors.csv's numbers
//   /cotrack/events   each monitor alarm as it fires: {t_s, robot, rule, value, limit}
// The monitor's clock is the fleet's: rt/clock when the leader's origin is on the sim clock,
// the system clock otherwise; nothing is evaluated before the origin is heard.
//
// Receive timestamps (messageData) are when the bridge took the sample, on the system clock.
// The server's one thread does it all: every 20 ms it takes what waits on the readers the DDS
// waitset names, feeds the monitor, and queues the lot at once for the clients, whose frames
// are then written in one socket write each (runtime/foxglove_server.hpp). One wake-up of one
// thread per 20 ms, however many samples: no hand-over between threads, and nothing for DDS's
// receive thread to wake. A sample waits at most 20 ms to be taken. The per-client queues are
// bounded (a slow client loses its oldest messages, counted) and socket writes never block,
// so no client can hold DDS reception up.

#include <cstdint>
#include <exception>
#include <memory>
#include <string>

#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/foxglove_server.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

inline constexpr const char* kLiveFleetTopic = "/cotrack/fleet";
inline constexpr const char* kLiveErrorsTopic = "/cotrack/errors";
inline constexpr const char* kLiveEventsTopic = "/cotrack/events";

struct LiveBridgeOptions {
  std::uint32_t domain = 0;
  std::string robot_prefix = "robot";
  CmdVelType cmd_vel = CmdVelType::twist;
  ParticipantSecurity security;
  FoxgloveServerOptions server;
  /// The scenario as the viewer draws it (view/run_catalog.hpp's scenario_view_json, dumped),
  /// for /cotrack/fleet; empty: null.
  std::string scenario_json;
};

struct LiveBridgeStats {
  std::uint64_t samples = 0;   ///< DDS samples taken and forwarded
  std::uint64_t errors = 0;    ///< /cotrack/errors messages
  std::uint64_t events = 0;    ///< /cotrack/events messages
  std::uint64_t sent = 0;      ///< message frames written to clients
  std::uint64_t dropped = 0;   ///< message frames dropped from full client queues
  std::size_t clients = 0;
};

class LiveBridge {
 public:
  /// Joins the domain, subscribes, binds the server and starts. InputError for a port that
  /// cannot be bound (naming options.server.key) or DDS that cannot start.
  LiveBridge(const Scenario& scenario, LiveBridgeOptions options);
  ~LiveBridge();
  LiveBridge(const LiveBridge&) = delete;
  LiveBridge& operator=(const LiveBridge&) = delete;

  unsigned short port() const noexcept;
  /// The robots' odometry readers that have matched a writer (a launch starts its leader once
  /// every base is heard, this bridge's readers included).
  std::size_t robot_odometry_matched() const;
  LiveBridgeStats stats() const;
  /// Stops the server (and with it the taking); an error met while taking is thrown here.
  void stop();

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace cotrack::runtime
