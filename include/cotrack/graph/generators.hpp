#pragma once
// Graph families for studies and large fleets, leader as node 0 (see graph/digraph.hpp).
//
// Every family contains a directed spanning tree rooted at the leader (Assumption 3), so
// H of (CL-00) is a nonsingular M-matrix for any positive weights:
//
//   chain     0→1→2→…→N                                   (a path: the tree itself)
//   cycle     the chain plus N→1 (the followers form a directed cycle; only 1 is pinned)
//   star      0→i for every i (every robot hears the leader and nobody else)
//   complete  0→1 and j→i for every pair of followers i ≠ j
//   random:k  a random recursive tree (robot i's parent uniform in {0, …, i−1}), then
//             extra in-edges from distinct uniform sources in {0, …, N} \ {i} until robot i
//             has min(k, N) in-neighbours; seeded, identical on every platform
//             (random/splitmix.hpp: splitmix64 and Lemire's unbiased bounded draws, no
//             <random> distribution)
//   file:PATH a text file of edges, one "from to [weight]" per line (commas or spaces,
//             '#' starts a comment), checked like a scenario's graph
//
// All weights are 1 except from files. Large fleets use the CSR form InAdjacency directly
// (12 bytes per edge: a 32-bit source and a double weight), never a list of Edge.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/graph/digraph.hpp"

namespace cotrack {

/// In-neighbour lists in CSR form: robot i (1..N) hears source[e] with weight[e] for
/// e in [row_start[i-1], row_start[i]), sources ascending within a row (as Digraph).
struct InAdjacency {
  int num_robots = 0;
  std::vector<std::uint32_t> row_start;  ///< size N+1, row_start[0] = 0
  std::vector<std::int32_t> source;      ///< 0 = leader
  std::vector<double> weight;            ///< a_ij > 0

  std::size_t num_edges() const noexcept { return source.size(); }
  std::vector<Edge> edges() const;
  Digraph to_digraph() const { return Digraph(num_robots, edges()); }
  static InAdjacency from_digraph(const Digraph& g);
  static InAdjacency from_edges(int num_robots, const std::vector<Edge>& edges);
  /// True iff every robot is reachable from the leader (Assumption 3).
  bool has_spanning_tree_from_leader() const;
};

enum class GraphKind { chain, cycle, star, complete, random, file };

/// A parsed `--graph FAMILY:ARGS` value.
struct GraphFamily {
  GraphKind kind = GraphKind::chain;
  int indegree = 3;   ///< random:k
  std::string path;   ///< file:PATH
  std::string text;   ///< as written, for CSV columns and messages
};

/// Parses "chain", "cycle", "star", "complete", "random:K" (K ≥ 1) or "file:PATH".
/// Throws InputError at `where` otherwise.
GraphFamily parse_graph_family(const std::string& text, const SourceLocation& where);

/// The graph of a family on N robots; `seed` is used by random:k only. A file's graph must
/// have exactly N robots and a spanning tree from the leader (InputError naming the line).
InAdjacency make_graph(const GraphFamily& family, int num_robots, std::uint64_t seed);

InAdjacency chain_graph(int num_robots);
InAdjacency cycle_graph(int num_robots);
InAdjacency star_graph(int num_robots);
InAdjacency complete_graph(int num_robots);
InAdjacency random_graph(int num_robots, int indegree, std::uint64_t seed);
/// Reads an edge file (format above); N is the largest node named. Only regular files.
InAdjacency read_graph_file(const std::string& path);
/// The same from text; `path` names the file in errors. Throws only InputError.
InAdjacency parse_graph_text(std::string_view text, const std::string& path);

}  // namespace cotrack
