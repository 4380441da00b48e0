// Hostile scenario files through the command line, each generated here at test time: an
// alias bomb, nesting 10^5 deep, a 10 MB key, binary garbage, a directory, a FIFO, a
// device. Each must give exit status 2 within a second, with bounded memory, one line on
// stderr naming the file (and the line where there is one), and no output folder.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "support/child_process.hpp"
#include "support/text_files.hpp"

namespace {

namespace fs = std::filesystem;
using cotrack::testing::ChildLimits;
using cotrack::testing::ChildResult;
using cotrack::testing::run_child;
using cotrack::testing::TempDir;

using cotrack::testing::kSanitized;

// The bound is one second; sanitizers slow the parser about tenfold.
constexpr double kSecond = kSanitized ? 10.0 : 1.0;
// Peak resident memory of a refusal (cotrack itself starts at about 15 MB).
constexpr long kMaxRssKb = 128 * 1024;

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

/// stderr is one printable line "cotrack: error: ..." (UTF-8 allowed, no control bytes).
::testing::AssertionResult one_printable_error_line(const std::string& text,
                                                    const std::vector<std::string>& fragments) {
  if (text.empty() || std::count(text.begin(), text.end(), '\n') != 1 || text.back() != '\n')
    return ::testing::AssertionFailure() << "expected exactly one line on stderr, got:\n" << text.substr(0, 2000);
  if (text.rfind("cotrack: error: ", 0) != 0)
    return ::testing::AssertionFailure() << "expected 'cotrack: error: ...', got: " << text.substr(0, 2000);
  for (std::size_t i = 0; i + 1 < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7F)
      return ::testing::AssertionFailure() << "control byte " << int(c) << " at " << i << " in: " << text;
  }
  if (text.size() > 1000)
    return ::testing::AssertionFailure() << "a line of " << text.size() << " bytes";
  for (const std::string& f : fragments)
    if (text.find(f) == std::string::npos)
      return ::testing::AssertionFailure() << "'" << f << "' is not in: " << text;
  return ::testing::AssertionSuccess();
}

/// `cotrack validate FILE` and `cotrack run FILE --out DIR` both refuse it as required.
void expect_refused(const fs::path& file, const TempDir& tmp, const std::vector<std::string>& fragments) {
  ChildLimits limits;
  limits.timeout_s = 20;  // the bound asserted below is far shorter; this only ends a hang
  const fs::path out = tmp.path() / "out";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{COTRACK_CLI, "validate", file.string()},
        std::vector<std::string>{COTRACK_CLI, "run", file.string(), "--out", out.string()}}) {
    SCOPED_TRACE(args[1]);
    const ChildResult r = run_child(args, limits);
    EXPECT_FALSE(r.timed_out);
    EXPECT_EQ(r.status, 2) << r.err.substr(0, 2000);
    EXPECT_TRUE(one_printable_error_line(r.err, fragments));
    EXPECT_LT(r.elapsed_s, kSecond);
    if (!kSanitized) {
      EXPECT_LT(r.max_rss_kb, kMaxRssKb);
    }
    EXPECT_FALSE(fs::exists(out));
  }
}

