// Graph families: Assumption 3 by construction, in-degrees, determinism, file parsing.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cotrack/graph/generators.hpp"

namespace cotrack {
namespace {

TEST(Generators, FixedFamiliesHaveTheirEdgesAndASpanningTree) {
  const int n = 6;
  EXPECT_EQ(chain_graph(n).num_edges(), 6u);
  EXPECT_EQ(cycle_graph(n).num_edges(), 7u);
  EXPECT_EQ(star_graph(n).num_edges(), 6u);
  EXPECT_EQ(complete_graph(n).num_edges(), 1u + 6u * 5u);
  for (const InAdjacency& g : {chain_graph(n), cycle_graph(n), star_graph(n), complete_graph(n)}) {
    EXPECT_TRUE(g.has_spanning_tree_from_leader());
    EXPECT_TRUE(g.to_digraph().has_spanning_tree_from_leader());  // Digraph agrees
  }
  // Without the edge 0→1 nothing is reached, and both forms say so.
  const InAdjacency cut = InAdjacency::from_edges(3, {{1, 2, 1.0}, {2, 3, 1.0}, {3, 1, 1.0}});
  EXPECT_FALSE(cut.has_spanning_tree_from_leader());
  EXPECT_EQ(cut.to_digraph().unreachable_from_leader(), (std::vector<int>{1, 2, 3}));
  // Robot 1 of the cycle hears 0 and N, in ascending order (the Digraph's CSR order).
  const InAdjacency c = cycle_graph(n);
  ASSERT_EQ(c.row_start[1], 2u);
  EXPECT_EQ(c.source[0], 0);
  EXPECT_EQ(c.source[1], n);
}

TEST(Generators, RandomGraphHasTheInDegreeASpanningTreeAndNoDuplicates) {
  for (int n : {1, 2, 3, 10, 1000}) {
    for (int k : {1, 3}) {
      const InAdjacency g = random_graph(n, k, 42);
      EXPECT_TRUE(g.has_spanning_tree_from_leader()) << n << " " << k;
      for (int i = 1; i <= n; ++i) {
        const auto deg = static_cast<int>(g.row_start[i] - g.row_start[i - 1]);
        EXPECT_EQ(deg, std::min(k, n));
        for (std::uint32_t e = g.row_start[i - 1]; e < g.row_start[i]; ++e) {
          EXPECT_NE(g.source[e], i);
          EXPECT_GE(g.source[e], 0);
          EXPECT_LE(g.source[e], n);
          if (e > g.row_start[i - 1]) {
            EXPECT_LT(g.source[e - 1], g.source[e]);
          }
        }
      }
      // The Digraph accepts it (no duplicates, no self-loops) and agrees on reachability.
      EXPECT_TRUE(g.to_digraph().has_spanning_tree_from_leader());
    }
  }
}

TEST(Generators, RandomGraphIsDeterministicInItsSeed) {
  const InAdjacency a = random_graph(500, 3, 7), b = random_graph(500, 3, 7), c = random_graph(500, 3, 8);
  EXPECT_EQ(a.source, b.source);
  EXPECT_NE(a.source, c.source);
}

TEST(Generators, InAdjacencyRoundTripsThroughDigraph) {
  const InAdjacency g = random_graph(50, 3, 3);
  const InAdjacency back = InAdjacency::from_digraph(g.to_digraph());
  EXPECT_EQ(back.row_start, g.row_start);
  EXPECT_EQ(back.source, g.source);
  EXPECT_EQ(back.weight, g.weight);
}

TEST(Generators, ParsesFamiliesAndRejectsBadOnes) {
  const SourceLocation at{"--graph", 0, "--graph"};
  EXPECT_EQ(parse_graph_family("chain", at).kind, GraphKind::chain);
  EXPECT_EQ(parse_graph_family("random:2", at).indegree, 2);
  EXPECT_EQ(parse_graph_family("file:g.txt", at).path, "g.txt");
  for (const char* bad : {"tree", "random", "random:0", "random:x", "chain:3", "file:"})
    EXPECT_THROW(parse_graph_family(bad, at), InputError) << bad;
}

TEST(Generators, ReadsEdgeFilesAndNamesTheLineOfAnError) {
  const auto dir = std::filesystem::temp_directory_path() / "cotrack_generators_test";
  std::filesystem::create_directories(dir);
  const auto good = (dir / "good.txt").string(), bad = (dir / "bad.txt").string();
  std::ofstream(good) << "# paper graph\n0 1\n1,2\n2 3 0.5\n3 4\n4 1\n1 3\n";
  const InAdjacency g = read_graph_file(good);
  EXPECT_EQ(g.num_robots, 4);
  EXPECT_EQ(g.num_edges(), 6u);
  EXPECT_EQ(g.to_digraph().pinning_gain(1), 1.0);
  std::ofstream(bad) << "0 1\n1 2\n2 2\n";
  try {
    read_graph_file(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);
  }
  std::ofstream(bad) << "1 2\n2 1\n0 3\n";  // robots 1, 2 unreachable from the leader
  EXPECT_THROW(read_graph_file(bad), InputError);
  EXPECT_THROW(make_graph(parse_graph_family("file:" + good, {}), 5, 0), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cotrack
