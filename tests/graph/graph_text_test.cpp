// Graph files as text (parse_graph_text, which read_graph_file calls): what fuzzing and
// hostile files need of it — a node number that names more robots than the file has edges
// is refused before anything N-sized is allocated, tokens in messages are cut, and only
// regular files are read.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "cotrack/graph/generators.hpp"

namespace cotrack {
namespace {

InputError error_of(const std::string& text) {
  try {
    parse_graph_text(text, "g.txt");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "parsed: " << text;
  return InputError({}, "");
}

TEST(GraphText, AHugeNodeNumberIsRefusedWithoutAllocatingForIt) {
  const auto start = std::chrono::steady_clock::now();
  const InputError e = error_of("0 1\n1 2000000000\n");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.1);
  EXPECT_EQ(e.where().line, 2);
  EXPECT_NE(std::string(e.what()).find("node 2000000000 makes 2000000000 robots, but the file has only 2 edges"),
            std::string::npos)
      << e.what();
}

TEST(GraphText, AsManyRobotsAsEdgesIsStillAccepted) {
  const InAdjacency a = parse_graph_text("0 1\n1 2\n2 3\n", "g.txt");
  EXPECT_EQ(a.num_robots, 3);
  EXPECT_TRUE(a.has_spanning_tree_from_leader());
}

TEST(GraphText, TokensInMessagesAreCutAndPrintable) {
  const InputError e = error_of("0 " + std::string(1000, '7') + "x\n");
  EXPECT_LT(std::string(e.what()).size(), 200u) << e.what();
  const InputError w = error_of("0 1 \x01\x02\n");
  EXPECT_EQ(std::string(w.what()).find('\x01'), std::string::npos);
  EXPECT_NE(std::string(w.what()).find("expected a weight, got \"??\""), std::string::npos) << w.what();
}

TEST(GraphText, OnlyRegularFilesAreRead) {
  const std::filesystem::path fifo = std::filesystem::temp_directory_path() / ("cotrack-graph-fifo-" + std::to_string(::getpid()));
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    read_graph_file(fifo.string());
    ADD_FAILURE() << "read a FIFO";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  std::filesystem::remove(fifo);
}

}  // namespace
}  // namespace cotrack
