#include "targets.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/graph/generators.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/leader/expression.hpp"
#include "cotrack/study/sweep.hpp"

namespace cotrack::fuzz {
namespace {

[[noreturn]] void breach(const char* target, const std::string& what) {
  std::fprintf(stderr, "fuzz contract breached in %s: %s\n", target, what.c_str());
  std::abort();
}

/// Runs `f`; an InputError must be one line, anything else thrown is a breach.
template <typename F>
int contract(const char* target, F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string text = e.what();
    if (text.find('\n') != std::string::npos || text.find('\r') != std::string::npos)
      breach(target, "an InputError of more than one line: " + text);
  } catch (const std::exception& e) {
    breach(target, std::string("an exception that is not InputError: ") + e.what());
  } catch (...) {
    breach(target, "a non-standard exception");
  }
  return 0;
}

std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace

int scenario(const std::uint8_t* data, std::size_t size) {
  const std::string_view all = as_text(data, size);
  const std::size_t nul = all.find('\0');
  const std::string_view yaml = all.substr(0, nul);
  std::vector<std::string> sets;
  for (std::size_t at = nul; at != std::string_view::npos && at < all.size();) {
    const std::size_t next = all.find('\0', at + 1);
    sets.emplace_back(all.substr(at + 1, next == std::string_view::npos ? std::string_view::npos : next - at - 1));
    at = next;
  }
  return contract("scenario", [&] {
    LoadOptions lenient;
    lenient.require_spanning_tree = false;
    const Scenario s = load_scenario_text(yaml, "fuzz.yaml", sets, lenient);
    // What a loaded scenario promises: robots 1..N, a positive period and horizon.
    for (std::size_t i = 0; i < s.robots.size(); ++i)
      if (s.robots[i].id != static_cast<int>(i) + 1) breach("scenario", "robots not numbered 1..N");
    if (!(s.simulation.t_final_s > 0) || !(s.simulation.output_period_s > 0) || !(s.controller.gains.kv > 0))
      breach("scenario", "a loaded scenario with a non-positive horizon, output period or gain");
  });
}

int expression(const std::uint8_t* data, std::size_t size) {
  return contract("expression", [&] {
    const Expression e = Expression::of_time(std::string(as_text(data, size)), {"fuzz", 1, "leader.omega"});
    for (double t : {0.0, 0.5, 1.0, 100.0, 1e6}) {
      const double v = e(t);
      (void)v;  // any value, NaN included: the analysis checks finiteness where it matters
    }
    (void)e.derivative(1.0);
  });
}

int graph_file(const std::uint8_t* data, std::size_t size) {
  return contract("graph_file", [&] {
    const InAdjacency a = parse_graph_text(as_text(data, size), "fuzz.graph");
    if (a.num_robots < 1 || !a.has_spanning_tree_from_leader()) breach("graph_file", "accepted a graph without a spanning tree");
  });
}

int sweep_resume(const std::uint8_t* data, std::size_t size) {
  return contract("sweep_resume", [&] {
    const std::string header = "run,seed,controller.period,final_error,settling_time,decay_rate,diverged";
    const ResumePoint at = resume_point(as_text(data, size), "fuzz.csv", header, 5, 1, 2);
    if (at.done > 5 || at.keep_bytes > size) breach("sweep_resume", "kept more than the file or the study has");
  });
}

Target target_named(std::string_view name) {
  if (name == "scenario") return scenario;
  if (name == "expression") return expression;
  if (name == "graph_file") return graph_file;
  if (name == "sweep_resume") return sweep_resume;
  if (name == "wire_message") return wire_message;
  return nullptr;
}

}  // namespace cotrack::fuzz
