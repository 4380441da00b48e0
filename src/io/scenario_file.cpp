// Scenario files: YAML text → validated Scenario, every user error located.
//
// Three stages, in the order a user wants to hear about problems:
//   1. the --set overrides are parsed and checked against the schema (no file needed),
//   2. the text is parsed as YAML and the overrides are applied to the tree,
//   3. the tree is read section by section. In each map, unknown keys are reported
//      before missing ones, missing ones before bad values; sections in file order,
//      the graph after the robots it names, the simulation after the controller
//      whose period is its default output period, the imperfections (seed, network,
//      sensing, clocks) last: the clocks need N, T0 and the seed.
// Errors inside a subtree set by an override are reported at file "--set", line 0.

#include "cotrack/io/scenario_file.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "cotrack/graph/generators.hpp"
#include "cotrack/sim/clock_draws.hpp"
#include "cotrack/leader/expression.hpp"

namespace cotrack {
namespace {

constexpr const char* kOverrideFile = "--set";

// ---- the schema ------------------------------------------------------------------
// One list of every key drives the unknown-key checks of each map, the key lists in
// messages and the validation of --set keys, so they cannot disagree.

const std::vector<std::string> kSchema = {
    "name",
    "leader", "leader.pose", "leader.pose[]", "leader.v", "leader.omega",
    "robots", "robots[]", "robots[].id", "robots[].pose", "robots[].pose[]",
    "robots[].offset", "robots[].offset[]",
    "robots[].drive", "robots[].drive.wheel_radius", "robots[].drive.axle_length",
    "robots[].drive.max_wheel_speed", "robots[].drive.saturation",
    "graph", "graph.edges", "graph.edges[]", "graph.edges[][]",
    "graph.schedule", "graph.schedule.modes", "graph.schedule.modes[]",
    "graph.schedule.modes[].from", "graph.schedule.modes[].edges",
    "graph.schedule.modes[].edges[]", "graph.schedule.modes[].edges[][]",
    "graph.schedule.repeat", "graph.schedule.link_failures",
    "graph.schedule.link_failures.mean_up", "graph.schedule.link_failures.mean_down",
    "controller", "controller.law", "controller.kv", "controller.komega", "controller.period",
    "controller.kx", "controller.ky", "controller.ktheta",
    "controller.trigger", "controller.trigger.rule", "controller.trigger.c0", "controller.trigger.c1",
    "controller.trigger.alpha", "controller.trigger.predictor",
    "simulation", "simulation.t_final", "simulation.output_period", "simulation.tolerances",
    "simulation.tolerances.abs", "simulation.tolerances.rel",
    "analysis", "analysis.pe_window",
    "seed",
    "network", "network.delay", "network.delay.uniform", "network.delay.uniform[]",
    "network.loss", "network.loss.gilbert_elliott", "network.loss.gilbert_elliott.p_gb",
    "network.loss.gilbert_elliott.p_bg", "network.loss.gilbert_elliott.loss_good",
    "network.loss.gilbert_elliott.loss_bad", "network.compensation",
    "sensing", "sensing.noise", "sensing.noise.x", "sensing.noise.y", "sensing.noise.theta",
    "clocks", "clocks.phase", "clocks.phase.uniform", "clocks.phase.uniform[]",
    "clocks.drift_ppm", "clocks.drift_ppm.uniform", "clocks.drift_ppm.uniform[]", "clocks.jitter",
    "clocks.robots", "clocks.robots[]", "clocks.robots[].id", "clocks.robots[].phase",
    "clocks.robots[].drift_ppm", "clocks.robots[].jitter",
    "runtime", "runtime.gather", "runtime.stale_after", "runtime.odom_timeout", "runtime.initial_branch",
    "drive", "drive.wheel_radius", "drive.axle_length", "drive.max_wheel_speed", "drive.saturation",
    "safety", "safety.radius",
    "arena", "arena.x", "arena.x[]", "arena.y", "arena.y[]",
};

/// "robots[2].pose[1]" → "robots[].pose[]".
std::string pattern_of(const std::string& key) {
  std::string out;
  bool in_index = false;
  for (char c : key) {
    if (c == '[') in_index = true, out += '[';
    else if (c == ']') in_index = false, out += ']';
    else if (!in_index) out += c;
  }
  return out;
}

bool in_schema(const std::string& pattern) {
  return std::find(kSchema.begin(), kSchema.end(), pattern) != kSchema.end();
}

/// The key names allowed directly inside the map at `pattern` ("" is the document).
std::vector<std::string> children_of(const std::string& pattern) {
  const std::string prefix = pattern.empty() ? "" : pattern + ".";
  std::vector<std::string> names;
  for (const std::string& key : kSchema) {
    if (key.size() <= prefix.size() || key.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = key.substr(prefix.size());
    if (rest.find_first_of(".[") == std::string::npos) names.push_back(rest);
  }
  return names;
}

// ---- text helpers ----------------------------------------------------------------

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

/// Appends `text` to `out` as printable one-line text: valid UTF-8 sequences (such as ω)
/// kept, line breaks and tabs written as \\n, \\r, \\t (or a space when `escape_breaks` is
/// false), other control characters and bytes that are not UTF-8 as '?'. At most
/// `max_bytes` of `text` are used, cut at a character boundary; returns whether it was cut.
bool append_printable(std::string& out, std::string_view text, std::size_t max_bytes,
                      bool escape_breaks) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t length = 1;
    if (c >= 0x80) {
      length = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c < 0xE0 ? 2 : 0;
      for (std::size_t k = 1; length && k < length; ++k)
        if (i + k >= text.size() || (static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) length = 0;
    }
    if (i + std::max<std::size_t>(length, 1) > max_bytes) return true;
    if (length == 0) out += '?', length = 1;  // not UTF-8
    else if (length > 1) out.append(text.substr(i, length));
    else if (c == '\n') out += escape_breaks ? "\\n" : " ";
    else if (c == '\r') out += escape_breaks ? "\\r" : " ";
    else if (c == '\t') out += escape_breaks ? "\\t" : " ";
    else if (c < 0x20 || c == 0x7F) out += '?';
    else out += static_cast<char>(c);
    i += length;
  }
  return false;
}

/// User text inside a message: quoted, on one line (the CLI prints one line), not too long.
std::string in_quotes(std::string_view text) {
  constexpr std::size_t kMax = 60;
  std::string out = "'";
  if (append_printable(out, text, kMax, true)) out += "...";
  return out + "'";
}

/// A foreign exception message (yaml-cpp's, which may quote a raw byte of the input),
/// flattened to one printable line.
std::string one_line(const std::string& text) {
  std::string out;
  append_printable(out, text, 500, false);
  return out;
}

bool has_control_characters(std::string_view text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20; });
}

std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// " (did you mean 'period'?)" if one candidate is a plausible typo of `name`, else "".
std::string suggestion(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string* best = nullptr;
  std::size_t best_distance = 3;  // a typo is at most two edits away
  if (name.size() > 64) return "";  // no key of the format is within two edits (and it costs O(size))
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance && d < name.size()) best = &c, best_distance = d;
  }
  return best ? " (did you mean '" + *best + "'?)" : "";
}

/// "a map", "a list of 2 items", "'abc'", "nothing (null)".
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return in_quotes(node.Scalar());
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size()) + (node.size() == 1 ? " item" : " items");
    case YAML::NodeType::Map: return "a map";
    default: return "nothing";
  }
}

std::string child_key(const std::string& key, const std::string& name) {
  return key.empty() ? name : key + "." + name;
}

std::string item_key(const std::string& key, std::size_t index) {
  return key + "[" + std::to_string(index) + "]";
}

std::optional<double> parse_plain_double(std::string_view text, bool* out_of_range) {
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ptr != text.data() + text.size() || text.empty()) return std::nullopt;
  if (result.ec == std::errc::result_out_of_range) *out_of_range = true;
  else if (result.ec != std::errc()) return std::nullopt;
  return value;
}

/// YAML 1.1/1.2 spellings of infinity and not-a-number, which muparser does not know.
bool is_yaml_non_finite(std::string_view text) {
  static const std::vector<std::string_view> kSpellings = {
      ".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF", "-.inf", "-.Inf", "-.INF",
      ".nan", ".NaN", ".NAN"};
  return std::find(kSpellings.begin(), kSpellings.end(), text) != kSpellings.end();
}

// ---- the reader: typed access to the tree, with locations ----------------------

class Reader {
 public:
  Reader(std::string file, std::vector<std::string> overridden, LoadOptions options = {})
      : file_(std::move(file)), overridden_(std::move(overridden)), options_(options) {}
  const LoadOptions& options() const { return options_; }

