// The loader's limits (ScenarioLimits, docs/reliability.md) at their edges: what is one
// below a limit still loads or fails for its own reason, one above is refused by the
// limit, and messages quoting hostile bytes stay printable UTF-8 on one line.

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "cotrack/io/scenario_file.hpp"
#include "io/scenario_test_support.hpp"

namespace cotrack {
namespace {

using test::error_of;
using test::kValid;
using test::located;

/// Whether `text` is valid UTF-8 with no control characters.
bool printable_utf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n == 0 || i + n > text.size()) return false;
    if (n == 1 && (c < 0x20 || c == 0x7F)) return false;
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return false;
    i += n;
  }
  return true;
}

std::string nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(ScenarioLimits, NestingAtTheLimitIsParsedOneMoreIsRefused) {
  // The document's map is level 1; `leader: [[...]]` with 31 brackets is level 32.
  const InputError at = error_of("name: x\nleader: " + nested(ScenarioLimits::max_depth - 1) + "\n");
  EXPECT_EQ(at.message().find("nested"), std::string::npos) << at.what();
  EXPECT_TRUE(located(error_of("name: x\nleader: " + nested(ScenarioLimits::max_depth) + "\n"), "test.yaml", 2,
                      "", "nested more than 32 levels"));
}

TEST(ScenarioLimits, ValuesAtTheLimitAreParsedOneMoreIsRefused) {
  // map, "name", "x", "robots", the list: 5 values, then k numbers.
  const auto list_of = [](std::size_t k) {
    std::string text = "name: x\nrobots: [";
    for (std::size_t i = 0; i < k; ++i) text += i ? ",1" : "1";
    return text + "]\n";
  };
  const std::size_t k = ScenarioLimits::max_values - 5;
  const InputError at = error_of(list_of(k));
  EXPECT_EQ(at.message().find("values"), std::string::npos) << at.what();
  EXPECT_TRUE(located(error_of(list_of(k + 1)), "test.yaml", 2, "", "more than 200000 values"));
}

TEST(ScenarioLimits, AliasesCountAsWhatTheyStandFor) {
  // 1000 values behind one anchor, aliased 200 times: 200000 values, though the text is short.
  std::string text = "name: x\nanalysis:\n  a: &a [";
  for (int i = 0; i < 999; ++i) text += i ? ",1" : "1";
  text += "]\n  b: [";
  for (int i = 0; i < 200; ++i) text += i ? ", *a" : "*a";
  text += "]\n";
  EXPECT_TRUE(located(error_of(text), "test.yaml", 4, "", "alias bomb"));
}

TEST(ScenarioLimits, OrdinaryAliasesStillLoad) {
  const auto scenario = [](const std::string& leader_pose, const std::string& robot_pose) {
    return "name: alias\n"
           "leader: {pose: " + leader_pose + ", v: 1, omega: 0.5}\n"
           "robots:\n  - {id: 1, pose: " + robot_pose + "}\n"
           "graph: {edges: [[0, 1]]}\n"
           "controller: {law: sampled, kv: 1, komega: 0.5, period: 0.1}\n"
           "simulation: {t_final: 1}\n";
  };
  const std::string aliased = test::dump(load_scenario_text(scenario("&p [1, 2, 0.5]", "*p"), "test.yaml"));
  EXPECT_EQ(aliased, test::dump(load_scenario_text(scenario("[1, 2, 0.5]", "[1, 2, 0.5]"), "test.yaml")));
  EXPECT_NE(aliased, test::dump(load_scenario_text(scenario("[1, 2, 0.5]", "[0, 0, 0]"), "test.yaml")));
}

TEST(ScenarioLimits, SizeAtTheLimitLoadsOneByteMoreIsRefused) {
  std::string text = kValid + "#";
  text += std::string(ScenarioLimits::max_bytes - text.size() - 1, 'c') + "\n";
  ASSERT_EQ(text.size(), ScenarioLimits::max_bytes);
  EXPECT_NO_THROW(load_scenario_text(text, "test.yaml"));
  text.insert(text.size() - 1, "c");
  EXPECT_TRUE(located(error_of(text), "test.yaml", 0, "", "limited to 1048576 bytes"));
}

TEST(ScenarioLimits, OverrideValueSize) {
  const std::string big(ScenarioLimits::max_override_bytes + 1, '1');
  EXPECT_TRUE(located(error_of(kValid, {"controller.kv=" + big}), "--set", 0, "controller.kv",
                      "limited to 65536 bytes"));
}

TEST(ScenarioLimits, AStrayCommaAfterAnOverrideValueDoesNotHang) {
  // yaml-cpp 0.7 does not advance past a stray ',' at block level: reading documents until
  // there are none never ended (found by tests/fuzz). Only the first document is scanned.
  const auto start = std::chrono::steady_clock::now();
  const InputError e = error_of(kValid, {"controller={law: continuous}\n, 2"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_EQ(e.where().file, "--set") << e.what();
  // yaml-cpp reads the value as its first document, {law: continuous}: kv is then missing.
  EXPECT_TRUE(located(e, "--set", 0, "controller.kv", "missing required key 'kv'"));
}

TEST(ScenarioLimits, RawBytesInYamlCppMessagesArePrintable) {
  // yaml-cpp quotes the offending byte of a bad escape: 0xFF is not UTF-8, 0x01 is a control.
  for (const std::string& bad : {std::string("name: \"\\\xff\"\n"), std::string("name: \"\\\x01\"\n")}) {
    const InputError e = error_of(bad);
    EXPECT_TRUE(located(e, "test.yaml", 1, "", "malformed YAML"));
    EXPECT_TRUE(printable_utf8(e.what())) << e.what();
  }
}

TEST(ScenarioLimits, QuotedTextIsCutAtACharacterBoundary) {
  // 59 ASCII bytes then ω (2 bytes): the 60-byte cut must not split the ω.
  const std::string key = std::string(59, 'k') + "\xcf\x89" + "tail";
  const InputError e = error_of("name: x\n" + key + ": 1\n");
  EXPECT_TRUE(printable_utf8(e.what())) << e.what();
  EXPECT_NE(std::string(e.what()).find(std::string(59, 'k') + "...'"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace cotrack
