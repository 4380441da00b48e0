#include "cotrack/runtime/node_report.hpp"

#include <cmath>
#include <fstream>
#include <string>

#include "cotrack/error.hpp"

namespace cotrack::runtime {
namespace {

using Json = nlohmann::ordered_json;

/// A quantile's value, none for NaN (a quantile of an empty sample).
std::optional<double> value_of(double q) { return std::isnan(q) ? std::nullopt : std::optional<double>(q); }

Json json_of(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

NodeEvent::Kind event_kind_of(const std::string& name, const std::string& source) {
  for (const NodeEvent::Kind k :
       {NodeEvent::Kind::stale, NodeEvent::Kind::recovered, NodeEvent::Kind::lost_path, NodeEvent::Kind::regained_path,
        NodeEvent::Kind::odom_timeout, NodeEvent::Kind::odom_back, NodeEvent::Kind::skipped_samples})
    if (name == event_name(k)) return k;
  throw InputError({source, 0, "events[].kind"}, "unknown event '" + name + "'");
}

/// Reads key `key` of `j` into `out` unless it is absent or null; InputError for a wrong type.
template <class T>
void read(const Json& j, const char* key, T& out, const std::string& source) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return;
  try {
    out = it->template get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError({source, 0, key}, "a value of the wrong type: " + it->dump());
  }
}

void read(const Json& j, const char* key, std::optional<double>& out, const std::string& source) {
  double v = NAN;
  read(j, key, v, source);
  out = value_of(v);
}

}  // namespace

NodeReport node_report_of(const NodeProcessReport& r, std::size_t hosted, double process_cpu_s) {
  const NodeStats& s = r.stats;
  NodeReport o;
  o.robot = r.robot;
  o.samples = s.samples;
  o.gathered_all = s.gathered_all;
  o.missed = s.missed;
  o.missed_by_neighbour = s.missed_by_neighbour;
  o.received = s.received;
  o.dropped = s.dropped;
  o.ignored = s.ignored;
  o.refused_ahead = s.refused_ahead;
  o.refused_jump = s.refused_jump;
  o.foreign_writers = r.foreign_writers;
  o.refused_foreign = r.refused_foreign;
  o.commands = s.commands;
  o.safe_stops = s.safe_stops;
  o.own_pose_advanced = s.own_pose_advanced;
  o.sample_0_sent_ahead = s.sample_0_sent_ahead;
  o.first_latch_wait_s = s.first_latch_wait_s;
  o.latch_lag_p50_s = value_of(quantile(s.latch_lag_s, 0.5));
  o.latch_lag_p99_s = value_of(quantile(s.latch_lag_s, 0.99));
  o.sample_jitter_p50_s = value_of(quantile(s.sample_jitter_s, 0.5));
  o.sample_jitter_p99_s = value_of(quantile(s.sample_jitter_s, 0.99));
  o.odom_to_cmd_vel_p50_s = value_of(quantile(s.odom_to_command_s, 0.5));
  o.odom_to_cmd_vel_p99_s = value_of(quantile(s.odom_to_command_s, 0.99));
  o.late_arrivals = s.late_arrivals;
  o.late_written_p50_s = value_of(quantile(s.late_written_s, 0.5));
  o.late_written_max_s = value_of(quantile(s.late_written_s, 1.0));
  o.gathers_extended = s.gathers_extended;
  o.stamp_offset_mean_s = r.clock_offset_s;
  o.ready_sent = r.ready_sent;
  o.holds_expired = r.holds_expired;
  o.realtime = r.realtime;
  o.control_threads = r.control_threads;
  o.sched_slice_s = r.sched_slice_s;
  o.pose_wrong_frame = r.pose_wrong_frame;
  o.pose_without_origin = r.pose_without_origin;
  o.events = r.events;
  o.cpu_s = process_cpu_s / static_cast<double>(hosted);
  o.robots_in_process = hosted;
  o.process_cpu_s = process_cpu_s;
  return o;
}

Json to_json(const NodeReport& r) {
  Json missed = Json::object();
  for (const auto& [j, count] : r.missed_by_neighbour) missed[j == 0 ? "leader" : std::to_string(j)] = count;
  Json events = Json::array();
  for (const NodeEvent& e : r.events) {
    Json j = {{"t_s", e.t_s}, {"kind", event_name(e.kind)}};
    if (e.kind == NodeEvent::Kind::stale || e.kind == NodeEvent::Kind::recovered) j["neighbour"] = e.neighbour;
    if (e.kind == NodeEvent::Kind::skipped_samples) j["count"] = e.count;
    events.push_back(std::move(j));
  }
  return {{"robot", r.robot},
          {"samples", r.samples},
          {"gathered_all", r.gathered_all},
          {"missed", r.missed},
          {"missed_by_neighbour", missed},
          {"received", r.received},
          {"dropped", r.dropped},
          {"ignored", r.ignored},
          {"refused_ahead", r.refused_ahead},
          {"refused_jump", r.refused_jump},
          {"foreign_writers", r.foreign_writers},
          {"refused_foreign", r.refused_foreign},
          {"commands", r.commands},
          {"safe_stops", r.safe_stops},
          {"own_pose_advanced", r.own_pose_advanced},
          {"sample_0_sent_ahead", r.sample_0_sent_ahead},
          {"first_latch_wait_s", r.first_latch_wait_s},
          {"latch_lag_p50_s", json_of(r.latch_lag_p50_s)},
          {"latch_lag_p99_s", json_of(r.latch_lag_p99_s)},
          {"sample_jitter_p50_s", json_of(r.sample_jitter_p50_s)},
          {"sample_jitter_p99_s", json_of(r.sample_jitter_p99_s)},
          {"odom_to_cmd_vel_p50_s", json_of(r.odom_to_cmd_vel_p50_s)},
          {"odom_to_cmd_vel_p99_s", json_of(r.odom_to_cmd_vel_p99_s)},
          {"late_arrivals", r.late_arrivals},
          {"late_written_p50_s", json_of(r.late_written_p50_s)},
          {"late_written_max_s", json_of(r.late_written_max_s)},
          {"gathers_extended", r.gathers_extended},
          {"stamp_offset_mean_s", r.stamp_offset_mean_s},
          {"ready_sent", r.ready_sent},
          {"holds_expired", r.holds_expired},
          {"realtime", r.realtime},
          {"control_threads", r.control_threads},
          {"sched_slice_s", r.sched_slice_s},
          {"pose_wrong_frame", r.pose_wrong_frame},
          {"pose_without_origin", r.pose_without_origin},
          {"events", events},
          // A robot's share of its process's CPU (the process's, when it hosts only this robot).
          {"cpu_s", r.cpu_s},
          {"robots_in_process", r.robots_in_process},
          {"process_cpu_s", r.process_cpu_s}};
}

NodeReport node_report_from_json(const Json& j, const std::string& source) {
  if (!j.is_object()) throw InputError({source, 0, ""}, "expected a JSON object");
  NodeReport r;
  read(j, "robot", r.robot, source);
  read(j, "samples", r.samples, source);
  read(j, "gathered_all", r.gathered_all, source);
  read(j, "missed", r.missed, source);
  if (const auto m = j.find("missed_by_neighbour"); m != j.end() && m->is_object())
    for (const auto& [key, count] : m->items()) {
      int who = 0;
      if (key != "leader") {
        std::size_t used = 0;
        try {
          who = std::stoi(key, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != key.size() || who < 1)
          throw InputError({source, 0, "missed_by_neighbour"}, "expected 'leader' or a robot id, got '" + key + "'");
      }
      std::uint64_t c = 0;
      read(m.value(), key.c_str(), c, source);
      r.missed_by_neighbour.emplace_back(who, c);
    }
  read(j, "received", r.received, source);
  read(j, "dropped", r.dropped, source);
  read(j, "ignored", r.ignored, source);
  read(j, "refused_ahead", r.refused_ahead, source);
  read(j, "refused_jump", r.refused_jump, source);
  read(j, "foreign_writers", r.foreign_writers, source);
  read(j, "refused_foreign", r.refused_foreign, source);
  read(j, "commands", r.commands, source);
  read(j, "safe_stops", r.safe_stops, source);
  read(j, "own_pose_advanced", r.own_pose_advanced, source);
  read(j, "sample_0_sent_ahead", r.sample_0_sent_ahead, source);
  read(j, "first_latch_wait_s", r.first_latch_wait_s, source);
  read(j, "latch_lag_p50_s", r.latch_lag_p50_s, source);
  read(j, "latch_lag_p99_s", r.latch_lag_p99_s, source);
  read(j, "sample_jitter_p50_s", r.sample_jitter_p50_s, source);
  read(j, "sample_jitter_p99_s", r.sample_jitter_p99_s, source);
  read(j, "odom_to_cmd_vel_p50_s", r.odom_to_cmd_vel_p50_s, source);
  read(j, "odom_to_cmd_vel_p99_s", r.odom_to_cmd_vel_p99_s, source);
  read(j, "late_arrivals", r.late_arrivals, source);
  read(j, "late_written_p50_s", r.late_written_p50_s, source);
  read(j, "late_written_max_s", r.late_written_max_s, source);
  read(j, "gathers_extended", r.gathers_extended, source);
  read(j, "stamp_offset_mean_s", r.stamp_offset_mean_s, source);
  read(j, "ready_sent", r.ready_sent, source);
  read(j, "holds_expired", r.holds_expired, source);
  read(j, "realtime", r.realtime, source);
  read(j, "control_threads", r.control_threads, source);
  read(j, "sched_slice_s", r.sched_slice_s, source);
  read(j, "pose_wrong_frame", r.pose_wrong_frame, source);
  read(j, "pose_without_origin", r.pose_without_origin, source);
  if (const auto ev = j.find("events"); ev != j.end() && ev->is_array())
    for (const Json& e : *ev) {
      NodeEvent x{NodeEvent::Kind::stale};
      std::string kind;
      read(e, "kind", kind, source);
      x.kind = event_kind_of(kind, source);
      read(e, "t_s", x.t_s, source);
      read(e, "neighbour", x.neighbour, source);
      read(e, "count", x.count, source);
      r.events.push_back(x);
    }
  read(j, "cpu_s", r.cpu_s, source);
  read(j, "robots_in_process", r.robots_in_process, source);
  read(j, "process_cpu_s", r.process_cpu_s, source);
  return r;
}

std::optional<NodeReport> read_node_report(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  const Json j = Json::parse(in, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return node_report_from_json(j, path.string());
}

}  // namespace cotrack::runtime