  SourceLocation at(const std::string& key, const YAML::Node& node) const {
    if (is_overridden(key)) return {kOverrideFile, 0, key};
    if (node.IsDefined() && node.IsNull()) {
      // yaml-cpp marks an empty value (`kv:`) at the next token, often the next line.
      const auto it = null_value_lines_.find(key);
      if (it != null_value_lines_.end()) return {file_, it->second, key};
    }
    const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
    return {file_, mark.is_null() ? 0 : mark.line + 1, key};
  }

  [[noreturn]] void fail(const std::string& key, const YAML::Node& node,
                         const std::string& message) const {
    throw InputError(at(key, node), message);
  }

  /// `node` is a map whose keys are all in the schema at `key`, each written once.
  void expect_map(const YAML::Node& node, const std::string& key) const {
    const std::vector<std::string> names = children_of(pattern_of(key));
    if (!node.IsMap())
      fail(key, node, "expected a map with keys " + join(names, ", ") + ", got " + describe(node));
    std::map<std::string, int> seen;  // name → line
    for (const auto& entry : node) {
      const YAML::Node& k = entry.first;
      if (!k.IsScalar()) fail(key, k, "expected a key name, got " + describe(k));
      const std::string name = k.Scalar();
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        // The key in the location is printable and short too: it may be 1 MB of anything.
        std::string shown_name;
        if (append_printable(shown_name, name, 60, true)) shown_name += "...";
        fail(child_key(key, shown_name), k,
             "unknown key " + in_quotes(name) + suggestion(name, names) + "; expected one of " +
                 join(names, ", "));
      }
      const int line = at(child_key(key, name), k).line;
      if (entry.second.IsNull()) null_value_lines_[child_key(key, name)] = line;
      if (!seen.emplace(name, line).second)
        fail(child_key(key, name), k,
             "duplicate key " + in_quotes(name) + " (first on line " +
                 std::to_string(seen[name]) + ")");
    }
  }

  /// Like expect_map, but a missing or empty (`key:` with no value) section is fine.
  bool optional_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsDefined() || node.IsNull()) return false;
    expect_map(node, key);
    return true;
  }

  /// Throws "missing required key" unless `map` has `name`.
  void require(const YAML::Node& map, const std::string& key, const std::string& name,
               const std::string& expected) const {
    if (!map[name].IsDefined())
      fail(child_key(key, name), map,
           "missing required key " + in_quotes(name) + "; expected " + expected);
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar() || node.Scalar().empty())
      fail(key, node, "expected a non-empty text, got " + describe(node));
    return node.Scalar();
  }

  /// A finite number, written plainly (0.04, 1e-12) or as a constant expression (-pi/6).
  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar())
      fail(key, node, "expected a number, got " + describe(node));
    const std::string& s = node.Scalar();
    if (has_control_characters(s))
      fail(key, node, "expected a number on one line, got " + in_quotes(s));
    if (is_yaml_non_finite(s))
      fail(key, node, in_quotes(s) + " is not finite; expected a finite number");
    bool out_of_range = false;
    if (const auto plain = parse_plain_double(s, &out_of_range)) {
      if (out_of_range || !std::isfinite(*plain))
        fail(key, node, in_quotes(s) + " is not a finite double; expected a finite number");
      return *plain;
    }
    return evaluate_constant(s, at(key, node));  // exact for plain literals inside, e.g. 2*pi/3
  }

  double positive(const YAML::Node& node, const std::string& key, const std::string& what) const {
    const double value = number(node, key);
    if (!(value > 0.0))
      fail(key, node, "expected " + what + " > 0, got " + shown(node, value));
    return value;
  }

  int integer(const YAML::Node& node, const std::string& key, const std::string& what) const {
    if (!node.IsScalar()) fail(key, node, "expected " + what + " (an integer), got " + describe(node));
    const std::string& s = node.Scalar();
    int value = 0;
    const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
    if (s.empty() || result.ec != std::errc() || result.ptr != s.data() + s.size())
      fail(key, node, "expected " + what + " (an integer), got " + in_quotes(s));
    return value;
  }

  double non_negative(const YAML::Node& node, const std::string& key, const std::string& what) const {
    const double value = number(node, key);
    if (!(value >= 0.0))
      fail(key, node, "expected " + what + " >= 0, got " + shown(node, value));
    return value;
  }

  double probability(const YAML::Node& node, const std::string& key, const std::string& what) const {
    const double value = number(node, key);
    if (!(value >= 0.0 && value <= 1.0))
      fail(key, node, "expected " + what + ", a probability in [0, 1], got " + shown(node, value));
    return value;
  }

  /// An integer 0 .. 2^64 - 1, written plainly (no sign, no expression).
  std::uint64_t unsigned_integer(const YAML::Node& node, const std::string& key,
                                 const std::string& what) const {
    if (!node.IsScalar())
      fail(key, node, "expected " + what + " (an integer >= 0), got " + describe(node));
    const std::string& s = node.Scalar();
    std::uint64_t value = 0;
    const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
    if (s.empty() || result.ec != std::errc() || result.ptr != s.data() + s.size()) {
      const bool too_big = result.ec == std::errc::result_out_of_range;
      fail(key, node, "expected " + what + " (an integer >= 0" +
                          (too_big ? std::string(" and < 2^64") : std::string()) + "), got " +
                          in_quotes(s));
    }
    return value;
  }

  /// A list of exactly `names.size()` numbers, e.g. [x, y, theta].
  std::vector<double> numbers(const YAML::Node& node, const std::string& key,
                              const std::vector<std::string>& names) const {
    const std::string shape = "a list of " + std::to_string(names.size()) + " numbers [" +
                              join(names, ", ") + "]";
    if (!node.IsSequence() || node.size() != names.size())
      fail(key, node, "expected " + shape + ", got " + describe(node));
    std::vector<double> values;
    for (std::size_t i = 0; i < names.size(); ++i) values.push_back(number(node[i], item_key(key, i)));
    return values;
  }

  Pose pose(const YAML::Node& node, const std::string& key) const {
    const std::vector<double> p = numbers(node, key, {"x", "y", "theta"});
    return {p[0], p[1], p[2]};
  }

  /// A function of t (a plain number is a constant function).
  Expression expression(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar())
      fail(key, node,
           "expected an expression of t such as \"0.8 + 0.4*sin(t)\" or a number, got " +
               describe(node));
    const std::string& s = node.Scalar();
    if (has_control_characters(s))
      fail(key, node, "expected an expression on one line, got " + in_quotes(s));
    return Expression::of_time(s, at(key, node));
  }

  /// "-1", or "'-pi/6' = -0.5235987755982988" when the text was an expression.
  static std::string shown(const YAML::Node& node, double value) {
    bool out_of_range = false;
    if (parse_plain_double(node.Scalar(), &out_of_range)) return node.Scalar();
    return in_quotes(node.Scalar()) + " = " + format_number(value);
  }

 private:

  bool is_overridden(const std::string& key) const {
    for (const std::string& o : overridden_) {
      if (key == o) return true;
      if (key.size() > o.size() && key.compare(0, o.size(), o) == 0 &&
          (key[o.size()] == '.' || key[o.size()] == '['))
        return true;
    }
    return false;
  }

  std::string file_;
  std::vector<std::string> overridden_;
  LoadOptions options_;
  mutable std::map<std::string, int> null_value_lines_;  // key → line of `key:` with no value
};

// ---- the sections ----------------------------------------------------------------

Saturation read_saturation(const Reader& r, const YAML::Node& node, const std::string& key) {
  const std::vector<std::string> names = {"clip", "keep-curvature"};
  const std::string name = r.text(node, key);
  if (name == "clip") return Saturation::clip;
  if (name == "keep-curvature") return Saturation::keep_curvature;
  r.fail(key, node,
         "unknown saturation " + in_quotes(name) + suggestion(name, names) + "; expected one of " +
             join(names, ", "));
}

/// A differential-drive base (model/drive.hpp): a preset's name, or
/// {wheel_radius, axle_length, max_wheel_speed, saturation}.
DriveSpec read_drive(const Reader& r, const YAML::Node& node, const std::string& key) {
  const std::vector<std::string>& presets = drive_preset_names();
  const std::string shape = "a drive preset (" + join(presets, ", ") +
                            ") or a map {wheel_radius, axle_length, max_wheel_speed, saturation}";
  if (node.IsScalar() && !node.Scalar().empty()) {
    const std::string name = node.Scalar();
    if (auto preset = drive_preset(name)) return *preset;
    r.fail(key, node, "unknown drive preset " + in_quotes(name) + suggestion(name, presets) + "; expected " + shape);
  }
  if (!node.IsMap()) r.fail(key, node, "expected " + shape + ", got " + describe(node));
  r.expect_map(node, key);
  r.require(node, key, "wheel_radius", "the wheel radius r > 0 (m)");
  r.require(node, key, "axle_length", "the axle length L > 0 (m), between the wheels' contact points");
  r.require(node, key, "max_wheel_speed", "the wheel speed limit > 0 (rad/s)");
  DriveSpec d;
  d.wheel_radius_m = r.positive(node["wheel_radius"], key + ".wheel_radius", "a wheel radius (m)");
  d.axle_length_m = r.positive(node["axle_length"], key + ".axle_length", "an axle length (m)");
  d.max_wheel_speed_rad_s =
      r.positive(node["max_wheel_speed"], key + ".max_wheel_speed", "a wheel speed limit (rad/s)");
  if (node["saturation"].IsDefined()) d.saturation = read_saturation(r, node["saturation"], key + ".saturation");
  return d;
}

