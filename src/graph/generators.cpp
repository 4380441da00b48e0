#include "cotrack/graph/generators.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "cotrack/random/splitmix.hpp"

namespace cotrack {

// ---- InAdjacency -------------------------------------------------------------------

std::vector<Edge> InAdjacency::edges() const {
  std::vector<Edge> out;
  out.reserve(num_edges());
  for (int i = 1; i <= num_robots; ++i)
    for (std::uint32_t e = row_start[i - 1]; e < row_start[i]; ++e)
      out.push_back({source[e], i, weight[e]});
  return out;
}

InAdjacency InAdjacency::from_digraph(const Digraph& g) {
  InAdjacency a;
  a.num_robots = g.num_robots();
  a.row_start.push_back(0);
  for (int i = 1; i <= g.num_robots(); ++i) {
    for (const InNeighbour& n : g.in_neighbours(i)) {
      a.source.push_back(n.j);
      a.weight.push_back(n.weight);
    }
    a.row_start.push_back(static_cast<std::uint32_t>(a.source.size()));
  }
  return a;
}

InAdjacency InAdjacency::from_edges(int num_robots, const std::vector<Edge>& edges) {
  return from_digraph(Digraph(num_robots, edges));  // validates and sorts
}

bool InAdjacency::has_spanning_tree_from_leader() const {
  return unreachable_from_leader(num_robots, row_start, source).empty();
}

// ---- families ----------------------------------------------------------------------

namespace {

void check_size(int n) {
  if (n < 1) throw std::invalid_argument("graph generators: need at least one robot");
}

/// Builds CSR from per-robot source lists produced by `sources_of(i, out)`.
template <class F>
InAdjacency build(int n, std::size_t reserve, F sources_of) {
  InAdjacency a;
  a.num_robots = n;
  a.row_start.reserve(static_cast<std::size_t>(n) + 1);
  a.source.reserve(reserve);
  a.weight.reserve(reserve);
  a.row_start.push_back(0);
  std::vector<std::int32_t> row;
  for (int i = 1; i <= n; ++i) {
    row.clear();
    sources_of(i, row);
    std::sort(row.begin(), row.end());
    for (std::int32_t j : row) a.source.push_back(j), a.weight.push_back(1.0);
    if (a.source.size() > std::numeric_limits<std::uint32_t>::max())
      throw std::length_error("graph generators: too many edges for 32-bit CSR offsets");
    a.row_start.push_back(static_cast<std::uint32_t>(a.source.size()));
  }
  return a;
}

}  // namespace

InAdjacency chain_graph(int n) {
  check_size(n);
  return build(n, static_cast<std::size_t>(n), [](int i, auto& row) { row.push_back(i - 1); });
}

InAdjacency cycle_graph(int n) {
  check_size(n);
  return build(n, static_cast<std::size_t>(n) + 1, [n](int i, auto& row) {
    row.push_back(i - 1);
    if (i == 1 && n > 1) row.push_back(n);  // N→1 closes the followers' cycle
  });
}

InAdjacency star_graph(int n) {
  check_size(n);
  return build(n, static_cast<std::size_t>(n), [](int, auto& row) { row.push_back(0); });
}

InAdjacency complete_graph(int n) {
  check_size(n);
  const auto nn = static_cast<std::size_t>(n);
  return build(n, nn * nn, [n](int i, auto& row) {
    if (i == 1) row.push_back(0);
    for (int j = 1; j <= n; ++j)
      if (j != i) row.push_back(j);
  });
}

InAdjacency random_graph(int n, int indegree, std::uint64_t seed) {
  check_size(n);
  if (indegree < 1) throw std::invalid_argument("random graph: in-degree must be at least 1");
  const int k = std::min(indegree, n);  // robot i can hear at most the N other nodes
  SplitMix64 rng(seed);
  return build(n, static_cast<std::size_t>(n) * static_cast<std::size_t>(k), [&](int i, auto& row) {
    // The tree edge: parent uniform among 0..i-1, so node 0 reaches every robot.
    row.push_back(static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(i))));
    while (static_cast<int>(row.size()) < k) {
      // Uniform over {0..N} \ {i}: draw from N values and skip i.
      auto j = static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(n)));
      if (j >= i) ++j;
      if (std::find(row.begin(), row.end(), j) == row.end()) row.push_back(j);
    }
  });
}

namespace {
/// A token of a graph file in a one-line message: at most 40 bytes, control bytes as '?'.
std::string shown_token(const std::string& t) {
  std::string out;
  for (std::size_t i = 0; i < t.size() && i < 40; ++i) out += static_cast<unsigned char>(t[i]) < 0x20 ? '?' : t[i];
  return t.size() > 40 ? out + "..." : out;
}
}  // namespace