/// The billion laughs: a0 is one value, a_k nine aliases of a_{k-1}, so a9 stands for 9^9.
std::string alias_bomb() {
  std::string text = "a0: &a0 [lol]\n";
  for (int k = 1; k <= 9; ++k) {
    text += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [";
    for (int j = 0; j < 9; ++j) text += (j ? ", *a" : "*a") + std::to_string(k - 1);
    text += "]\n";
  }
  return text;
}

TEST(HostileYamlCli, AliasBombIsRefusedByItsExpandedSize) {
  TempDir tmp;
  // Lines 1..10; the running count passes 200000 values at a6 (9^6 = 531441), line 7.
  const fs::path file = write(tmp.path(), "bomb.yaml", alias_bomb());
  expect_refused(file, tmp, {file.string() + ":7:", "alias bomb", "200000 values"});
}

TEST(HostileYamlCli, AliasBombUnderAScenarioKey) {
  TempDir tmp;
  std::string text = "name: x\nanalysis:\n";
  for (const std::string& line : cotrack::testing::lines_of(alias_bomb())) text += "  " + line + "\n";
  const fs::path file = write(tmp.path(), "bomb.yaml", text);
  expect_refused(file, tmp, {file.string() + ":9:", "alias bomb"});
}

TEST(HostileYamlCli, AnAliasInsideItsOwnAnchorIsACycle) {
  TempDir tmp;
  const fs::path file = write(tmp.path(), "cycle.yaml", "name: x\nleader: &a\n  pose: *a\n");
  expect_refused(file, tmp, {file.string() + ":3:", "cycle"});
}

TEST(HostileYamlCli, FlowNestingTenToTheFiveDeep) {
  TempDir tmp;
  const std::size_t depth = 100000;
  const fs::path file =
      write(tmp.path(), "deep.yaml", "name: x\nleader: " + std::string(depth, '[') + std::string(depth, ']') + "\n");
  // The document's map is level 1, so the 33rd level is the 32nd '[' (column 9 + 31).
  expect_refused(file, tmp, {file.string() + ":2:", "nested more than 32 levels", "column 40"});
}

TEST(HostileYamlCli, BlockNestingTenToTheFiveDeep) {
  TempDir tmp;
  std::string text = "name: x\nleader:\n";
  for (int k = 0; k < 100000; ++k) text += "- ";
  text += "1\n";
  const fs::path file = write(tmp.path(), "deep.yaml", text);
  expect_refused(file, tmp, {file.string() + ":3:", "nested more than 32 levels"});
}

TEST(HostileYamlCli, MapNestingTenToTheFiveDeep) {
  TempDir tmp;
  std::string text = "name: x\nleader: ";
  for (int k = 0; k < 100000; ++k) text += "{a: ";
  text += "1" + std::string(100000, '}') + "\n";
  const fs::path file = write(tmp.path(), "deep.yaml", text);
  expect_refused(file, tmp, {file.string() + ":2:", "nested more than 32 levels"});
}

TEST(HostileYamlCli, TenMegabyteKeyIsRefusedByTheSizeLimit) {
  TempDir tmp;
  const fs::path file = write(tmp.path(), "key.yaml", std::string(10 << 20, 'k') + ": 1\n");
  expect_refused(file, tmp, {file.string() + ": ", "10485764 bytes", "limited to 1048576 bytes"});
}

TEST(HostileYamlCli, AKeyJustUnderTheSizeLimitIsStillFast) {
  TempDir tmp;
  // An explicit key ("? KEY") may be longer than YAML's 1024 characters for implicit keys;
  // the location's key is cut like the quoted text.
  const fs::path file =
      write(tmp.path(), "key.yaml", "name: x\n? " + std::string((1 << 20) - 20, 'k') + "\n: 1\n");
  expect_refused(file, tmp, {file.string() + ":2: " + std::string(60, 'k') + "...: unknown key 'kkkk", "...'"});
  const fs::path implicit =
      write(tmp.path(), "implicit.yaml", "name: x\n\"" + std::string((1 << 20) - 20, 'k') + "\": 1\n");
  expect_refused(implicit, tmp, {implicit.string() + ":2:", "malformed YAML"});
}

TEST(HostileYamlCli, ALongValueJustUnderTheSizeLimitIsStillFast) {
  TempDir tmp;
  const fs::path file = write(tmp.path(), "name.yaml", "name: " + std::string((1 << 20) - 20, 'n') + "\n");
  expect_refused(file, tmp, {file.string() + ":1:", "missing required key 'leader'"});
}

TEST(HostileYamlCli, ManySmallValuesAreBoundedToo) {
  TempDir tmp;
  std::string text = "name: x\nrobots: [";
  while (text.size() < (1 << 20) - 10) text += "[],";
  const fs::path file = write(tmp.path(), "many.yaml", text + "]\n");
  expect_refused(file, tmp, {file.string() + ":2:", "more than 200000 values"});
}

TEST(HostileYamlCli, BinaryGarbage) {
  TempDir tmp;
  std::mt19937_64 rng(13);  // fixed: the same garbage every run
  for (int trial = 0; trial < 4; ++trial) {
    std::string bytes(64 << 10, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xFF);
    const fs::path file = write(tmp.path(), "garbage" + std::to_string(trial) + ".yaml", bytes);
    expect_refused(file, tmp, {file.string() + ":"});
  }
}

TEST(HostileYamlCli, NulBytes) {
  TempDir tmp;
  const fs::path file = write(tmp.path(), "nul.yaml", std::string(1 << 16, '\0'));
  expect_refused(file, tmp, {file.string() + ":"});
}

TEST(HostileYamlCli, ADirectory) {
  TempDir tmp;
  fs::create_directory(tmp.path() / "dir.yaml");
  expect_refused(tmp.path() / "dir.yaml", tmp, {(tmp.path() / "dir.yaml").string() + ": ", "it is a directory"});
}

TEST(HostileYamlCli, AFifoWithNoWriterDoesNotBlock) {
  TempDir tmp;
  const fs::path fifo = tmp.path() / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_refused(fifo, tmp, {fifo.string() + ": ", "it is a FIFO (named pipe), not a regular file"});
}

TEST(HostileYamlCli, AnEndlessDevice) {
  TempDir tmp;
  expect_refused("/dev/zero", tmp, {"/dev/zero: ", "it is a character device, not a regular file"});
}

TEST(HostileYamlCli, DeeplyNestedOverrideValue) {
  TempDir tmp;
  const std::string value = std::string(30000, '[') + std::string(30000, ']');  // under the 64 KiB limit
  const ChildResult r =
      run_child({COTRACK_CLI, "run", "--set", "leader.omega=" + value, "--out", (tmp.path() / "out").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_printable_error_line(r.err, {"--set: leader.omega: ", "nested more than 32 levels"}));
  EXPECT_LT(r.elapsed_s, kSecond);
}

TEST(HostileYamlCli, AliasBombInAnOverrideValue) {
  std::string value = "{";
  for (const std::string& line : cotrack::testing::lines_of(alias_bomb()))
    value += (value.size() > 1 ? ", " : "") + line;
  value += "}";
  TempDir tmp;
  const ChildResult r =
      run_child({COTRACK_CLI, "run", "--set", "analysis=" + value, "--out", (tmp.path() / "out").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_printable_error_line(r.err, {"--set: analysis: ", "alias bomb"}));
  EXPECT_LT(r.elapsed_s, kSecond);
}

}  // namespace