LeaderReference read_leader(const Reader& r, const YAML::Node& node) {
  const std::string key = "leader";
  r.expect_map(node, key);
  r.require(node, key, "pose", "the leader's initial pose [x, y, theta]");
  r.require(node, key, "v", "the leader's speed v0(t), an expression of t");
  r.require(node, key, "omega", "the leader's turn rate omega0(t), an expression of t");
  const Pose pose = r.pose(node["pose"], "leader.pose");
  Expression v = r.expression(node["v"], "leader.v");
  Expression omega = r.expression(node["omega"], "leader.omega");
  return LeaderReference(pose, std::move(v), std::move(omega));
}

/// Robots in id order. Ids must be 1..N, each once: with N entries it suffices that
/// each is in range and none repeats.
std::vector<RobotSpec> read_robots(const Reader& r, const YAML::Node& node) {
  if (!node.IsSequence())
    r.fail("robots", node,
           "expected a list of robots, each {id, pose, offset}, got " + describe(node));
  if (node.size() == 0) r.fail("robots", node, "expected at least one robot, got an empty list");
  const int n = static_cast<int>(node.size());
  std::vector<RobotSpec> robots(node.size());
  std::vector<std::string> id_seen_at(node.size());  // id-1 → "robots[k] (line L)"
  for (std::size_t k = 0; k < node.size(); ++k) {
    const YAML::Node robot = node[k];
    const std::string key = item_key("robots", k);
    r.expect_map(robot, key);
    r.require(robot, key, "id", "the robot's id, an integer 1.." + std::to_string(n));
    r.require(robot, key, "pose", "the robot's initial pose [x, y, theta]");
    const std::string id_key = key + ".id";
    const int id = r.integer(robot["id"], id_key, "a robot id");
    if (id < 1 || id > n)
      r.fail(id_key, robot["id"],
             "robot id " + std::to_string(id) + " is out of range: with " + std::to_string(n) +
                 (n == 1 ? " robot the id must be 1" : " robots the ids must be 1.." + std::to_string(n)) +
                 ", each once");
    std::string& seen = id_seen_at[static_cast<std::size_t>(id - 1)];
    if (!seen.empty())
      r.fail(id_key, robot["id"], "duplicate robot id " + std::to_string(id) + " (also " + seen + ")");
    seen = key + " (line " + std::to_string(r.at(id_key, robot["id"]).line) + ")";
    RobotSpec& spec = robots[static_cast<std::size_t>(id - 1)];
    spec.id = id;
    spec.initial_pose = r.pose(robot["pose"], key + ".pose");
    if (robot["offset"].IsDefined()) {
      const std::vector<double> p = r.numbers(robot["offset"], key + ".offset", {"px", "py"});
      spec.offset = {p[0], p[1]};
    }
    if (robot["drive"].IsDefined()) spec.drive = read_drive(r, robot["drive"], key + ".drive");
  }
  return robots;
}

/// One [from, to, weight?] entry, checked by graph/'s EdgeChecker (the duplicate named by
/// where the first copy is, among `edges_node`).
Edge read_edge(const Reader& r, const YAML::Node& node, const std::string& key, int n,
               EdgeChecker& checker, const YAML::Node& edges_node) {
  if (!node.IsSequence() || node.size() < 2 || node.size() > 3)
    r.fail(key, node, "expected an edge [from, to] or [from, to, weight], got " + describe(node));
  const std::string nodes = "(nodes are 0 = leader, 1.." + std::to_string(n) + " = robots)";
  Edge edge;
  edge.from = r.integer(node[0], key, "the edge's 'from' node");
  edge.to = r.integer(node[1], key, "the edge's 'to' node");
  const std::string arrow = std::to_string(edge.from) + " -> " + std::to_string(edge.to);
  // The edge is checked with its default weight 1 before the weight is read, so a bad node is
  // named first; the weight is then read by positive(), which admits only finite numbers > 0.
  switch (checker.check(edge)) {
    case EdgeFault::none: break;
    case EdgeFault::unknown_source:
      r.fail(key, node[0], "edge " + arrow + " starts at unknown node " + std::to_string(edge.from) +
                               " " + nodes);
    case EdgeFault::into_leader:
      r.fail(key, node[1], "edge " + arrow + " ends at the leader (node 0), which listens to no "
                           "one; 'to' must be a robot 1.." + std::to_string(n));
    case EdgeFault::unknown_target:
      r.fail(key, node[1], "edge " + arrow + " ends at unknown node " + std::to_string(edge.to) +
                               " " + nodes);
    case EdgeFault::self_loop:
      r.fail(key, node, "self-loop " + arrow + "; an edge must join two different nodes");
    case EdgeFault::bad_weight:
      r.fail(key, node, "the edge weight a_ij must be positive and finite");
    case EdgeFault::duplicate: {
      const std::size_t k = checker.first_index(edge);
      const std::string first = item_key(key.substr(0, key.rfind('[')), k);  // the same list
      r.fail(key, node, "duplicate edge " + arrow + " (also " + first + " (line " +
                            std::to_string(r.at(first, edges_node[k]).line) + "))");
    }
  }
  if (node.size() == 3) edge.weight = r.positive(node[2], key, "the edge weight a_ij");
  return edge;
}

/// A list of edges (graph.edges, or one mode's edges): each checked by read_edge, none twice.
std::vector<Edge> read_edge_list(const Reader& r, const YAML::Node& node, const std::string& key,
                                 int n) {
  if (!node.IsSequence())
    r.fail(key, node, "expected a list of edges [from, to, weight], got " + describe(node));
  std::vector<Edge> edges;
  EdgeChecker checker(n, node.size());
  for (std::size_t k = 0; k < node.size(); ++k)
    edges.push_back(read_edge(r, node[k], item_key(key, k), n, checker, node));
  return edges;
}

/// The graph of `edges`; unless the options say otherwise, every robot must be reachable
/// from the leader (reported at `key`, `what` naming the edges, e.g. "the union of ...").
Digraph checked_digraph(const Reader& r, int n, std::vector<Edge> edges, const std::string& key,
                        const YAML::Node& node, const std::string& what) {
  Digraph graph;
  try {
    graph = Digraph(n, std::move(edges));
  } catch (const std::exception& e) {  // unreachable after the checks of read_edge_list; kept as a net
    r.fail(key, node, one_line(e.what()));
  }
  const std::vector<int> unreachable = graph.unreachable_from_leader();
  if (!unreachable.empty() && r.options().require_spanning_tree) {
    std::vector<std::string> ids;
    for (int i : unreachable) ids.push_back(std::to_string(i));
    const bool one = ids.size() == 1;
    r.fail(key, node,
           what + std::string(one ? "robot " : "robots ") + join(ids, ", ") +
               " cannot be reached from the leader (node 0); "
               "Assumption 3 needs a directed spanning tree rooted at the leader: add edges so "
               "that a path leads from node 0 to every robot");
  }
  return graph;
}

struct GraphSection {
  Digraph graph;           // graph.edges, or the union of the modes' edges
  GraphSchedule schedule;
};

/// graph.schedule.modes: each {from, edges}, the first from 0, strictly in time order.
std::vector<GraphMode> read_modes(const Reader& r, const YAML::Node& node, int n) {
  const std::string key = "graph.schedule.modes";
  if (!node.IsSequence())
    r.fail(key, node, "expected a list of modes, each {from: t, edges: [...]}, got " + describe(node));
  if (node.size() == 0)
    r.fail(key, node, "expected at least one mode {from: 0, edges: [...]}, got an empty list");
  std::vector<GraphMode> modes;
  for (std::size_t k = 0; k < node.size(); ++k) {
    const YAML::Node mode = node[k];
    const std::string mode_key = item_key(key, k);
    r.expect_map(mode, mode_key);
    r.require(mode, mode_key, "from", "the time (seconds) from which this mode holds");
    r.require(mode, mode_key, "edges", "the mode's list of edges [from, to, weight]");
    GraphMode m;
    const std::string from_key = mode_key + ".from";
    m.from_s = r.non_negative(mode["from"], from_key, "a start time (seconds)");
    if (k == 0 && m.from_s != 0.0)
      r.fail(from_key, mode["from"],
             "the first mode must start at 0 (it is the graph from the start), got " +
                 Reader::shown(mode["from"], m.from_s));
    if (k > 0 && !(m.from_s > modes.back().from_s))
      r.fail(from_key, mode["from"],
             "modes must be in time order: from " + Reader::shown(mode["from"], m.from_s) +
                 " is not after " + item_key(key, k - 1) + ".from = " +
                 format_number(modes.back().from_s));
    m.edges = read_edge_list(r, mode["edges"], mode_key + ".edges", n);
    modes.push_back(std::move(m));
  }
  return modes;
}

