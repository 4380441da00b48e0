#pragma once
// What `cotrack view` serves of the folders it is given: one entry per run, its kind, the
// files it may serve (an allow-list fixed at start, so no request names a file outside it),
// and the run's metadata as JSON for the page — summary.json, analyze's JSON when one is in
// the folder, and the scenario as it ran (scenario.yaml, read by cotrack's own loader, so
// expressions such as -pi/6 reach the page as numbers).
//
// Kinds, from the files a command writes (docs/outputs.md):
//   run      trajectory.csv (+ errors.csv)   `cotrack run`
//   launch   trajectory.csv, summary.json engine "network"   `cotrack launch`
//   fleet    summary.json engine "fleet" (+ record.csv)   `cotrack fleet`
//   compare  compare.csv, curves.csv   `cotrack compare`
//   sweep    a CSV file given by path   `cotrack sweep --out FILE`

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cotrack/sim/scenario.hpp"

namespace cotrack::view {

/// One file a run may serve: its name as the page asks for it (no folder part) and where it is.
struct ServedFile {
  std::string name;
  std::filesystem::path path;
  std::uintmax_t bytes = 0;
};

struct ViewRun {
  std::string id;      ///< "0", "1", …: its position among the folders given
  std::string label;   ///< the folder's (or file's) name, made unique with its parent's
  std::string kind;    ///< run | launch | fleet | compare | sweep
  std::filesystem::path folder;
  std::vector<ServedFile> files;
  nlohmann::json meta;  ///< summary, analysis, scenario (null where absent) and the notes

  /// The file `name` of this run, if it is one of its files: names outside the list —
  /// "../x", "/etc/passwd", "logs/../../x" — are not resolved at all.
  const ServedFile* file(std::string_view name) const;
};

/// The runs of `paths` (folders, or CSV files for a sweep), in order. InputError (file =
/// the path, key "DIR") for a path that does not exist, or a folder with none of the files
/// above. A scenario.yaml that does not load is a note in the run's meta, not an error (the
/// page then draws no graph), and so is an absent one (a folder written before it existed).
std::vector<ViewRun> catalog_runs(const std::vector<std::filesystem::path>& paths);

/// The scenario as the page draws it: name, law, period, the robots' initial poses and
/// offsets (Remark 1), the graph's edges [from, to, weight] (0 the leader), the safety radius.
nlohmann::json scenario_view_json(const Scenario& s);

/// GET /api/runs: every run's id, label, kind, files (name, bytes) and meta.
nlohmann::json runs_json(const std::vector<ViewRun>& runs);

}  // namespace cotrack::view
