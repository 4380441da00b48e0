#pragma once
// The hostile-input scanner: YAML text is walked by the parser's events, before yaml-cpp
// builds a tree, and refused where it crosses a limit of ScenarioLimits (nesting deeper than
// max_depth, more than max_values values with every alias counted as the values it stands
// for, an alias inside the value it names), so an alias bomb or a 10^5-deep nesting is
// refused in well under a second with bounded memory. Internal to src/io.

#include <yaml-cpp/mark.h>

#include <string>
#include <string_view>

namespace cotrack::io_internal {

/// InputError "malformed YAML: <what> (column C); <what to check>" at `mark`'s line of
/// `source`. What to check follows from yaml-cpp's message (a missing colon, the indentation,
/// an unclosed bracket or quote) and from `text`, the document, when given: a tab in the
/// indentation of that line or the one before is named.
[[noreturn]] void fail_malformed(const std::string& source, const YAML::Mark& mark,
                                 const std::string& what, std::string_view text = {});

/// What to check for yaml-cpp's message `what` at `mark` of `text` (see fail_malformed).
std::string malformed_hint(const std::string& what, const YAML::Mark& mark, std::string_view text);

/// Throws unless `text` holds exactly one YAML document within the limits (InputError at
/// `source` and the line where it goes wrong). A YAML::Exception of the parser passes.
void expect_one_document(const std::string& text, const std::string& source);

/// Throws unless the first YAML document of `value`, the VALUE of `--set key=VALUE`, is within
/// the limits (InputError at file "--set", line 0, `key`, the column in the value). A
/// YAML::Exception of the parser passes.
void scan_override_value(const std::string& value, const std::string& key);

}  // namespace cotrack::io_internal
