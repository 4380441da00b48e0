// The hostile-input scanner (yaml_guard.hpp): DocumentScan walks the parser's events and
// refuses YAML past the limits of ScenarioLimits before any tree is built.

#include "yaml_guard.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "message_text.hpp"
#include "yaml_reader.hpp"  // kOverrideFile

namespace cotrack::io_internal {
namespace {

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

}  // namespace

namespace {

bool starts_with(const std::string& text, std::string_view prefix) { return text.rfind(prefix, 0) == 0; }

/// The text of line `line` (0-based) of `text`, or nothing.
std::optional<std::string_view> line_of(std::string_view text, int line) {
  std::size_t begin = 0;
  for (int k = 0; k < line; ++k) {
    begin = text.find('\n', begin);
    if (begin == std::string_view::npos) return std::nullopt;
    ++begin;
  }
  if (begin > text.size()) return std::nullopt;
  const std::size_t end = text.find('\n', begin);
  return text.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin);
}

bool tab_in_indentation(std::string_view line) {
  for (char c : line) {
    if (c == '\t') return true;
    if (c != ' ') return false;
  }
  return false;
}

}  // namespace

std::string malformed_hint(const std::string& what, const YAML::Mark& mark, std::string_view text) {
  if (!mark.is_null() && !text.empty()) {
    for (int l = mark.line; l >= std::max(0, mark.line - 1); --l) {
      const auto line = line_of(text, l);
      if (line && tab_in_indentation(*line))
        return "line " + std::to_string(l + 1) + " is indented with a tab; YAML indents with spaces only";
    }
  }
  if (starts_with(what, "nested too deeply"))
    return "maps and lists nest at most " + std::to_string(ScenarioLimits::max_depth) + " levels";
  if (starts_with(what, "illegal map value"))
    return "check for a key without its colon on this line or the one above (write 'key: value', a space after "
           "the colon), and quote a value that holds ': '";
  if (starts_with(what, "end of map flow not found") || starts_with(what, "illegal flow end"))
    return "check that every '{' has its '}' and that the items are separated by commas";
  if (starts_with(what, "end of sequence flow not found"))
    return "check that every '[' has its ']' and that the items are separated by commas";
  if (starts_with(what, "end of map not found") || starts_with(what, "end of sequence not found"))
    return "check the indentation: the keys of one map (and the '- ' items of one list) start in the same "
           "column, and a key that holds a map ends with a colon";
  if (starts_with(what, "illegal block entry"))
    return "check the indentation of the '- ' items, and that the key above them ends with a colon";
  if (starts_with(what, "end of quoted scalar not found") || starts_with(what, "illegal EOF in scalar") ||
      starts_with(what, "unknown escape character"))
    return "check the quotes: every opening \" or ' needs its closing one (in \"...\", a backslash starts an escape)";
  if (starts_with(what, "illegal map key"))
    return "check for a key where a value was expected (a missing comma or a colon too many)";
  return "check the indentation (spaces, keys of one map in one column) and that every key is followed by a "
         "colon and a space";
}

[[noreturn]] void fail_malformed(const std::string& source, const YAML::Mark& mark,
                                 const std::string& what, std::string_view text) {
  const int line = mark.is_null() ? 0 : mark.line + 1;
  const std::string column = mark.is_null() ? "" : " (column " + std::to_string(mark.column + 1) + ")";
  throw InputError({source, line, ""},
                   "malformed YAML: " + one_line(what) + column + "; " + malformed_hint(what, mark, text));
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
    fail_malformed(source, second, "unexpected character" + found, text);
  }
  throw InputError({source, second.line + 1, ""},
                   "expected one YAML document, found a second one (a '---' line?)");
}

void scan_override_value(const std::string& value, const std::string& key) {
  std::istringstream in(value);
  YAML::Parser parser(in);
  DocumentScan scan(kOverrideFile, key, true);
  // The first document only, which is what YAML::Load reads: looping until the parser has
  // no more never ends on a stray ',' at block level, which yaml-cpp 0.7 does not advance
  // past (found by tests/fuzz: corpus/scenario/timeout-stray-comma-in-set-value).
  parser.HandleNextDocument(scan);
}

}  // namespace cotrack::io_internal