/// graph: either static edges (optionally failing at random: schedule.link_failures), or
/// a schedule of modes whose union is the scenario's graph (graph.edges then absent).
GraphSection read_graph(const Reader& r, const YAML::Node& node, int n) {
  r.expect_map(node, "graph");
  const YAML::Node sched = node["schedule"];
  const bool has_schedule = r.optional_map(sched, "graph.schedule");
  const bool has_modes = has_schedule && sched["modes"].IsDefined();
  const bool has_failures = has_schedule && sched["link_failures"].IsDefined();
  if (has_modes && has_failures)
    r.fail("graph.schedule.link_failures", sched["link_failures"],
           "modes and link_failures exclude each other: a schedule is either a list of modes or "
           "random failures of the edges of graph.edges");
  if (has_modes && node["edges"].IsDefined())
    r.fail("graph.schedule.modes", sched["modes"],
           "graph.edges and graph.schedule.modes exclude each other: with modes, the graph is the "
           "union of the modes' edges; remove graph.edges");
  if (!has_modes)
    r.require(node, "graph", "edges",
              "a list of edges [from, to, weight] (or graph.schedule.modes)");
  if (has_failures) {
    r.expect_map(sched["link_failures"], "graph.schedule.link_failures");
    r.require(sched["link_failures"], "graph.schedule.link_failures", "mean_up",
              "the mean time (seconds) an edge stays up");
    r.require(sched["link_failures"], "graph.schedule.link_failures", "mean_down",
              "the mean time (seconds) an edge stays down");
  }

  GraphSection out;
  if (!has_modes) {
    const YAML::Node edges = node["edges"];
    out.graph = checked_digraph(r, n, read_edge_list(r, edges, "graph.edges", n), "graph.edges",
                                edges, "");
  }
  if (!has_schedule) return out;
  GraphSchedule& schedule = out.schedule;
  if (has_modes) {
    schedule.modes = read_modes(r, sched["modes"], n);
    // The union, first weight seen, so the analysis keeps one Digraph.
    std::vector<Edge> all;
    std::map<std::pair<int, int>, bool> seen;
    for (const GraphMode& m : schedule.modes)
      for (const Edge& e : m.edges)
        if (seen.emplace(std::pair{e.from, e.to}, true).second) all.push_back(e);
    out.graph = checked_digraph(r, n, std::move(all), "graph.schedule.modes", sched["modes"],
                                "in the union of the modes' edges, ");
  }
  const YAML::Node repeat = sched["repeat"];
  if (repeat.IsDefined()) {
    if (!has_modes)
      r.fail("graph.schedule.repeat", repeat,
             "repeat is the period of a list of modes; expected graph.schedule.modes with it");
    const double period = r.positive(repeat, "graph.schedule.repeat", "a repeat period (seconds)");
    const double last = schedule.modes.back().from_s;
    if (!(period > last))
      r.fail("graph.schedule.repeat", repeat,
             "expected a repeat period longer than the last mode's start (" +
                 item_key("graph.schedule.modes", schedule.modes.size() - 1) + ".from = " +
                 format_number(last) + "), got " + Reader::shown(repeat, period));
    schedule.repeat_s = period;
  }
  if (has_failures) {
    const YAML::Node lf = sched["link_failures"];
    LinkFailures f;
    f.mean_up_s = r.positive(lf["mean_up"], "graph.schedule.link_failures.mean_up",
                             "a mean up time (seconds)");
    f.mean_down_s = r.positive(lf["mean_down"], "graph.schedule.link_failures.mean_down",
                               "a mean down time (seconds)");
    schedule.link_failures = f;
  }
  return out;
}

/// The law; `kanayama` is (K4) sampled at T0 when `sampled` (the file gives a period), else (K2).
Law read_law(const Reader& r, const YAML::Node& node, bool sampled) {
  const std::vector<std::string> names = {"continuous", "sampled", "naive-hold", "kanayama"};
  const std::string name = r.text(node, "controller.law");
  if (name == "continuous") return Law::continuous;
  if (name == "sampled") return Law::sampled;
  if (name == "naive-hold") return Law::naive_hold;
  if (name == "kanayama") return sampled ? Law::kanayama_sampled : Law::kanayama;
  r.fail("controller.law", node,
         "unknown law " + in_quotes(name) + suggestion(name, names) + "; expected one of " +
             join(names, ", "));
}

/// `controller.trigger` (control/trigger.hpp): rule periodic | threshold, c0, c1, alpha >= 0,
/// predictor hold | leader. Only the paper's sampled laws broadcast at samples.
TriggerSpec read_trigger(const Reader& r, const YAML::Node& node, Law law) {
  TriggerSpec spec;
  if (!r.optional_map(node, "controller.trigger")) return spec;
  r.require(node, "controller.trigger", "rule", "periodic or threshold");
  const std::vector<std::string> rules = {"periodic", "threshold"};
  const std::string rule = r.text(node["rule"], "controller.trigger.rule");
  if (rule == "periodic") spec.rule = TriggerRule::periodic;
  else if (rule == "threshold") spec.rule = TriggerRule::threshold;
  else
    r.fail("controller.trigger.rule", node["rule"],
           "unknown rule " + in_quotes(rule) + suggestion(rule, rules) + "; expected one of " + join(rules, ", "));
  if (node["c0"].IsDefined()) spec.c0 = r.non_negative(node["c0"], "controller.trigger.c0", "a threshold c0");
  if (node["c1"].IsDefined()) spec.c1 = r.non_negative(node["c1"], "controller.trigger.c1", "a threshold c1");
  if (node["alpha"].IsDefined())
    spec.alpha = r.non_negative(node["alpha"], "controller.trigger.alpha", "a decay rate alpha (1/s)");
  if (node["predictor"].IsDefined()) {
    const std::vector<std::string> names = {"hold", "leader"};
    const std::string p = r.text(node["predictor"], "controller.trigger.predictor");
    if (p == "hold") spec.predictor = TriggerPredictor::hold;
    else if (p == "leader") spec.predictor = TriggerPredictor::leader;
    else
      r.fail("controller.trigger.predictor", node["predictor"],
             "unknown predictor " + in_quotes(p) + suggestion(p, names) + "; expected one of " + join(names, ", "));
  }
  if (!spec.periodic() && law != Law::sampled && law != Law::naive_hold)
    r.fail("controller.trigger", node,
           std::string("event-triggered broadcasting needs a law whose robots broadcast at samples (sampled or "
                       "naive-hold), but controller.law is ") +
               law_name(law));
  return spec;
}

/// The controller, and its period if the file gives one (the default output period).
std::pair<ControllerSpec, std::optional<double>> read_controller(const Reader& r,
                                                                 const YAML::Node& node) {
  const std::string key = "controller";
  r.expect_map(node, key);
  r.require(node, key, "law", "continuous, sampled, naive-hold or kanayama");
  ControllerSpec spec;
  spec.law = read_law(r, node["law"], node["period"].IsDefined());
  // Kanayama's law (K2) has gains of its own; k_v, k_omega are the paper's laws' (read if given,
  // so that one file serves `cotrack compare` under every law).
  if (!is_kanayama(spec.law)) {
    r.require(node, key, "kv", "the speed gain k_v > 0");
    r.require(node, key, "komega", "the heading gain k_omega > 0");
  }
  if (spec.law != Law::continuous && !is_kanayama(spec.law))
    r.require(node, key, "period",
              std::string("the sampling period T0 > 0 in seconds (the ") + law_name(spec.law) +
                  " law samples)");
  if (node["kv"].IsDefined()) spec.gains.kv = r.positive(node["kv"], "controller.kv", "a gain k_v");
  if (node["komega"].IsDefined())
    spec.gains.komega = r.positive(node["komega"], "controller.komega", "a gain k_omega");
  if (node["kx"].IsDefined()) spec.kanayama.kx = r.positive(node["kx"], "controller.kx", "Kanayama's gain K_x (1/s)");
  if (node["ky"].IsDefined()) spec.kanayama.ky = r.positive(node["ky"], "controller.ky", "Kanayama's gain K_y (1/m^2)");
  if (node["ktheta"].IsDefined())
    spec.kanayama.ktheta = r.positive(node["ktheta"], "controller.ktheta", "Kanayama's gain K_theta (1/m)");
  spec.trigger = read_trigger(r, node["trigger"], spec.law);
  std::optional<double> period;
  if (node["period"].IsDefined()) {
    period = r.positive(node["period"], "controller.period", "a sampling period T0 (seconds)");
    spec.period_s = *period;
  }
  return {spec, period};
}

