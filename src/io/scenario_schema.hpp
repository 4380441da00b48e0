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

/// For a key `name` unknown in the map at `pattern`: " (did you mean controller.period?)"
/// naming the keys of that name elsewhere in the schema (at most three, in schema order, list
/// positions shown as [k]), or, when there is none, the keys outside this map whose name is
/// one edit from it (at least 4 letters); "" when neither exists.
std::string elsewhere_hint(const std::string& name, const std::string& pattern);

/// The hint of an unknown key: a typo of a key of the same map (" (did you mean 'period'?)"),
/// or a key of the same map that it begins (drift → 'drift_ppm'), else elsewhere_hint.
std::string unknown_key_hint(const std::string& name, const std::string& pattern,
                             const std::vector<std::string>& names);

}  // namespace cotrack::io_internal
