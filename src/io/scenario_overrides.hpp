#pragma once
// The --set overrides: "dotted.key=VALUE" strings parsed, their keys checked against the
// schema (no file needed), their VALUE parsed as YAML (after the hostile-input scan), and
// applied to the document's tree before it is read. Every error is an InputError at file
// "--set", line 0, naming the key. Internal to src/io.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>
#include <vector>

namespace cotrack::io_internal {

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

/// "robots[0].pose=[0,0,0]" → the override, its key in the schema and its value valid YAML.
Override parse_override(const std::string& text);

/// Sets o.value in the tree `root` (a map) of `file`; records in `set_keys` every key whose
/// subtree now comes from the command line (the key itself and maps created on the way).
void apply_override(YAML::Node root, const Override& o, std::vector<std::string>& set_keys,
                    const std::string& file);

}  // namespace cotrack::io_internal