SimulationSpec read_simulation(const Reader& r, const YAML::Node& node,
                               std::optional<double> controller_period) {
  const std::string key = "simulation";
  r.expect_map(node, key);
  r.require(node, key, "t_final", "the simulated duration in seconds, > 0");
  SimulationSpec spec;
  spec.t_final_s = r.positive(node["t_final"], "simulation.t_final", "a duration t_final (seconds)");
  const YAML::Node out = node["output_period"];
  if (out.IsDefined()) {
    spec.output_period_s = r.positive(out, "simulation.output_period", "an output period (seconds)");
    if (spec.output_period_s > spec.t_final_s)
      r.fail("simulation.output_period", out,
             "output_period " + format_number(spec.output_period_s) + " is longer than t_final " +
                 format_number(spec.t_final_s) + "; expected 0 < output_period <= t_final");
  } else {
    spec.output_period_s = controller_period.value_or(0.04);
    if (spec.output_period_s > spec.t_final_s)
      r.fail("simulation.output_period", node,
             "the default output_period " + format_number(spec.output_period_s) + " (" +
                 (controller_period ? "the controller period" : "0.04 s") +
                 ") is longer than t_final " + format_number(spec.t_final_s) +
                 "; set simulation.output_period <= t_final");
  }
  const YAML::Node tol = node["tolerances"];
  if (r.optional_map(tol, "simulation.tolerances")) {
    if (tol["abs"].IsDefined())
      spec.abs_tolerance = r.positive(tol["abs"], "simulation.tolerances.abs", "a tolerance");
    if (tol["rel"].IsDefined())
      spec.rel_tolerance = r.positive(tol["rel"], "simulation.tolerances.rel", "a tolerance");
  }
  return spec;
}

AnalysisSpec read_analysis(const Reader& r, const YAML::Node& node) {
  AnalysisSpec spec;
  if (r.optional_map(node, "analysis") && node["pe_window"].IsDefined())
    spec.pe_window_s = r.positive(node["pe_window"], "analysis.pe_window", "a window T (seconds)");
  return spec;
}

/// runtime: how `cotrack node` runs on a real network (docs/runtime.md).
RuntimeSpec read_runtime(const Reader& r, const YAML::Node& node) {
  RuntimeSpec spec;
  if (!r.optional_map(node, "runtime")) return spec;
  if (node["gather"].IsDefined()) {
    const double g = r.number(node["gather"], "runtime.gather");
    if (!(g >= 0)) r.fail("runtime.gather", node["gather"], "expected a wait >= 0 seconds");
    spec.gather_s = g;
  }
  if (node["stale_after"].IsDefined())
    spec.stale_after_s = r.positive(node["stale_after"], "runtime.stale_after", "a silence (seconds)");
  if (node["odom_timeout"].IsDefined())
    spec.odom_timeout_s = r.positive(node["odom_timeout"], "runtime.odom_timeout", "a silence (seconds)");
  if (node["initial_branch"].IsDefined()) {
    const std::string b = r.text(node["initial_branch"], "runtime.initial_branch");
    if (b == "nearest-leader") spec.initial_branch = InitialBranch::nearest_leader;
    else if (b == "as-is") spec.initial_branch = InitialBranch::as_is;
    else
      r.fail("runtime.initial_branch", node["initial_branch"],
             "unknown branch \"" + b + "\"; expected nearest-leader or as-is");
  }
  return spec;
}

/// safety: {radius} and arena: {x: [a, b], y: [c, d]} (reports only, analysis/bodies.hpp).
BodiesSpec read_bodies(const Reader& r, const YAML::Node& safety, const YAML::Node& arena) {
  BodiesSpec spec;
  if (r.optional_map(safety, "safety")) {
    r.require(safety, "safety", "radius", "the radius (m) of the disc each robot is");
    spec.safety_radius_m = r.positive(safety["radius"], "safety.radius", "a body radius (m)");
  }
  if (r.optional_map(arena, "arena")) {
    r.require(arena, "arena", "x", "the arena's x range [x_min, x_max] (m)");
    r.require(arena, "arena", "y", "the arena's y range [y_min, y_max] (m)");
    const auto range = [&](const char* axis) {
      const std::string key = std::string("arena.") + axis;
      const std::vector<double> v =
          r.numbers(arena[axis], key, {std::string(axis) + "_min", std::string(axis) + "_max"});
      if (!(v[0] < v[1]))
        r.fail(key, arena[axis], "expected " + std::string(axis) + "_min < " + axis + "_max, got [" +
                                     format_number(v[0]) + ", " + format_number(v[1]) + "]");
      return v;
    };
    const std::vector<double> x = range("x"), y = range("y");
    spec.arena = ArenaSpec{x[0], x[1], y[0], y[1]};
  }
  return spec;
}

// ---- imperfections ------------------------------------------------------------------

using ValueReader = std::function<double(const YAML::Node&, const std::string&)>;

/// A number (constant: lo == hi) or {uniform: [a, b]} with a <= b; `value` reads and checks
/// one number (the constant, a or b).
UniformRange read_range(const Reader& r, const YAML::Node& node, const std::string& key,
                        const std::string& what, const ValueReader& value) {
  if (node.IsScalar()) {
    const double v = value(node, key);
    return {v, v};
  }
  if (!node.IsMap())
    r.fail(key, node, "expected " + what + ": a number or {uniform: [a, b]}, got " + describe(node));
  r.expect_map(node, key);
  r.require(node, key, "uniform", "uniform: [a, b], the range a value is drawn from");
  const std::string ukey = key + ".uniform";
  const YAML::Node u = node["uniform"];
  if (!u.IsSequence() || u.size() != 2)
    r.fail(ukey, u, "expected a list of 2 numbers [a, b], got " + describe(u));
  const UniformRange range{value(u[0], item_key(ukey, 0)), value(u[1], item_key(ukey, 1))};
  if (range.lo > range.hi)
    r.fail(ukey, u, "expected a <= b in uniform: [a, b], got a = " + format_number(range.lo) +
                        " > b = " + format_number(range.hi));
  return range;
}

/// seed: an integer >= 0 (default 0).
std::uint64_t read_seed(const Reader& r, const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  return r.unsigned_integer(node, "seed", "the seed");
}

Compensation read_compensation(const Reader& r, const YAML::Node& node) {
  const std::vector<std::string> names = {"none", "leader"};
  const std::string name = r.text(node, "network.compensation");
  if (name == "none") return Compensation::none;
  if (name == "leader") return Compensation::leader;
  r.fail("network.compensation", node,
         "unknown compensation " + in_quotes(name) + suggestion(name, names) +
             "; expected one of " + join(names, ", "));
}

NetworkSpec read_network(const Reader& r, const YAML::Node& node) {
  NetworkSpec spec;
  if (!r.optional_map(node, "network")) return spec;
  const YAML::Node delay = node["delay"];
  if (delay.IsDefined())
    spec.delay_s = read_range(r, delay, "network.delay", "a delay in seconds",
                              [&](const YAML::Node& n, const std::string& k) {
                                return r.non_negative(n, k, "a delay (seconds)");
                              });
  const YAML::Node loss = node["loss"];
  if (loss.IsDefined()) {
    if (loss.IsScalar()) {
      spec.loss_model = LossModel::bernoulli;
      spec.loss_probability = r.probability(loss, "network.loss", "a loss probability per message");
    } else if (loss.IsMap()) {
      const std::string key = "network.loss";
      r.expect_map(loss, key);
      r.require(loss, key, "gilbert_elliott", "gilbert_elliott: {p_gb, p_bg, loss_good, loss_bad}");
      const std::string gkey = "network.loss.gilbert_elliott";
      const YAML::Node ge = loss["gilbert_elliott"];
      r.expect_map(ge, gkey);
      r.require(ge, gkey, "p_gb", "p_gb, the probability per message of going from good to bad");
      r.require(ge, gkey, "p_bg", "p_bg, the probability per message of going from bad to good");
      GilbertElliott& g = spec.gilbert_elliott;
      g.p_gb = r.probability(ge["p_gb"], gkey + ".p_gb", "P(good -> bad) per message");
      g.p_bg = r.probability(ge["p_bg"], gkey + ".p_bg", "P(bad -> good) per message");
      if (ge["loss_good"].IsDefined())
        g.loss_good = r.probability(ge["loss_good"], gkey + ".loss_good", "the loss in the good state");
      if (ge["loss_bad"].IsDefined())
        g.loss_bad = r.probability(ge["loss_bad"], gkey + ".loss_bad", "the loss in the bad state");
      spec.loss_model = LossModel::gilbert_elliott;
    } else {
      r.fail("network.loss", loss,
             "expected a loss probability in [0, 1] or {gilbert_elliott: {p_gb, p_bg, loss_good, "
             "loss_bad}}, got " + describe(loss));
    }
  }
  if (node["compensation"].IsDefined()) spec.compensation = read_compensation(r, node["compensation"]);
  return spec;
}

