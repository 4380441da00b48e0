// The --set overrides (scenario_overrides.hpp): a KEY=VALUE parsed and checked against the
// schema, then set in the document's tree, every failure located at "--set".

#include "scenario_overrides.hpp"

#include <cctype>
#include <charconv>
#include <optional>
#include <string_view>

#include "cotrack/error.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "message_text.hpp"
#include "scenario_schema.hpp"
#include "yaml_guard.hpp"
#include "yaml_reader.hpp"  // kOverrideFile

namespace cotrack::io_internal {
namespace {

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

/// What a node of the tree is, for "cannot set" messages.
std::string kind_of(const YAML::Node& node) {
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  if (node.IsScalar()) return "a value";
  return "empty";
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
                           unknown_key_hint(step.name, pattern_of(parent), names) + "; expected one of " +
                           join(names, ", "));
  }
}

}  // namespace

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
    scan_override_value(value, o.key);  // its first document, the one YAML::Load reads
    o.value = YAML::Load(value);
  } catch (const InputError&) {
    throw;
  } catch (const YAML::Exception& e) {
    fail_override(o.key, "value " + in_quotes(value) + " is not valid YAML: " + one_line(e.msg));
  }
  return o;
}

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

}  // namespace cotrack::io_internal
