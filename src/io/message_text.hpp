#pragma once
// How the scenario reader writes user text, numbers and keys into its error messages: one
// printable line, quoted user text cut at 60 bytes, "did you mean" suggestions for typos,
// dotted keys with 0-based list positions. Internal to src/io (the scenario reader's parts).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace cotrack::io_internal {

std::string join(const std::vector<std::string>& parts, const std::string& sep);

/// Appends `text` to `out` as printable one-line text: valid UTF-8 sequences (such as ω)
/// kept, line breaks and tabs written as \\n, \\r, \\t (or a space when `escape_breaks` is
/// false), other control characters and bytes that are not UTF-8 as '?'. At most
/// `max_bytes` of `text` are used, cut at a character boundary; returns whether it was cut.
bool append_printable(std::string& out, std::string_view text, std::size_t max_bytes,
                      bool escape_breaks);

/// User text inside a message: quoted, on one line (the CLI prints one line), not too long.
std::string in_quotes(std::string_view text);

/// A foreign exception message (yaml-cpp's, which may quote a raw byte of the input),
/// flattened to one printable line.
std::string one_line(const std::string& text);

bool has_control_characters(std::string_view text);

/// The shortest text that reads back as `value` ("0.04", "1e-12").
std::string format_number(double value);

/// Levenshtein distance (insertions, deletions, substitutions), letters compared without case.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate that is a plausible typo of `name` (at most two edits, the nearest first
/// in order), or nullptr.
const std::string* closest(std::string_view name, const std::vector<std::string>& candidates);

/// " (did you mean 'period'?)" if one candidate is a plausible typo of `name`, else "".
std::string suggestion(std::string_view name, const std::vector<std::string>& candidates);

/// "controller" + "period" → "controller.period" ("" + "name" → "name").
std::string child_key(const std::string& key, const std::string& name);

/// "robots" + 2 → "robots[2]".
std::string item_key(const std::string& key, std::size_t index);

}  // namespace cotrack::io_internal