SensingNoise read_sensing(const Reader& r, const YAML::Node& node) {
  SensingNoise noise;
  if (!r.optional_map(node, "sensing")) return noise;
  const YAML::Node n = node["noise"];
  if (!n.IsDefined()) return noise;
  const std::string key = "sensing.noise";
  if (n.IsScalar()) {
    const double sigma = r.non_negative(n, key, "a noise sigma");
    return {sigma, sigma, sigma};
  }
  if (!n.IsMap())
    r.fail(key, n, "expected a noise sigma >= 0 for x, y and theta alike, or {x: s, y: s, theta: s}, "
                   "got " + describe(n));
  r.expect_map(n, key);
  if (n["x"].IsDefined()) noise.sigma_x = r.non_negative(n["x"], key + ".x", "a noise sigma (m)");
  if (n["y"].IsDefined()) noise.sigma_y = r.non_negative(n["y"], key + ".y", "a noise sigma (m)");
  if (n["theta"].IsDefined())
    noise.sigma_theta = r.non_negative(n["theta"], key + ".theta", "a noise sigma (rad)");
  return noise;
}

double read_phase(const Reader& r, const YAML::Node& n, const std::string& k) {
  return r.non_negative(n, k, "a clock phase (seconds)");
}

double read_drift(const Reader& r, const YAML::Node& n, const std::string& k) {
  const double v = r.number(n, k);
  if (!(std::abs(v) < 1e6))
    r.fail(k, n, "expected a clock drift in ppm with |drift| < 1e6 (the clock's period "
                 "T0*(1 + drift*1e-6) must stay positive), got " + Reader::shown(n, v));
  return v;
}

/// clocks: resolved to one RobotClock per robot (id order). A phase or drift given as a
/// range is drawn per robot from the seed by the simulator's rule (sim/clock_draws.hpp). An
/// entry of clocks.robots overrides what it names. The jitter must keep the samples in order:
/// 6 sigma < T0 (1 + drift 1e-6) / 2, drift being the robot's own or, when drawn, the lower
/// end of its range (so the verdict does not depend on the seed).
ClocksSpec read_clocks(const Reader& r, const YAML::Node& node, int n, const ControllerSpec& controller,
                       std::uint64_t seed) {
  ClocksSpec spec;
  if (!r.optional_map(node, "clocks")) return spec;
  if (controller.law == Law::continuous || controller.law == Law::kanayama)
    r.fail("clocks", node,
           std::string("clocks set the sampling instants of the sampled laws, but controller.law is ") +
               (controller.law == Law::continuous ? "continuous" : "kanayama without a period") +
               ", which does not sample; remove clocks or choose a sampled law");
  UniformRange phase, drift;
  double jitter = 0.0;
  if (node["phase"].IsDefined())
    phase = read_range(r, node["phase"], "clocks.phase", "a clock phase in seconds",
                       [&](const YAML::Node& v, const std::string& k) { return read_phase(r, v, k); });
  if (node["drift_ppm"].IsDefined())
    drift = read_range(r, node["drift_ppm"], "clocks.drift_ppm", "a clock drift in ppm",
                       [&](const YAML::Node& v, const std::string& k) { return read_drift(r, v, k); });
  if (node["jitter"].IsDefined())
    jitter = r.non_negative(node["jitter"], "clocks.jitter", "a jitter sigma (seconds)");

  spec.robots = draw_robot_clocks(n, phase, drift, jitter, seed);
  // Which key each robot's jitter and drift come from, for the ordering check below.
  std::vector<std::optional<std::size_t>> jitter_entry(static_cast<std::size_t>(n));  // in clocks.robots
  std::vector<double> worst_drift(static_cast<std::size_t>(n), drift.lo);

  const YAML::Node list = node["robots"];
  if (list.IsDefined()) {
    if (!list.IsSequence())
      r.fail("clocks.robots", list,
             "expected a list of per-robot clocks, each {id, phase, drift_ppm, jitter}, got " +
                 describe(list));
    std::vector<std::string> seen(static_cast<std::size_t>(n));  // id-1 → "clocks.robots[k] (line L)"
    for (std::size_t k = 0; k < list.size(); ++k) {
      const YAML::Node entry = list[k];
      const std::string key = item_key("clocks.robots", k);
      r.expect_map(entry, key);
      r.require(entry, key, "id", "the id of the robot whose clock this is, 1.." + std::to_string(n));
      const std::string id_key = key + ".id";
      const int id = r.integer(entry["id"], id_key, "a robot id");
      if (id < 1 || id > n)
        r.fail(id_key, entry["id"],
               "unknown robot id " + std::to_string(id) + "; the robots are 1.." + std::to_string(n));
      std::string& where = seen[static_cast<std::size_t>(id - 1)];
      if (!where.empty())
        r.fail(id_key, entry["id"],
               "duplicate clock for robot " + std::to_string(id) + " (also " + where + ")");
      where = key + " (line " + std::to_string(r.at(id_key, entry["id"]).line) + ")";
      const auto at = static_cast<std::size_t>(id - 1);
      RobotClock& c = spec.robots[at];
      if (entry["phase"].IsDefined()) c.phase_s = read_phase(r, entry["phase"], key + ".phase");
      if (entry["drift_ppm"].IsDefined()) {
        c.drift_ppm = read_drift(r, entry["drift_ppm"], key + ".drift_ppm");
        worst_drift[at] = c.drift_ppm;
      }
      if (entry["jitter"].IsDefined()) {
        c.jitter_s = r.non_negative(entry["jitter"], key + ".jitter", "a jitter sigma (seconds)");
        jitter_entry[at] = k;
      }
    }
  }
  for (int i = 1; i <= n; ++i) {
    const auto at = static_cast<std::size_t>(i - 1);
    const double own_period = controller.period_s * (1.0 + worst_drift[at] * 1e-6);
    const double sigma = spec.robots[at].jitter_s;
    if (!(6.0 * sigma < own_period / 2.0))
      r.fail(jitter_entry[at] ? item_key("clocks.robots", *jitter_entry[at]) + ".jitter" : "clocks.jitter",
             jitter_entry[at] ? list[*jitter_entry[at]]["jitter"] : node["jitter"],
             "jitter " + format_number(sigma) + " s could reorder robot " + std::to_string(i) +
                 "'s samples: expected 6*jitter < T0*(1 + drift*1e-6)/2 = " +
                 format_number(own_period / 2.0) + " s (T0 = " +
                 format_number(controller.period_s) + " s, drift " +
                 format_number(worst_drift[at]) + " ppm), i.e. jitter < " +
                 format_number(own_period / 12.0) + " s");
  }
  return spec;
}

/// The name also names the output folder (cotrack-out/<name>), so it must be one plain
/// path component: no separators, not "." or "..", on one line.
std::string read_name(const Reader& r, const YAML::Node& node) {
  std::string name = r.text(node, "name");
  if (name.find_first_of("/\\") != std::string::npos || name == "." || name == ".." ||
      has_control_characters(name))
    r.fail("name", node,
           "expected a name usable as a folder name (no '/', '\\', line breaks, not '.' or "
           "'..'), got " + in_quotes(name));
  return name;
}

