#include "cotrack/view/run_catalog.hpp"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <sstream>

#include "cotrack/error.hpp"
#include "cotrack/io/scenario_file.hpp"

namespace cotrack::view {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

[[noreturn]] void refuse(const fs::path& path, const std::string& why) {
  throw InputError({path.string(), 0, "DIR"}, why);
}

/// A JSON file of the folder, or null if it does not parse (a note says so).
json read_json(const fs::path& path, json& notes) {
  std::ifstream in(path);
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    notes.push_back(fmt::format("{}: not valid JSON, ignored", path.filename().string()));
    return nullptr;
  }
  return j;
}

/// Regular files directly in the folder, by name; symbolic links are left out, so what is
/// served stays inside the folder given.
std::vector<ServedFile> files_of(const fs::path& folder) {
  std::vector<ServedFile> files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(e.path(), ec);
    if (ec || !fs::is_regular_file(st)) continue;
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.') continue;  // a writer's temporary, or hidden
    files.push_back({name, e.path(), fs::file_size(e.path(), ec)});
  }
  std::sort(files.begin(), files.end(), [](const ServedFile& a, const ServedFile& b) { return a.name < b.name; });
  return files;
}

bool has(const std::vector<ServedFile>& files, std::string_view name) {
  return std::any_of(files.begin(), files.end(), [&](const ServedFile& f) { return f.name == name; });
}

ViewRun folder_run(const fs::path& folder) {
  ViewRun run;
  run.folder = folder;
  run.files = files_of(folder);
  json notes = json::array();
  json summary = has(run.files, "summary.json") ? read_json(folder / "summary.json", notes) : json(nullptr);
  const std::string engine = summary.is_object() && summary.contains("engine") && summary["engine"].is_string()
                                 ? summary["engine"].get<std::string>()
                                 : "";
  if (has(run.files, "compare.csv") && has(run.files, "curves.csv"))
    run.kind = "compare";
  else if (engine == "fleet")
    run.kind = "fleet";
  else if (has(run.files, "trajectory.csv"))
    run.kind = engine == "network" ? "launch" : "run";
  else
    refuse(folder, "not a run folder: expected trajectory.csv (cotrack run, launch), summary.json of cotrack fleet, "
                   "or compare.csv and curves.csv (cotrack compare)");

  // analyze's JSON (`cotrack analyze --json FILE`), recognised by its keys, whatever its name.
  json analysis = nullptr;
  std::string analysis_file;
  for (const ServedFile& f : run.files) {
    if (f.name == "summary.json" || f.path.extension() != ".json") continue;
    json j = read_json(f.path, notes);
    if (j.is_object() && j.contains("assumptions") && j.contains("name")) {
      analysis = std::move(j);
      analysis_file = f.name;
      break;
    }
  }

  json scenario = nullptr;
  if (has(run.files, "scenario.yaml")) {
    try {
      scenario = scenario_view_json(load_scenario_file((folder / "scenario.yaml").string()));
    } catch (const InputError& e) {
      notes.push_back(fmt::format("scenario.yaml does not load ({}): no graph or offsets drawn", e.what()));
    }
  } else {
    notes.push_back("no scenario.yaml (a folder written before runs carried one): no graph drawn");
  }
  run.meta = {{"summary", summary}, {"analysis", analysis}, {"analysis_file", analysis_file},
              {"scenario", scenario}, {"notes", notes}};
  return run;
}

ViewRun sweep_run(const fs::path& csv) {
  ViewRun run;
  run.kind = "sweep";
  run.folder = csv.parent_path().empty() ? fs::path(".") : csv.parent_path();
  std::error_code ec;
  run.files.push_back({csv.filename().string(), csv, fs::file_size(csv, ec)});
  run.meta = {{"summary", nullptr}, {"analysis", nullptr}, {"analysis_file", ""},
              {"scenario", nullptr}, {"notes", json::array()}, {"table", csv.filename().string()}};
  return run;
}

}  // namespace

const ServedFile* ViewRun::file(std::string_view name) const {
  for (const ServedFile& f : files)
    if (f.name == name) return &f;
  return nullptr;
}

std::vector<ViewRun> catalog_runs(const std::vector<fs::path>& paths) {
  std::vector<ViewRun> runs;
  for (const fs::path& p : paths) {
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (ec || !fs::exists(st)) refuse(p, "no such file or folder");
    if (fs::is_directory(st))
      runs.push_back(folder_run(p));
    else if (fs::is_regular_file(st) && p.extension() == ".csv")
      runs.push_back(sweep_run(p));
    else
      refuse(p, "expected a run folder or a sweep's CSV file");
  }
  // Labels: the folder's name, with its parent's where two runs would share one.
  std::map<std::string, int> count;
  auto base = [](const ViewRun& r) {
    const fs::path p = r.kind == "sweep" ? r.files.front().path : fs::absolute(r.folder).lexically_normal();
    std::string name = (p.has_filename() ? p : p.parent_path()).filename().string();
    return name;
  };
  for (const ViewRun& r : runs) ++count[base(r)];
  for (std::size_t i = 0; i < runs.size(); ++i) {
    ViewRun& r = runs[i];
    r.id = std::to_string(i);
    r.label = base(r);
    if (count[r.label] > 1) {
      const fs::path p = fs::absolute(r.kind == "sweep" ? r.files.front().path : r.folder).lexically_normal();
      const fs::path q = p.has_filename() ? p : p.parent_path();
      r.label = (q.parent_path().filename() / q.filename()).string();
      if (count[base(r)] > 1 && std::count_if(runs.begin(), runs.end(), [&](const ViewRun& o) {
                                  return o.label == r.label;
                                }) > 1)
        r.label += " #" + r.id;
    }
  }
  return runs;
}

json scenario_view_json(const Scenario& s) {
  json robots = json::array();
  for (const RobotSpec& r : s.robots)
    robots.push_back({{"id", r.id},
                      {"pose", {r.initial_pose.x, r.initial_pose.y, r.initial_pose.theta}},
                      {"offset", {r.offset.px, r.offset.py}}});
  json edges = json::array();
  for (const Edge& e : s.graph.edges()) edges.push_back({e.from, e.to, e.weight});
  return {{"name", s.name},
          {"law", law_name(s.controller.law)},
          {"period_s", s.controller.period_s},
          {"t_final_s", s.simulation.t_final_s},
          {"output_period_s", s.simulation.output_period_s},
          {"robots", robots},
          {"edges", edges},
          {"safety_radius_m", s.bodies.safety_radius_m ? json(*s.bodies.safety_radius_m) : json(nullptr)}};
}

json runs_json(const std::vector<ViewRun>& runs) {
  json out = json::array();
  for (const ViewRun& r : runs) {
    json files = json::array();
    for (const ServedFile& f : r.files) files.push_back({{"name", f.name}, {"bytes", f.bytes}});
    out.push_back({{"id", r.id}, {"label", r.label}, {"kind", r.kind}, {"folder", r.folder.string()},
                   {"files", files}, {"meta", r.meta}});
  }
  return out;
}

}  // namespace cotrack::view
