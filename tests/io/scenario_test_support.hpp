#pragma once
// Shared by the io tests: a small valid scenario to edit one line at a time, a dump of
// a Scenario for whole-value comparison, and a check of an InputError's location.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "cotrack/io/scenario_file.hpp"

namespace cotrack::test {

// Line numbers matter: the error tests assert them. Keep one key per line.
inline const std::string kValid =
    "name: test\n"                                      // 1
    "leader:\n"                                         // 2
    "  pose: [0, 0, 0]\n"                               // 3
    "  v: \"1 + 0.1*sin(t)\"\n"                         // 4
    "  omega: \"0.5\"\n"                                // 5
    "robots:\n"                                         // 6
    "  - {id: 1, pose: [1, 0, 0]}\n"                    // 7
    "  - {id: 2, pose: [0, 1, 0], offset: [0, 1]}\n"    // 8
    "graph:\n"                                          // 9
    "  edges:\n"                                        // 10
    "    - [0, 1]\n"                                    // 11
    "    - [1, 2, 2.0]\n"                               // 12
    "controller:\n"                                     // 13
    "  law: sampled\n"                                  // 14
    "  kv: 1\n"                                         // 15
    "  komega: 0.5\n"                                   // 16
    "  period: 0.1\n"                                   // 17
    "simulation:\n"                                     // 18
    "  t_final: 10\n";                                  // 19

/// `text` with its only occurrence of `from` replaced by `to`.
inline std::string edit(std::string text, std::string_view from, std::string_view to) {
  const std::size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "no '" << from << "' in the text";
  if (pos == std::string::npos) return text;
  EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "'" << from << "' is not unique";
  return text.replace(pos, from.size(), to);
}

inline std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

/// Every field of the imperfections, in full precision.
inline std::string dump(const Imperfections& m) {
  const NetworkSpec& n = m.network;
  std::string out = "delay=" + number(n.delay_s.lo) + ".." + number(n.delay_s.hi) +
                    " loss_model=" + std::to_string(static_cast<int>(n.loss_model)) +
                    " p=" + number(n.loss_probability) + " ge=" + number(n.gilbert_elliott.p_gb) +
                    "," + number(n.gilbert_elliott.p_bg) + "," + number(n.gilbert_elliott.loss_good) +
                    "," + number(n.gilbert_elliott.loss_bad) +
                    " compensation=" + std::to_string(static_cast<int>(n.compensation)) + "\n";
  out += "noise=" + number(m.noise.sigma_x) + "," + number(m.noise.sigma_y) + "," +
         number(m.noise.sigma_theta) + "\n";
  out += "clocks=" + std::to_string(m.clocks.robots.size());
  for (const RobotClock& c : m.clocks.robots)
    out += " (" + number(c.phase_s) + "," + number(c.drift_ppm) + "," + number(c.jitter_s) + ")";
  out += "\n";
  for (const GraphMode& g : m.schedule.modes) {
    out += "mode from " + number(g.from_s) + ":";
    for (const Edge& e : g.edges)
      out += " " + std::to_string(e.from) + "->" + std::to_string(e.to) + " " + number(e.weight);
    out += "\n";
  }
  out += "repeat=" + (m.schedule.repeat_s ? number(*m.schedule.repeat_s) : "none");
  out += " link_failures=" + (m.schedule.link_failures ? number(m.schedule.link_failures->mean_up_s) +
                                                             "," + number(m.schedule.link_failures->mean_down_s)
                                                       : "none") + "\n";
  return out;
}

/// Every field of a scenario except `source`, in full precision.
inline std::string dump(const Scenario& s) {
  std::string out = "name=" + s.name + "\n";
  const Pose& l = s.leader.initial_pose();
  out += "leader=" + number(l.x) + "," + number(l.y) + "," + number(l.theta) + " v=" +
         s.leader.v0_expression().text() + " omega=" + s.leader.omega0_expression().text() +
         " v(0)=" + number(s.leader.v0(0)) + " omega(1)=" + number(s.leader.omega0(1)) + "\n";
  for (const RobotSpec& r : s.robots)
    out += "robot " + std::to_string(r.id) + "=" + number(r.initial_pose.x) + "," +
           number(r.initial_pose.y) + "," + number(r.initial_pose.theta) + " offset " +
           number(r.offset.px) + "," + number(r.offset.py) + "\n";
  for (const Edge& e : s.graph.edges())
    out += "edge " + std::to_string(e.from) + "->" + std::to_string(e.to) + " " + number(e.weight) + "\n";
  out += std::string("law=") + law_name(s.controller.law) + " kv=" + number(s.controller.gains.kv) +
         " komega=" + number(s.controller.gains.komega) + " period=" + number(s.controller.period_s) + "\n";
  out += "t_final=" + number(s.simulation.t_final_s) + " output=" + number(s.simulation.output_period_s) +
         " abs=" + number(s.simulation.abs_tolerance) + " rel=" + number(s.simulation.rel_tolerance) + "\n";
  out += "pe_window=" + (s.analysis.pe_window_s ? number(*s.analysis.pe_window_s) : "none") + "\n";
  out += "seed=" + std::to_string(s.seed) + "\n" + dump(s.imperfections);
  return out;
}

/// `yaml` loaded as the file test.yaml, with --set `overrides`.
inline Scenario load(std::string_view yaml, const std::vector<std::string>& overrides = {}) {
  return load_scenario_text(yaml, "test.yaml", overrides);
}

/// The InputError that loading `yaml` throws; a test failure if it throws nothing or
/// anything else.
inline InputError error_of(std::string_view yaml, const std::vector<std::string>& overrides = {},
                           const std::string& source = "test.yaml") {
  try {
    load_scenario_text(yaml, source, overrides);
    ADD_FAILURE() << "expected an InputError, the scenario loaded";
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected an InputError, got another exception: " << e.what();
  } catch (...) {
    ADD_FAILURE() << "expected an InputError, got a non-standard exception";
  }
  return InputError({}, "<none>");
}

/// The error names `file`, `line`, `key` and its message contains `fragment`.
inline ::testing::AssertionResult located(const InputError& e, const std::string& file, int line,
                                          const std::string& key, const std::string& fragment) {
  const SourceLocation& w = e.where();
  if (w.file != file || w.line != line || w.key != key ||
      e.message().find(fragment) == std::string::npos)
    return ::testing::AssertionFailure()
           << "got " << w.file << ":" << w.line << " key '" << w.key << "' message '"
           << e.message() << "'; expected " << file << ":" << line << " key '" << key
           << "' and a message containing '" << fragment << "'";
  if (std::string(e.what()).find('\n') != std::string::npos)
    return ::testing::AssertionFailure() << "message is not one line: " << e.what();
  return ::testing::AssertionSuccess();
}

/// Shorthand: the error of `yaml` is at test.yaml:line, `key`, and says `fragment`.
inline ::testing::AssertionResult fails_at(std::string_view yaml, int line, const std::string& key,
                                           const std::string& fragment) {
  return located(error_of(yaml), "test.yaml", line, key, fragment);
}

}  // namespace cotrack::test
