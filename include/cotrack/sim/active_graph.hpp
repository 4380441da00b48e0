#pragma once
// The graph in effect at each time of a run (graph.schedule of sim/imperfections.hpp).
//
// The run's horizon [0, t_final] is cut into segments on each of which the graph is fixed:
//
// - modes: mode m holds from its `from` until the next mode's; with `repeat` P the sequence
//   starts over at every multiple of P;
// - link failures: every edge of the scenario's graph alternates up and down, starting up,
//   with exponential durations of means mean_up and mean_down (a two-state continuous-time
//   Markov chain), drawn per edge from the seed: duration n of edge j → i is
//   −mean · ln(1 − u), u = channel_uniform(seed, link, edge, 0, n).
//
// The union of the modes has a spanning tree from the leader (the loader checks it); single
// segments need not, and segments_without_spanning_tree() reports them.

#include <cstdint>
#include <utility>
#include <vector>

#include "cotrack/graph/digraph.hpp"
#include "cotrack/sim/imperfections.hpp"

namespace cotrack {

class ActiveGraph {
 public:
  /// A static graph (no schedule): one segment.
  ActiveGraph(const Digraph& base, const GraphSchedule& schedule, std::uint64_t seed, double t_final_s);

  bool is_static() const noexcept { return segments_.size() == 1; }
  /// The segment in effect at t (the last one starting at or before t).
  std::size_t segment_at(double t) const noexcept;
  const Digraph& graph(std::size_t segment) const noexcept { return segments_[segment].graph; }
  double segment_start(std::size_t segment) const noexcept { return segments_[segment].from_s; }
  std::size_t num_segments() const noexcept { return segments_.size(); }
  /// [from, to) of every segment without a spanning tree from the leader, and their total.
  const std::vector<std::pair<double, double>>& without_spanning_tree() const noexcept { return no_tree_; }
  double time_without_spanning_tree() const noexcept;

 private:
  struct Segment {
    double from_s;
    Digraph graph;
  };
  std::vector<Segment> segments_;
  std::vector<std::pair<double, double>> no_tree_;
};

}  // namespace cotrack
