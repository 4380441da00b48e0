#include "cotrack/graph/digraph.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace cotrack {

Digraph::Digraph(int num_robots, std::vector<Edge> edges)
    : num_robots_(num_robots), edges_(std::move(edges)) {
  if (num_robots < 1) throw std::invalid_argument("Digraph: need at least one robot");
  std::set<std::pair<int, int>> seen;
  for (const Edge& e : edges_) {
    if (e.from < 0 || e.from > num_robots || e.to < 1 || e.to > num_robots)
      throw std::invalid_argument("Digraph: edge " + std::to_string(e.from) + "->" +
                                  std::to_string(e.to) + " names an unknown node");
    if (e.from == e.to) throw std::invalid_argument("Digraph: self-loop");
    if (!(e.weight > 0.0) || !std::isfinite(e.weight))
      throw std::invalid_argument("Digraph: weights must be positive and finite");
    if (!seen.insert({e.from, e.to}).second)
      throw std::invalid_argument("Digraph: duplicate edge");
  }
  // CSR of in-neighbour lists, sorted by (to, from) so each row is ordered by j.
  std::vector<Edge> sorted = edges_;
  std::sort(sorted.begin(), sorted.end(), [](const Edge& a, const Edge& b) {
    return a.to != b.to ? a.to < b.to : a.from < b.from;
  });
  row_start_.assign(static_cast<std::size_t>(num_robots) + 1, 0);
  for (const Edge& e : sorted) ++row_start_[static_cast<std::size_t>(e.to)];
  for (std::size_t i = 1; i < row_start_.size(); ++i) row_start_[i] += row_start_[i - 1];
  neighbours_.reserve(sorted.size());
  for (const Edge& e : sorted) neighbours_.push_back({e.from, e.weight});
}

std::span<const InNeighbour> Digraph::in_neighbours(int i) const {
  if (i < 1 || i > num_robots_) throw std::out_of_range("Digraph: robot index");
  const auto begin = static_cast<std::size_t>(row_start_[static_cast<std::size_t>(i) - 1]);
  const auto end = static_cast<std::size_t>(row_start_[static_cast<std::size_t>(i)]);
  return std::span<const InNeighbour>(neighbours_).subspan(begin, end - begin);
}

double Digraph::pinning_gain(int i) const {
  for (const InNeighbour& n : in_neighbours(i))
    if (n.j == 0) return n.weight;
  return 0.0;
}

Eigen::MatrixXd Digraph::H() const {
  // (CL-00): h_ij = −a_ij for i ≠ j, h_ii = Σ_{j=0}^N a_ij.
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(num_robots_, num_robots_);
  for (const Edge& e : edges_) {
    const int i = e.to - 1;
    H(i, i) += e.weight;
    if (e.from != 0) H(i, e.from - 1) -= e.weight;
  }
  return H;
}

std::vector<int> Digraph::unreachable_from_leader() const {
  // Breadth-first search from node 0 along out-edges.
  std::vector<std::vector<int>> out(static_cast<std::size_t>(num_robots_) + 1);
  for (const Edge& e : edges_) out[static_cast<std::size_t>(e.from)].push_back(e.to);
  std::vector<bool> reached(out.size(), false);
  std::vector<int> frontier{0};
  reached[0] = true;
  while (!frontier.empty()) {
    const int n = frontier.back();
    frontier.pop_back();
    for (int m : out[static_cast<std::size_t>(n)])
      if (!reached[static_cast<std::size_t>(m)]) {
        reached[static_cast<std::size_t>(m)] = true;
        frontier.push_back(m);
      }
  }
  std::vector<int> unreachable;
  for (int i = 1; i <= num_robots_; ++i)
    if (!reached[static_cast<std::size_t>(i)]) unreachable.push_back(i);
  return unreachable;
}

}  // namespace cotrack
