#pragma once
// The communication graph Ḡ = (V̄, Ē) of Section II, leader as node 0.
//
// An edge (j, i) with weight a_ij > 0 means robot i receives from j (j = 0: the leader;
// a_i0 > 0 is robot i's pinning gain). From the weights, (CL-00) defines
//
//     H = [h_ij] ∈ R^{N×N},   h_ij = −a_ij (i ≠ j),   h_ii = Σ_{j=0}^{N} a_ij ,
//
// the Laplacian of the followers' subgraph plus diag(a_10, …, a_N0). Assumption 3 asks
// that Ḡ contains a directed spanning tree rooted at node 0, i.e. every robot can be
// reached from the leader along edges; then every eigenvalue of H has a positive real
// part (H is a nonsingular M-matrix).
//
// Construction validates only structural invariants (indices in range, weights > 0, no
// self-loops or duplicates) and throws std::invalid_argument. Those rules are written once,
// in EdgeChecker; the readers of user files (graph files, scenario files) check with it
// first and report its verdict with file, line and key.

#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

namespace cotrack {

/// A directed edge `from → to` with weight a_{to,from} > 0: `to` receives from `from`.
struct Edge {
  int from = 0;
  int to = 0;
  double weight = 1.0;
};

/// One entry of robot i's in-neighbour list: neighbour j (0 = leader) and weight a_ij.
struct InNeighbour {
  int j = 0;
  double weight = 0.0;
};

/// What can be wrong with an edge, in the order EdgeChecker looks.
enum class EdgeFault {
  none,
  unknown_source,  ///< `from` is not a node 0..N
  into_leader,     ///< `to` is 0: the leader receives from nobody
  unknown_target,  ///< `to` is not a robot 1..N
  self_loop,       ///< from == to
  bad_weight,      ///< the weight is not positive and finite
  duplicate,       ///< (from, to) was accepted before
};

/// The structural rules of a digraph's edges, checked one edge at a time so that each
/// reader can say where a bad edge came from in its own error type.
class EdgeChecker {
 public:
  /// Nodes are 0..num_robots. Without a count (a graph file, whose N is its largest node),
  /// every node >= 0 is known.
  explicit EdgeChecker(std::optional<int> num_robots, std::size_t expected_edges = 0);

  /// The first rule `e` breaks, or none. An edge without a fault is accepted: remembered,
  /// so that a later edge with the same (from, to) is a duplicate.
  EdgeFault check(const Edge& e);
  /// For a duplicate: the 0-based position, among the accepted edges, of the one it repeats.
  std::size_t first_index(const Edge& e) const;

 private:
  static std::uint64_t key(const Edge& e) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(e.from)) << 32 |
           static_cast<std::uint32_t>(e.to);
  }
  std::optional<int> num_robots_;
  std::unordered_map<std::uint64_t, std::size_t> accepted_;  // (from, to) → position
};

/// Robots (ids 1..N, ascending) that no directed path from the leader (node 0) reaches,
/// given in-neighbour lists in CSR form: robot i hears source[e] for e in
/// [row_start[i-1], row_start[i]), row_start of size N+1 with row_start[0] = 0 (the layout of
/// Digraph and of InAdjacency, graph/generators.hpp). Empty iff Assumption 3 holds. The one
/// reachability search of the graph layer: linear in N + edges, so it serves 10^6 robots.
std::vector<int> unreachable_from_leader(int num_robots, std::span<const std::uint32_t> row_start,
                                         std::span<const std::int32_t> source);

class Digraph {
 public:
  Digraph() = default;
  /// Robots are numbered 1..num_robots, the leader is 0.
  Digraph(int num_robots, std::vector<Edge> edges);

  int num_robots() const noexcept { return num_robots_; }
  const std::vector<Edge>& edges() const noexcept { return edges_; }

  /// In-neighbours of robot i (1..N), ordered by j ascending: CSR storage.
  std::span<const InNeighbour> in_neighbours(int i) const;
  /// a_i0: the weight with which robot i hears the leader (0 if it does not).
  double pinning_gain(int i) const;

  /// H of (CL-00).
  Eigen::MatrixXd H() const;

  /// Robots (ids 1..N) not reachable from the leader; empty iff Assumption 3 holds.
  std::vector<int> unreachable_from_leader() const;
  bool has_spanning_tree_from_leader() const { return unreachable_from_leader().empty(); }

 private:
  int num_robots_ = 0;
  std::vector<Edge> edges_;
  std::vector<std::uint32_t> row_start_;  // CSR: in-neighbours of i at [row_start_[i-1], row_start_[i])
  std::vector<InNeighbour> neighbours_;  // CSR payload
};

}  // namespace cotrack
