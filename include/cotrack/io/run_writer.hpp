#pragma once
// Writes the outputs of one run: trajectory.csv, errors.csv and summary.json.
//
// trajectory.csv  t,robot,x,y,theta,v,omega          robot 0 is the leader; world frame
// errors.csv      t,robot,ex,ey,etheta,xbar,ybar,thetabar   robots 1..N, where
//                 (ex, ey, etheta) = (x_i − x_0 − p^x_i0, y_i − y_0 − p^y_i0, θ_i − θ_0) and
//                 (xbar, ybar, thetabar) are the (error-sys) coordinates of the shifted pose.
// summary.json    one schema for every engine (docs/outputs.md), written by summary_json;
//                 a command adds its engine's own keys after the common ones.
// Numbers are printed in the shortest form that reads back to the same double.

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// A buffered text file written under a temporary name and renamed onto its path by
/// close(), so readers never see it half-written; throws InputError naming the file if it
/// cannot be written. Destroyed without close(), it removes the temporary.
class TextFile {
 public:
  explicit TextFile(const std::filesystem::path& path);
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;
  ~TextFile();
  void write(const std::string& text);
  void close();

 private:
  std::filesystem::path path_;
  std::string temporary_;
  std::FILE* file_ = nullptr;
};

class RunWriter {
 public:
  RunWriter(const Scenario& scenario, const std::filesystem::path& folder);
  void add(const Sample& sample);
  void close();

 private:
  const Scenario& scenario_;
  TextFile trajectory_;
  TextFile errors_;
  std::string buffer_;
};

/// What summary.json says about a run beyond its scenario and its metrics.
struct RunFacts {
  std::string engine;            ///< "simulator" (cotrack run) or "fleet" (cotrack fleet)
  int num_robots = 0;            ///< the robots that ran (cotrack fleet --robots N makes its own)
  bool diverged = false;
  double diverged_at_s = 0.0;    ///< written if diverged: where the run broke the rule (sim/divergence.hpp)
  std::string diverged_reason;   ///< written if diverged
  bool per_robot = false;        ///< add offsets and final_errors, one entry per robot
};

/// The common keys of summary.json, in the one schema of docs/outputs.md (also what
/// `cotrack run` prints as a table).
nlohmann::ordered_json summary_json(const Scenario& scenario, const RunSummary& summary, const RunFacts& facts);

/// Writes scenario.yaml, the scenario as it ran: the document of `scenario_path` (the embedded
/// paper scenario if empty) with `overrides` applied (scenario_yaml, io/scenario_file.hpp), to
/// `path` — a file in a run's staging folder, so it appears with the run's other files or not
/// at all (docs/outputs.md). `cotrack view` reads it back for the graph and the offsets.
void write_scenario_yaml(const std::filesystem::path& path, const std::string& scenario_path,
                         const std::vector<std::string>& overrides);

/// Writes `value` as indented JSON to `path` (atomically, as TextFile).
void write_json(const std::filesystem::path& path, const nlohmann::ordered_json& value);

}  // namespace cotrack
