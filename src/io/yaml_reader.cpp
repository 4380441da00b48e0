// Typed access to a scenario's YAML tree with locations (yaml_reader.hpp): each reader
// checks one kind of value and names the file, line and key of what it refuses.

#include "yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

#include "message_text.hpp"
#include "scenario_schema.hpp"

namespace cotrack::io_internal {

namespace {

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

}  // namespace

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

SourceLocation Reader::at(const std::string& key, const YAML::Node& node) const {
  if (is_overridden(key)) return {kOverrideFile, 0, key};
  if (node.IsDefined() && node.IsNull()) {
    // yaml-cpp marks an empty value (`kv:`) at the next token, often the next line.
    const auto it = null_value_lines_.find(key);
    if (it != null_value_lines_.end()) return {file_, it->second, key};
  }
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  return {file_, mark.is_null() ? 0 : mark.line + 1, key};
}

void Reader::expect_map(const YAML::Node& node, const std::string& key) const {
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
           "unknown key " + in_quotes(name) + unknown_key_hint(name, pattern_of(key), names) +
               "; expected one of " +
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

void Reader::require(const YAML::Node& map, const std::string& key, const std::string& name,
                     const std::string& expected) const {
  if (!map[name].IsDefined())
    fail(child_key(key, name), map,
         "missing required key " + in_quotes(name) + "; expected " + expected);
}

std::string Reader::text(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar() || node.Scalar().empty())
    fail(key, node, "expected a non-empty text, got " + describe(node));
  return node.Scalar();
}

bool Reader::boolean(const YAML::Node& node, const std::string& key) const {
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail(key, node, "expected true or false, got " + describe(node));
}

double Reader::number(const YAML::Node& node, const std::string& key) const {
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

double Reader::positive(const YAML::Node& node, const std::string& key, const std::string& what) const {
  const double value = number(node, key);
  if (!(value > 0.0))
    fail(key, node, "expected " + what + " > 0, got " + shown(node, value));
  return value;
}

int Reader::integer(const YAML::Node& node, const std::string& key, const std::string& what) const {
  if (!node.IsScalar()) fail(key, node, "expected " + what + " (an integer), got " + describe(node));
  const std::string& s = node.Scalar();
  int value = 0;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || result.ec != std::errc() || result.ptr != s.data() + s.size())
    fail(key, node, "expected " + what + " (an integer), got " + in_quotes(s));
  return value;
}

double Reader::non_negative(const YAML::Node& node, const std::string& key, const std::string& what) const {
  const double value = number(node, key);
  if (!(value >= 0.0))
    fail(key, node, "expected " + what + " >= 0, got " + shown(node, value));
  return value;
}

double Reader::probability(const YAML::Node& node, const std::string& key, const std::string& what) const {
  const double value = number(node, key);
  if (!(value >= 0.0 && value <= 1.0))
    fail(key, node, "expected " + what + ", a probability in [0, 1], got " + shown(node, value));
  return value;
}

std::uint64_t Reader::unsigned_integer(const YAML::Node& node, const std::string& key,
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

std::vector<double> Reader::numbers(const YAML::Node& node, const std::string& key,
                                    const std::vector<std::string>& names) const {
  const std::string shape = "a list of " + std::to_string(names.size()) + " numbers [" +
                            join(names, ", ") + "]";
  if (!node.IsSequence() || node.size() != names.size())
    fail(key, node, "expected " + shape + ", got " + describe(node));
  std::vector<double> values;
  for (std::size_t i = 0; i < names.size(); ++i) values.push_back(number(node[i], item_key(key, i)));
  return values;
}

Expression Reader::expression(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar())
    fail(key, node,
         "expected an expression of t such as \"0.8 + 0.4*sin(t)\" or a number, got " +
             describe(node));
  const std::string& s = node.Scalar();
  if (has_control_characters(s))
    fail(key, node, "expected an expression on one line, got " + in_quotes(s));
  return Expression::of_time(s, at(key, node));
}

std::string Reader::shown(const YAML::Node& node, double value) {
  bool out_of_range = false;
  if (parse_plain_double(node.Scalar(), &out_of_range)) return node.Scalar();
  return in_quotes(node.Scalar()) + " = " + format_number(value);
}

bool Reader::is_overridden(const std::string& key) const {
  for (const std::string& o : overridden_) {
    if (key == o) return true;
    if (key.size() > o.size() && key.compare(0, o.size(), o) == 0 &&
        (key[o.size()] == '.' || key[o.size()] == '['))
      return true;
  }
  return false;
}

}  // namespace cotrack::io_internal
