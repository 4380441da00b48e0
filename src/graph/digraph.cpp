#include "cotrack/graph/digraph.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace cotrack {

EdgeChecker::EdgeChecker(std::optional<int> num_robots, std::size_t expected_edges)
    : num_robots_(num_robots) {
  accepted_.reserve(expected_edges);
}

EdgeFault EdgeChecker::check(const Edge& e) {
  const bool bounded = num_robots_.has_value();
  if (e.from < 0 || (bounded && e.from > *num_robots_)) return EdgeFault::unknown_source;
  if (e.to == 0) return EdgeFault::into_leader;
  if (e.to < 0 || (bounded && e.to > *num_robots_)) return EdgeFault::unknown_target;
  if (e.from == e.to) return EdgeFault::self_loop;
  if (!(e.weight > 0.0) || !std::isfinite(e.weight)) return EdgeFault::bad_weight;
  if (!accepted_.emplace(key(e), accepted_.size()).second) return EdgeFault::duplicate;
  return EdgeFault::none;
}

std::size_t EdgeChecker::first_index(const Edge& e) const {
  const auto it = accepted_.find(key(e));
  if (it == accepted_.end()) throw std::logic_error("EdgeChecker::first_index: the edge was never accepted");
  return it->second;
}

Digraph::Digraph(int num_robots, std::vector<Edge> edges)
    : num_robots_(num_robots), edges_(std::move(edges)) {
  if (num_robots < 1) throw std::invalid_argument("Digraph: need at least one robot");
  EdgeChecker checker(num_robots, edges_.size());
  for (const Edge& e : edges_) {
    switch (checker.check(e)) {
      case EdgeFault::none: break;
      case EdgeFault::unknown_source:
      case EdgeFault::into_leader:
      case EdgeFault::unknown_target:
        throw std::invalid_argument("Digraph: edge " + std::to_string(e.from) + "->" +
                                    std::to_string(e.to) + " names an unknown node");
      case EdgeFault::self_loop: throw std::invalid_argument("Digraph: self-loop");
      case EdgeFault::bad_weight: throw std::invalid_argument("Digraph: weights must be positive and finite");
      case EdgeFault::duplicate: throw std::invalid_argument("Digraph: duplicate edge");
    }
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

std::vector<int> unreachable_from_leader(int num_robots, std::span<const std::uint32_t> row_start,
                                         std::span<const std::int32_t> source) {
  if (num_robots < 1) return {};
  const auto n = static_cast<std::size_t>(num_robots);
  if (row_start.size() != n + 1 || row_start[n] != source.size())
    throw std::invalid_argument("unreachable_from_leader: row_start does not match the sources");
  // The lists say who each robot hears; the search needs whom each node reaches, so first
  // the transposed lists (CSR again, by a counting sort), then a depth-first search from 0.
  std::vector<std::uint32_t> out_start(n + 2, 0);
  for (std::int32_t s : source) ++out_start[static_cast<std::size_t>(s) + 1];
  for (std::size_t v = 1; v < out_start.size(); ++v) out_start[v] += out_start[v - 1];
  std::vector<std::int32_t> out_to(source.size());
  std::vector<std::uint32_t> fill(out_start.begin(), out_start.end() - 1);
  for (std::size_t i = 1; i <= n; ++i)
    for (std::uint32_t e = row_start[i - 1]; e < row_start[i]; ++e)
      out_to[fill[static_cast<std::size_t>(source[e])]++] = static_cast<std::int32_t>(i);
  std::vector<char> seen(n + 1, 0);
  std::vector<std::int32_t> stack{0};
  seen[0] = 1;
  while (!stack.empty()) {
    const auto v = static_cast<std::size_t>(stack.back());
    stack.pop_back();
    for (std::uint32_t e = out_start[v]; e < out_start[v + 1]; ++e) {
      const auto w = static_cast<std::size_t>(out_to[e]);
      if (!seen[w]) seen[w] = 1, stack.push_back(out_to[e]);
    }
  }
  std::vector<int> unreachable;
  for (std::size_t i = 1; i <= n; ++i)
    if (!seen[i]) unreachable.push_back(static_cast<int>(i));
  return unreachable;
}

std::vector<int> Digraph::unreachable_from_leader() const {
  std::vector<std::int32_t> sources;
  sources.reserve(neighbours_.size());
  for (const InNeighbour& n : neighbours_) sources.push_back(n.j);
  return cotrack::unreachable_from_leader(num_robots_, row_start_, sources);
}

}  // namespace cotrack