InAdjacency parse_graph_text(std::string_view text, const std::string& path) {
  std::istringstream in{std::string(text)};
  std::vector<Edge> edges;
  EdgeChecker checker(std::nullopt);  // N is the largest node named, known only at the end
  std::string line;
  int lineno = 0, n = 0, n_line = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::vector<std::string> tok;
    for (std::string t; fields >> t && tok.size() < 4;) tok.push_back(t);
    if (tok.empty()) continue;
    const SourceLocation at{path, lineno, "--graph"};
    if (tok.size() < 2 || tok.size() > 3)
      throw InputError(at, tok.size() > 3 ? std::string("expected \"from to [weight]\", got more than 3 fields")
                                          : "expected \"from to [weight]\", got " + std::to_string(tok.size()) + " fields");
    auto integer = [&](const std::string& t) {
      int v = 0;
      const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || p != t.data() + t.size() || v < 0)
        throw InputError(at, "expected a node number >= 0, got \"" + shown_token(t) + "\"");
      return v;
    };
    Edge e{integer(tok[0]), integer(tok[1]), 1.0};
    if (tok.size() == 3) {
      double w = 0.0;
      const std::string& t = tok[2];
      const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), w);
      if (ec != std::errc() || p != t.data() + t.size())
        throw InputError(at, "expected a weight, got \"" + shown_token(t) + "\"");
      e.weight = w;
    }
    switch (checker.check(e)) {
      case EdgeFault::none: break;
      case EdgeFault::unknown_source:  // nodes were parsed as numbers >= 0, and N is not bounded yet
      case EdgeFault::unknown_target: throw InputError(at, "expected node numbers >= 0");
      case EdgeFault::into_leader: throw InputError(at, "the leader (node 0) receives from nobody");
      case EdgeFault::self_loop: throw InputError(at, "self-loop " + tok[0] + "->" + tok[1]);
      case EdgeFault::bad_weight: throw InputError(at, "weights must be positive and finite");
      case EdgeFault::duplicate: throw InputError(at, "duplicate edge");
    }
    if (std::max(e.from, e.to) > n) n = std::max(e.from, e.to), n_line = lineno;
    edges.push_back(e);
  }
  if (edges.empty()) throw InputError({path, 0, "--graph"}, "the graph file has no edges");
  // Every robot 1..N needs an in-edge to be reached from the leader, so N <= the edges; checked
  // before the N-sized arrays are made (a file naming node 2000000000 must not allocate for it).
  if (static_cast<std::size_t>(n) > edges.size())
    throw InputError({path, n_line, "--graph"},
                     "node " + std::to_string(n) + " makes " + std::to_string(n) + " robots, but the file has only " +
                         std::to_string(edges.size()) +
                         " edges: some robot has no in-edge, so there is no spanning tree from the leader (Assumption 3)");
  InAdjacency a = InAdjacency::from_edges(n, edges);
  if (!a.has_spanning_tree_from_leader())
    throw InputError({path, 0, "--graph"},
                     "the graph has no spanning tree from the leader (Assumption 3)");
  return a;
}

InAdjacency read_graph_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError({path, 0, "--graph"}, "cannot open the graph file");
  // A FIFO or a device could block or never end: only regular files are graph files.
  if (!std::filesystem::is_regular_file(status))
    throw InputError({path, 0, "--graph"}, "cannot read the graph file: it is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, "--graph"}, "cannot open the graph file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_graph_text(text.str(), path);
}

GraphFamily parse_graph_family(const std::string& text, const SourceLocation& where) {
  GraphFamily f;
  f.text = text;
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  const std::string arg = colon == std::string::npos ? "" : text.substr(colon + 1);
  const std::string expected =
      "expected chain, cycle, star, complete, random:K or file:PATH, got \"" + text + "\"";
  if (name == "chain" || name == "cycle" || name == "star" || name == "complete") {
    if (colon != std::string::npos) throw InputError(where, expected);
    f.kind = name == "chain" ? GraphKind::chain
             : name == "cycle" ? GraphKind::cycle
             : name == "star" ? GraphKind::star
                              : GraphKind::complete;
  } else if (name == "random") {
    f.kind = GraphKind::random;
    int k = 0;
    const auto [p, ec] = std::from_chars(arg.data(), arg.data() + arg.size(), k);
    if (arg.empty() || ec != std::errc() || p != arg.data() + arg.size() || k < 1)
      throw InputError(where, "random:K needs an in-degree K >= 1, got \"" + text + "\"");
    f.indegree = k;
  } else if (name == "file") {
    if (arg.empty()) throw InputError(where, "file:PATH needs a path");
    f.kind = GraphKind::file;
    f.path = arg;
  } else {
    throw InputError(where, expected);
  }
  return f;
}

InAdjacency make_graph(const GraphFamily& f, int n, std::uint64_t seed) {
  switch (f.kind) {
    case GraphKind::chain: return chain_graph(n);
    case GraphKind::cycle: return cycle_graph(n);
    case GraphKind::star: return star_graph(n);
    case GraphKind::complete: return complete_graph(n);
    case GraphKind::random: return random_graph(n, f.indegree, seed);
    case GraphKind::file: {
      InAdjacency a = read_graph_file(f.path);
      if (a.num_robots != n)
        throw InputError({f.path, 0, "--graph"},
                         "the graph file names " + std::to_string(a.num_robots) +
                             " robots, the scenario has " + std::to_string(n));
      return a;
    }
  }
  throw std::logic_error("make_graph: unknown family");
}

}  // namespace cotrack
