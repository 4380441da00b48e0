#include "cotrack/io/run_writer.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "cotrack/analysis/follower_errors.hpp"
#include "cotrack/embedded_scenarios.hpp"
#include "cotrack/error.hpp"
#include "cotrack/csv.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/io/staged_directory.hpp"
#include "cotrack/model/error_coordinates.hpp"

namespace cotrack {

TextFile::TextFile(const std::filesystem::path& path)
    : path_(path), temporary_(path.string() + ".tmp-" + std::to_string(::getpid())) {
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_)
    throw InputError({StagedDirectory::as_committed(path).string(), 0, "--out"},
                     std::string("cannot open for writing: ") + std::strerror(errno));
}

TextFile::~TextFile() {
  if (file_) {  // not closed: a failed write; leave nothing behind
    std::fclose(file_);
    std::remove(temporary_.c_str());
  }
}

void TextFile::write(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
    throw InputError({StagedDirectory::as_committed(path_).string(), 0, "--out"},
                     std::string("write failed: ") + std::strerror(errno));
}

void TextFile::close() {
  if (!file_) return;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temporary_.c_str());
    throw InputError({StagedDirectory::as_committed(path_).string(), 0, "--out"}, "write failed: " + why);
  }
}

RunWriter::RunWriter(const Scenario& scenario, const std::filesystem::path& folder)
    : scenario_(scenario),
      trajectory_(folder / "trajectory.csv"),
      errors_(folder / "errors.csv") {
  trajectory_.write("t,robot,x,y,theta,v,omega\n");
  errors_.write("t,robot,ex,ey,etheta,xbar,ybar,thetabar\n");
}

void RunWriter::add(const Sample& s) {
  buffer_.clear();
  for (std::size_t i = 0; i < s.poses.size(); ++i) {
    const int id = i == 0 ? 0 : scenario_.robots[i - 1].id;
    append_csv_row(buffer_, s.t, id, s.poses[i].x, s.poses[i].y, s.poses[i].theta, s.inputs[i].v,
                   s.inputs[i].omega);
  }
  trajectory_.write(buffer_);
  buffer_.clear();
  for (std::size_t i = 1; i < s.poses.size(); ++i) {
    const auto [e, c] = errors_at(s, i);
    append_csv_row(buffer_, s.t, scenario_.robots[i - 1].id, e.ex, e.ey, e.etheta, c.xbar, c.ybar, c.thetabar);
  }
  errors_.write(buffer_);
}

void RunWriter::close() {
  trajectory_.close();
  errors_.close();
}

nlohmann::ordered_json summary_json(const Scenario& scenario, const RunSummary& summary, const RunFacts& facts) {
  using json = nlohmann::ordered_json;
  auto optional = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json j = {
      {"engine", facts.engine},
      {"scenario", scenario.name},
      {"source", scenario.source},
      {"law", law_name(scenario.controller.law)},
      {"kv", scenario.controller.gains.kv},
      {"komega", scenario.controller.gains.komega},
      {"period_s", scenario.controller.period_s},
      {"t_final_s", summary.t_final_s},
      {"num_robots", facts.num_robots},
      {"final_max_error", summary.final_max_error},
      {"peak_max_error", summary.peak_max_error},
      {"settling_threshold", summary.settling_threshold},
      {"settling_time_s", optional(summary.settling_time_s)},
      {"decay_rate_per_s", optional(summary.decay_rate_per_s)},
      {"diverged", facts.diverged},
  };
  if (is_kanayama(scenario.controller.law))  // (K2)'s gains; kv, komega are then unused
    j["kanayama"] = {{"kx", scenario.controller.kanayama.kx},
                     {"ky", scenario.controller.kanayama.ky},
                     {"ktheta", scenario.controller.kanayama.ktheta}};
  if (facts.diverged) {  // the same two keys for `cotrack run` and `cotrack fleet`
    j["diverged_at_s"] = facts.diverged_at_s;
    j["diverged_reason"] = facts.diverged_reason;
  }
  if (facts.per_robot) {
    json offsets = json::array();
    for (const RobotSpec& r : scenario.robots) offsets.push_back({r.offset.px, r.offset.py});
    json robots = json::array();
    for (const RobotFinalError& r : summary.final_errors)
      robots.push_back({{"robot", r.id}, {"ex", r.error.ex}, {"ey", r.error.ey},
                        {"etheta", r.error.etheta}, {"norm", r.norm}});
    j["offsets"] = offsets;
    j["final_errors"] = robots;
  }
  return j;
}

void write_json(const std::filesystem::path& path, const nlohmann::ordered_json& value) {
  TextFile f(path);
  f.write(value.dump(2) + "\n");
  f.close();
}

void write_scenario_yaml(const std::filesystem::path& path, const std::string& scenario_path,
                         const std::vector<std::string>& overrides) {
  const std::string text = scenario_path.empty()
                               ? scenario_yaml(embedded::kPaperScenario, "<embedded paper scenario>", overrides)
                               : scenario_yaml(read_scenario_file(scenario_path), scenario_path, overrides);
  TextFile file(path);
  file.write(text);
  file.close();
}

}  // namespace cotrack
