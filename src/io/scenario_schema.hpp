#pragma once
// The schema of the scenario format: one list of every key (docs/scenario-format.md). It
// drives the unknown-key checks of each map, the key lists in messages and the validation
// of --set keys, so they cannot disagree. Internal to src/io; the list itself is public as
// scenario_schema_keys() (cotrack/io/scenario_file.hpp).

#include <string>
#include <vector>

namespace cotrack::io_internal {

/// "robots[2].pose[1]" → "robots[].pose[]".
std::string pattern_of(const std::string& key);

/// Whether `pattern` (as pattern_of gives it) is a key of the format.
bool in_schema(const std::string& pattern);

/// The key names allowed directly inside the map at `pattern` ("" is the document), in
/// schema order.
std::vector<std::string> children_of(const std::string& pattern);

}  // namespace cotrack::io_internal
