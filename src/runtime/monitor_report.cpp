#include "cotrack/runtime/monitor_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cotrack/analysis/quantile.hpp"

namespace cotrack::runtime {

namespace {

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : m;
}

std::vector<double> abs_of(std::vector<double> v) {
  for (double& x : v) x = std::abs(x);
  return v;
}

}  // namespace

nlohmann::ordered_json to_json(const MonitorEvent& e) {
  nlohmann::ordered_json j{{"t_s", e.t_s}, {"robot", e.robot}, {"rule", e.rule}, {"value", e.value}, {"limit", e.limit}};
  if (!e.detail.empty()) j["detail"] = e.detail;
  return j;
}

nlohmann::ordered_json monitor_report_json(const Scenario& s, bool sim_time, const FleetMonitor& m,
                                           const MonitorOutcome& outcome, const std::vector<std::string>& fail_on,
                                           bool failed) {
  nlohmann::ordered_json j;
  j["scenario"] = s.name;
  j["clock"] = sim_time ? "sim" : "system";
  j["ended"] = end_name(outcome.end);
  j["last_clock_s"] = outcome.last_clock_s;
  j["samples"] = m.samples();
  j["samples_skipped"] = m.skipped();
  const MonitorLimits& l = m.limits();
  j["limits"] = {{"period_s", l.period_s},
                 {"stale_after_s", l.stale_after_s},
                 {"sampling_tolerance_s", l.sampling_tolerance_s},
                 {"error_limit", l.error_limit}};
  if (m.last()) {
    const MonitorSample& last = *m.last();
    nlohmann::ordered_json robots = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < last.errors.size(); ++i) {
      const FormationError& e = last.errors[i];
      robots.push_back({{"robot", s.robots[i].id}, {"ex", e.ex}, {"ey", e.ey}, {"etheta", e.etheta},
                        {"norm", formation_error_norm(e)}});
    }
    j["final"] = {{"t_s", last.t}, {"max_error", last.max_error}, {"errors", robots}};
  } else {
    j["final"] = nullptr;
  }
  j["peak_max_error"] = m.peak_error();
  nlohmann::ordered_json odom = nlohmann::ordered_json::array();
  for (std::size_t r = 0; r < m.tracks().size(); ++r) odom.push_back({{"node", r}, {"messages", m.tracks()[r].heard().size()}});
  j["odometry"] = odom;
  nlohmann::ordered_json senders = nlohmann::ordered_json::array();
  for (const SenderStats& st : m.sender_stats()) {
    const std::vector<double> off = abs_of(st.offsets_s);
    std::vector<double> dev;
    for (double iv : st.intervals_s) dev.push_back(std::abs(iv - l.period_s));
    senders.push_back({{"robot", st.robot},
                       {"broadcasts", st.broadcasts},
                       {"samples_skipped", st.gaps},
                       {"last_stamp_s", st.last_stamp_s ? nlohmann::ordered_json(*st.last_stamp_s) : nullptr},
                       {"jitter_p50_s", quantile(off, 0.5)},
                       {"jitter_p99_s", quantile(off, 0.99)},
                       {"jitter_max_s", max_abs(st.offsets_s)},
                       {"interval_deviation_p99_s", quantile(dev, 0.99)},
                       {"interval_deviation_max_s", max_abs(dev)},
                       {"latency_p50_s", quantile(st.latencies_s, 0.5)},
                       {"latency_max_s", quantile(st.latencies_s, 1.0)},
                       {"max_age_s", st.max_age_s}});
  }
  j["senders"] = senders;
  // Per edge j → i: what the monitor heard of j's broadcasts, the same for every receiver of j
  // (the monitor sees the senders, not the receivers' deliveries).
  nlohmann::ordered_json edges = nlohmann::ordered_json::array();
  for (const Edge& e : s.graph.edges())
    for (const SenderStats& st : m.sender_stats())
      if (st.robot == e.from)
        edges.push_back({{"from", e.from},
                         {"to", e.to},
                         {"max_age_s", st.max_age_s},
                         {"latency_p50_s", quantile(st.latencies_s, 0.5)}});
  j["edges"] = edges;
  nlohmann::ordered_json alarms;
  for (const char* rule : kMonitorRules) {
    std::size_t fired = 0;
    for (const auto& e : m.events()) fired += e.rule == rule;
    alarms[rule] = {{"fired", fired}, {"violations", m.violations(rule)}};
  }
  j["alarms"] = alarms;
  j["theory"] = m.theory().summary_json();
  j["theory"]["age"]["measure"] =
      sim_time ? "a lower bound: the fleet's clock at the monitor's look before it took the broadcast - its stamp "
                 "(the monitor's own lag behind the fleet does not enter; a delay shorter than one look is not seen)"
               : "an upper bound: the monitor's take time - its stamp, on the system clock (the monitor's wake-up adds "
                 "to it)";
  j["fail_on"] = fail_on;
  j["failed"] = failed;
  j["rejected_messages"] = outcome.rejected;
  return j;
}

}  // namespace cotrack::runtime