Scenario read_scenario(const Reader& r, const YAML::Node& root, const std::string& source) {
  r.expect_map(root, "");
  r.require(root, "", "name", "a name for the scenario");
  r.require(root, "", "leader", "a map with pose, v, omega");
  r.require(root, "", "robots", "a list of robots, each {id, pose, offset}");
  r.require(root, "", "graph", "a map with edges");
  r.require(root, "", "controller", "a map with law, kv, komega, period");
  r.require(root, "", "simulation", "a map with t_final");
  std::string name = read_name(r, root["name"]);
  LeaderReference leader = read_leader(r, root["leader"]);
  std::vector<RobotSpec> robots = read_robots(r, root["robots"]);
  const int n = static_cast<int>(robots.size());
  GraphSection graph = read_graph(r, root["graph"], n);
  auto [controller, period] = read_controller(r, root["controller"]);
  const SimulationSpec simulation = read_simulation(r, root["simulation"], period);
  const AnalysisSpec analysis = read_analysis(r, root["analysis"]);
  const std::uint64_t seed = read_seed(r, root["seed"]);
  Imperfections imperfections;
  imperfections.network = read_network(r, root["network"]);
  if (!controller.trigger.periodic() && controller.trigger.predictor == TriggerPredictor::hold &&
      imperfections.network.compensation == Compensation::leader)
    r.fail("controller.trigger.predictor", root["controller"]["trigger"],
           "receivers that compensate (network.compensation: leader) advance what they hold, so they would not "
           "latch the hold prediction; use predictor: leader");
  imperfections.noise = read_sensing(r, root["sensing"]);
  imperfections.clocks = read_clocks(r, root["clocks"], n, controller, seed);
  imperfections.schedule = std::move(graph.schedule);
  if (is_kanayama(controller.law) && !imperfections.schedule.is_static())
    r.fail("graph.schedule", root["graph"]["schedule"],
           "Kanayama's law hears the leader directly at every robot and uses no graph, so a graph "
           "schedule cannot act on it; remove graph.schedule or choose one of the paper's laws");
  RuntimeSpec runtime = read_runtime(r, root["runtime"]);
  if (root["drive"].IsDefined()) {  // the fleet's default base; robots[k].drive overrides it
    const DriveSpec fleet = read_drive(r, root["drive"], "drive");
    for (RobotSpec& robot : robots)
      if (!robot.drive) robot.drive = fleet;
  }
  BodiesSpec bodies = read_bodies(r, root["safety"], root["arena"]);
  return Scenario{std::move(name), std::move(leader), std::move(robots), std::move(graph.graph),
                  controller, simulation, analysis, std::move(imperfections), seed, source,
                  std::move(runtime), std::move(bodies)};
}

/// Walks the parser's events (no tree is built) and records where each document starts.
/// It refuses, at the value where a limit of ScenarioLimits is crossed: nesting deeper than
/// max_depth, more than max_values values with every alias counted as the values it stands
/// for (so a "billion laughs" alias bomb is refused by its expanded size, not its text),
/// and an alias inside the value it names (a cycle, which yaml-cpp would build).
class DocumentScan : public YAML::EventHandler {
 public:
  /// `in_value`: the text is one --set VALUE, which has no lines (line 0, the column in the value).
  DocumentScan(std::string source, std::string key, bool in_value = false)
      : source_(std::move(source)), key_(std::move(key)), in_value_(in_value) {}
  std::vector<YAML::Mark> starts;

  void OnDocumentStart(const YAML::Mark& mark) override {
    starts.push_back(mark);
    open_.clear();
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { value(mark, anchor, 1); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    value(mark, anchor, 1);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const Open& o : open_)
      if (o.anchor == anchor && anchor != YAML::NullAnchor)
        fail(mark, "an alias inside the value its anchor names (a cycle); expected aliases of "
                   "complete values only");
    const auto it = sizes_.find(anchor);
    value(mark, YAML::NullAnchor, it == sizes_.end() ? 1 : it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    std::size_t values;  // of the subtree so far, aliases expanded
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& message) const {
    const int line = mark.is_null() || in_value_ ? 0 : mark.line + 1;
    const std::string column = mark.is_null() ? ""
                               : " (column " + std::to_string(mark.column + 1) + (in_value_ ? " of the value)" : ")");
    throw InputError({source_, line, key_}, message + column);
  }
  void count(const YAML::Mark& mark, std::size_t n) {
    total_ += n;
    if (total_ > ScenarioLimits::max_values)
      fail(mark, "more than " + std::to_string(ScenarioLimits::max_values) +
                     " values, counting each alias as the values it stands for (an alias bomb?); "
                     "the limit is in docs/reliability.md");
  }
  void value(const YAML::Mark& mark, YAML::anchor_t anchor, std::size_t n) {
    count(mark, n);
    if (!open_.empty()) open_.back().values += n;
    if (anchor != YAML::NullAnchor) sizes_[anchor] = n;
  }
  void open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (open_.size() >= static_cast<std::size_t>(ScenarioLimits::max_depth))
      fail(mark, "maps and lists nested more than " + std::to_string(ScenarioLimits::max_depth) +
                     " levels deep; the format needs at most 7 (docs/reliability.md)");
    count(mark, 1);
    open_.push_back({anchor, 1});
  }
  void close() {
    if (open_.empty()) return;
    const Open done = open_.back();
    open_.pop_back();
    if (done.anchor != YAML::NullAnchor) sizes_[done.anchor] = done.values;
    if (!open_.empty()) open_.back().values += done.values;
  }

  std::string source_, key_;
  bool in_value_ = false;
  std::vector<Open> open_;
  std::map<YAML::anchor_t, std::size_t> sizes_;  // anchor → values it stands for
  std::size_t total_ = 0;
};

// ---- overrides ---------------------------------------------------------------------

/// One step of a dotted key: a map key, or a list position.
struct Step {
  std::string name;        // empty for a list position
  std::size_t index = 0;
  bool is_index() const { return name.empty(); }
};

struct Override {
  std::string key;  // canonical dotted key, e.g. "robots[0].pose"
  std::vector<Step> steps;
  YAML::Node value;
};

[[noreturn]] void fail_override(const std::string& key, const std::string& message) {
  throw InputError({kOverrideFile, 0, key}, message);
}

/// "robots[0].pose" → [robots, 0, pose]; nullopt if it is not of that shape.
std::optional<std::vector<Step>> parse_steps(std::string_view key) {
  std::vector<Step> steps;
  std::size_t i = 0;
  const auto is_name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  };
  while (true) {
    const std::size_t start = i;
    while (i < key.size() && is_name_char(key[i])) ++i;
    if (i == start) return std::nullopt;
    steps.push_back({std::string(key.substr(start, i - start)), 0});
    while (i < key.size() && key[i] == '[') {
      const std::size_t digits = ++i;
      while (i < key.size() && std::isdigit(static_cast<unsigned char>(key[i]))) ++i;
      if (i == digits || i >= key.size() || key[i] != ']') return std::nullopt;
      Step step;
      const auto result = std::from_chars(key.data() + digits, key.data() + i, step.index);
      if (result.ec != std::errc()) return std::nullopt;
      steps.push_back(step);
      ++i;
    }
    if (i == key.size()) return steps;
    if (key[i] != '.') return std::nullopt;
    ++i;
  }
}

std::string canonical_key(const std::vector<Step>& steps) {
  std::string key;
  for (const Step& s : steps)
    key = s.is_index() ? item_key(key, s.index) : child_key(key, s.name);
  return key;
}

/// Names the first step of the key that leaves the schema.
void check_override_key(const std::vector<Step>& steps, const std::string& key) {
  std::vector<Step> prefix;
  for (const Step& step : steps) {
    const std::string parent = canonical_key(prefix);
    prefix.push_back(step);
    if (in_schema(pattern_of(canonical_key(prefix)))) continue;
    if (step.is_index())
      fail_override(key, "unknown key: " + parent + " is not a list, so it has no position [" +
                             std::to_string(step.index) + "]");
    const std::vector<std::string> names = children_of(pattern_of(parent));
    if (names.empty())
      fail_override(key, "unknown key " + in_quotes(step.name) + ": " + parent +
                             " holds a value, not keys");
    const std::string where = parent.empty() ? "at the top level" : "in " + parent;
    fail_override(key, "unknown key " + in_quotes(step.name) + " " + where +
                           suggestion(step.name, names) + "; expected one of " + join(names, ", "));
  }
}

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    fail_override("", in_quotes(text) + " is not KEY=VALUE; expected e.g. controller.period=0.1");
  const std::string raw_key = text.substr(0, eq);
  if (raw_key.size() > 256 || has_control_characters(raw_key)) {
    std::string shown;
    if (append_printable(shown, raw_key, 60, true)) shown += "...";
    fail_override(shown, in_quotes(raw_key) + " is not a key; expected names joined by '.' (at most 256 "
                         "bytes, no control characters), e.g. robots[0].pose");
  }
  const auto steps = parse_steps(raw_key);
  if (!steps)
    fail_override(raw_key, in_quotes(raw_key) + " is not a key; expected names joined by '.', "
                           "list positions as [0], e.g. robots[0].pose");
  Override o{canonical_key(*steps), *steps, {}};
  check_override_key(o.steps, o.key);
  const std::string value = text.substr(eq + 1);
  if (value.size() > ScenarioLimits::max_override_bytes)
    fail_override(o.key, "value of " + std::to_string(value.size()) + " bytes; a --set value is "
                         "limited to " + std::to_string(ScenarioLimits::max_override_bytes) +
                         " bytes (docs/reliability.md)");
  try {
    std::istringstream in(value);
    YAML::Parser parser(in);
    DocumentScan scan(kOverrideFile, o.key, true);
    // The first document only, which is what YAML::Load reads: looping until the parser has
    // no more never ends on a stray ',' at block level, which yaml-cpp 0.7 does not advance
    // past (found by tests/fuzz: corpus/scenario/timeout-stray-comma-in-set-value).
    parser.HandleNextDocument(scan);
    o.value = YAML::Load(value);
  } catch (const InputError&) {
    throw;
  } catch (const YAML::Exception& e) {
    fail_override(o.key, "value " + in_quotes(value) + " is not valid YAML: " + one_line(e.msg));
  }
  return o;
}

