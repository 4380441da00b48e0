#pragma once
// Typed access to a scenario's YAML tree with locations: every value read as a number, an
// integer, a probability, a pose, an expression of t… or refused with an InputError naming
// the file, the 1-based line and the dotted key. A key whose subtree a --set override wrote
// is reported at file "--set", line 0. Maps are checked against the schema
// (scenario_schema.hpp): unknown keys, with a "did you mean", and duplicate keys are refused.
// Internal to src/io; the section readers (scenario_sections.hpp) are its users.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/leader/expression.hpp"
#include "cotrack/model/pose.hpp"

namespace cotrack::io_internal {

/// The file named by errors in values that --set wrote.
inline constexpr const char* kOverrideFile = "--set";

/// "a map", "a list of 2 items", "'abc'", "nothing (null)".
std::string describe(const YAML::Node& node);

class Reader {
 public:
  /// `overridden`: the keys whose subtrees came from --set (apply_override's `set_keys`).
  Reader(std::string file, std::vector<std::string> overridden, LoadOptions options = {})
      : file_(std::move(file)), overridden_(std::move(overridden)), options_(options) {}
  const LoadOptions& options() const { return options_; }

  SourceLocation at(const std::string& key, const YAML::Node& node) const;

  [[noreturn]] void fail(const std::string& key, const YAML::Node& node,
                         const std::string& message) const {
    throw InputError(at(key, node), message);
  }

  /// `node` is a map whose keys are all in the schema at `key`, each written once.
  void expect_map(const YAML::Node& node, const std::string& key) const;

  /// Like expect_map, but a missing or empty (`key:` with no value) section is fine.
  bool optional_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsDefined() || node.IsNull()) return false;
    expect_map(node, key);
    return true;
  }

  /// Throws "missing required key" unless `map` has `name`.
  void require(const YAML::Node& map, const std::string& key, const std::string& name,
               const std::string& expected) const;

  std::string text(const YAML::Node& node, const std::string& key) const;
  /// true or false (YAML 1.2's core schema: also True, TRUE, False, FALSE).
  bool boolean(const YAML::Node& node, const std::string& key) const;

  /// A finite number, written plainly (0.04, 1e-12) or as a constant expression (-pi/6).
  double number(const YAML::Node& node, const std::string& key) const;

  double positive(const YAML::Node& node, const std::string& key, const std::string& what) const;

  int integer(const YAML::Node& node, const std::string& key, const std::string& what) const;

  double non_negative(const YAML::Node& node, const std::string& key, const std::string& what) const;

  double probability(const YAML::Node& node, const std::string& key, const std::string& what) const;

  /// An integer 0 .. 2^64 - 1, written plainly (no sign, no expression).
  std::uint64_t unsigned_integer(const YAML::Node& node, const std::string& key,
                                 const std::string& what) const;

  /// A list of exactly `names.size()` numbers, e.g. [x, y, theta].
  std::vector<double> numbers(const YAML::Node& node, const std::string& key,
                              const std::vector<std::string>& names) const;

  Pose pose(const YAML::Node& node, const std::string& key) const {
    const std::vector<double> p = numbers(node, key, {"x", "y", "theta"});
    return {p[0], p[1], p[2]};
  }

  /// A function of t (a plain number is a constant function).
  Expression expression(const YAML::Node& node, const std::string& key) const;

  /// "-1", or "'-pi/6' = -0.5235987755982988" when the text was an expression.
  static std::string shown(const YAML::Node& node, double value);

 private:
  bool is_overridden(const std::string& key) const;

  std::string file_;
  std::vector<std::string> overridden_;
  LoadOptions options_;
  mutable std::map<std::string, int> null_value_lines_;  // key → line of `key:` with no value
};

}  // namespace cotrack::io_internal
