// The scenario reader's message text: printable one-line quotes, numbers, typo suggestions
// and dotted keys (message_text.hpp).

#include "message_text.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>

namespace cotrack::io_internal {

/// Levenshtein distance, letters compared without case.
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

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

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

std::string in_quotes(std::string_view text) {
  constexpr std::size_t kMax = 60;
  std::string out = "'";
  if (append_printable(out, text, kMax, true)) out += "...";
  return out + "'";
}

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

const std::string* closest(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string* best = nullptr;
  std::size_t best_distance = 3;  // a typo is at most two edits away
  if (name.size() > 64) return nullptr;  // no key of the format is within two edits (and it costs O(size))
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance && d < name.size()) best = &c, best_distance = d;
  }
  return best;
}

std::string suggestion(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string* best = closest(name, candidates);
  return best ? " (did you mean '" + *best + "'?)" : "";
}

std::string child_key(const std::string& key, const std::string& name) {
  return key.empty() ? name : key + "." + name;
}

std::string item_key(const std::string& key, std::size_t index) {
  return key + "[" + std::to_string(index) + "]";
}

}  // namespace cotrack::io_internal