std::string kind_of(const YAML::Node& node) {
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  if (node.IsScalar()) return "a value";
  return "empty";
}

/// Sets o.value in the tree; records in `set_keys` every key whose subtree now comes
/// from the command line (the key itself and maps created on the way).
void apply_override(YAML::Node root, const Override& o, std::vector<std::string>& set_keys,
                    const std::string& file) {
  YAML::Node cur;
  cur.reset(root);  // reset, not =, which would overwrite the node cur refers to
  std::vector<Step> walked;
  const auto here = [&] { return canonical_key(walked); };
  const auto line_of = [&](const YAML::Node& n) {
    return file + " line " + std::to_string(n.Mark().line + 1);
  };
  for (std::size_t i = 0; i < o.steps.size(); ++i) {
    const Step& step = o.steps[i];
    const bool last = i + 1 == o.steps.size();
    const YAML::Node& view = cur;  // const access never inserts keys
    if (step.is_index()) {
      if (!view.IsSequence())
        fail_override(o.key, "cannot set " + o.key + ": " + here() + " is " + kind_of(view) +
                                 " in " + line_of(view) + ", not a list");
      if (step.index >= view.size())
        fail_override(o.key, "cannot set " + o.key + ": " + here() + " has " +
                                 std::to_string(view.size()) + " entries in " + line_of(view) +
                                 " (positions start at 0)");
      walked.push_back(step);
      if (last) cur[step.index] = o.value;
      else cur.reset(cur[step.index]);
      continue;
    }
    if (!view.IsMap())
      fail_override(o.key, "cannot set " + o.key + ": " + (walked.empty() ? "the document" : here()) +
                               " is " + kind_of(view) + " in " + line_of(view) + ", not a map");
    const YAML::Node existing = view[step.name];
    walked.push_back(step);
    if (last) {
      cur[step.name] = o.value;
      break;
    }
    if (!existing.IsDefined() || existing.IsNull()) {
      if (o.steps[i + 1].is_index())
        fail_override(o.key, "cannot set " + o.key + ": " + here() + " is not in the file");
      cur[step.name] = YAML::Node(YAML::NodeType::Map);
      set_keys.push_back(here());
    }
    cur.reset(cur[step.name]);
  }
  set_keys.push_back(o.key);
}

// ---- parsing the document ------------------------------------------------------------

[[noreturn]] void fail_malformed(const std::string& source, const YAML::Mark& mark,
                                 const std::string& what) {
  const int line = mark.is_null() ? 0 : mark.line + 1;
  const std::string column = mark.is_null() ? "" : " (column " + std::to_string(mark.column + 1) + ")";
  throw InputError({source, line, ""}, "malformed YAML: " + one_line(what) + column);
}

/// Throws unless `text` holds exactly one YAML document. Counting with the event parser,
/// not YAML::LoadAll, because yaml-cpp 0.7 does not advance past a stray ',' at block level
/// and LoadAll then collects empty documents until memory runs out.
void expect_one_document(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentScan counter(source, "");
  while (counter.starts.size() < 2 && parser.HandleNextDocument(counter)) {
  }
  if (counter.starts.size() < 2) return;
  const YAML::Mark& second = counter.starts[1];
  if (second.pos == counter.starts[0].pos) {
    const auto pos = static_cast<std::size_t>(second.pos);
    const std::string found = pos < text.size() ? " " + in_quotes(text.substr(pos, 1)) : "";
    fail_malformed(source, second, "unexpected character" + found);
  }
  throw InputError({source, second.line + 1, ""},
                   "expected one YAML document, found a second one (a '---' line?)");
}

YAML::Node parse_document(std::string_view yaml, const std::string& source) {
  const std::string text(yaml);
  YAML::Node root;
  try {
    expect_one_document(text, source);
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // a net: DocumentScan stops far earlier
    fail_malformed(source, e.mark, "nested too deeply");
  } catch (const YAML::Exception& e) {
    fail_malformed(source, e.mark, e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    throw InputError({source, 0, ""}, "the scenario is empty; expected a scenario: a map with keys " +
                                          join(children_of(""), ", "));
  return root;
}

[[noreturn]] void fail_too_big(const std::string& source, std::uintmax_t bytes) {
  throw InputError({source, 0, ""},
                   "the scenario is " + std::to_string(bytes) + " bytes; scenario files are limited to " +
                       std::to_string(ScenarioLimits::max_bytes) + " bytes (1 MiB, docs/reliability.md)");
}

Scenario load_unchecked(std::string_view yaml, const std::string& source,
                        const std::vector<std::string>& override_texts, const LoadOptions& options) {
  if (yaml.size() > ScenarioLimits::max_bytes) fail_too_big(source, yaml.size());
  std::vector<Override> overrides;
  for (const std::string& text : override_texts) overrides.push_back(parse_override(text));
  YAML::Node root = parse_document(yaml, source);
  const Reader plain(source, {});
  plain.expect_map(root, "");  // the tree must be a map before overrides can go into it
  std::vector<std::string> set_keys;
  for (const Override& o : overrides) apply_override(root, o, set_keys, source);
  return read_scenario(Reader(source, set_keys, options), root, source);
}

/// Turns whatever escaped the checks into an InputError, so nothing foreign reaches the user.
template <typename F>
auto guarded(const std::string& source, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw InputError({source, e.mark.is_null() ? 0 : e.mark.line + 1, ""},
                     "cannot read the scenario: " + one_line(e.msg));
  } catch (const std::exception& e) {
    throw InputError({source, 0, ""}, "cannot read the scenario: " + one_line(e.what()));
  } catch (...) {
    throw InputError({source, 0, ""}, "cannot read the scenario: unknown error");
  }
}

/// What a file that is not a regular file is, for the message.
const char* kind_of_file(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

/// The file's text. Only regular files are read: it is opened without blocking (a FIFO
/// with no writer would block open() forever) and refused unless fstat says it is a
/// regular file (a FIFO, /dev/zero or a socket could be endless); at most
/// ScenarioLimits::max_bytes are read.
std::string read_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    throw InputError({path, 0, ""}, std::string("cannot open the scenario file: ") + std::strerror(error));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw InputError({path, 0, ""}, std::string("cannot open the scenario file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode))
    throw InputError({path, 0, ""}, "cannot open the scenario file: it is a directory");
  if (!S_ISREG(st.st_mode))
    throw InputError({path, 0, ""}, std::string("cannot read the scenario file: it is ") +
                                        kind_of_file(st.st_mode) + ", not a regular file");
  if (static_cast<std::uintmax_t>(st.st_size) > ScenarioLimits::max_bytes)
    fail_too_big(path, static_cast<std::uintmax_t>(st.st_size));
  std::string text(ScenarioLimits::max_bytes + 1, '\0');
  std::size_t size = 0;
  while (size < text.size()) {
    const ssize_t n = ::read(fd, text.data() + size, text.size() - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw InputError({path, 0, ""}, std::string("cannot read the scenario file: ") + std::strerror(errno));
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  if (size > ScenarioLimits::max_bytes) fail_too_big(path, size);  // it grew while read
  text.resize(size);
  return text;
}

}  // namespace

const std::vector<std::string>& scenario_schema_keys() { return kSchema; }

std::string read_scenario_file(const std::string& path) {
  return guarded(path, [&] { return read_file(path); });
}

std::string scenario_yaml(std::string_view yaml, const std::string& source_name,
                          const std::vector<std::string>& overrides) {
  return guarded(source_name, [&] {
    // Validated first, so what is written is a scenario the loader accepts.
    (void)load_unchecked(yaml, source_name, overrides, {});
    YAML::Node root = parse_document(yaml, source_name);
    std::vector<std::string> set_keys;
    for (const std::string& text : overrides) apply_override(root, parse_override(text), set_keys, source_name);
    YAML::Emitter out;
    out << root;
    return std::string(out.c_str()) + "\n";
  });
}

Scenario load_scenario_text(std::string_view yaml, const std::string& source_name,
                            const std::vector<std::string>& overrides, const LoadOptions& options) {
  return guarded(source_name, [&] { return load_unchecked(yaml, source_name, overrides, options); });
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides,
                            const LoadOptions& options) {
  return guarded(path, [&] { return load_unchecked(read_file(path), path, overrides, options); });
}

}  // namespace cotrack
