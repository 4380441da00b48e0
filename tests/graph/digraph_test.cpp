// The graph layer: H of (CL-00) and the check of Assumption 3.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "cotrack/graph/digraph.hpp"

namespace cotrack {
namespace {

Digraph paper_graph() {
  return Digraph(4, {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 1, 1.0}, {1, 3, 1.0}});
}

TEST(Digraph, HOfThePaperGraphByHand) {
  Eigen::MatrixXd expected(4, 4);
  // Robot 1 hears 0 and 4; 2 hears 1; 3 hears 1 and 2; 4 hears 3.
  expected << 2, 0, 0, -1,
             -1, 1, 0, 0,
             -1, -1, 2, 0,
              0, 0, -1, 1;
  EXPECT_EQ(paper_graph().H(), expected);
}

TEST(Digraph, RowSumsOfHAreThePinningGains) {
  const Digraph g(3, {{0, 2, 0.5}, {2, 1, 2.0}, {1, 3, 1.5}, {3, 2, 1.0}});
  const Eigen::VectorXd sums = g.H().rowwise().sum();
  for (int i = 1; i <= 3; ++i) EXPECT_DOUBLE_EQ(sums(i - 1), g.pinning_gain(i));
  EXPECT_DOUBLE_EQ(g.pinning_gain(2), 0.5);
}

TEST(Digraph, InNeighboursAreOrderedAndWeighted) {
  const Digraph g = paper_graph();
  const auto n1 = g.in_neighbours(1);
  ASSERT_EQ(n1.size(), 2u);
  EXPECT_EQ(n1[0].j, 0);
  EXPECT_EQ(n1[1].j, 4);
  const auto n3 = g.in_neighbours(3);
  ASSERT_EQ(n3.size(), 2u);
  EXPECT_EQ(n3[0].j, 1);
  EXPECT_EQ(n3[1].j, 2);
}

TEST(Digraph, SpanningTreeCheckNamesEveryUnreachableRobot) {
  EXPECT_TRUE(paper_graph().has_spanning_tree_from_leader());
  // 3 and 4 form a cycle nobody reaches; 2 hears 1 hears 0.
  const Digraph g(4, {{0, 1, 1.0}, {1, 2, 1.0}, {3, 4, 1.0}, {4, 3, 1.0}});
  EXPECT_EQ(g.unreachable_from_leader(), (std::vector<int>{3, 4}));
  // An edge *from* a robot *to* the leader's side does not help: direction matters.
  const Digraph h(2, {{0, 1, 1.0}, {2, 1, 1.0}});
  EXPECT_EQ(h.unreachable_from_leader(), (std::vector<int>{2}));
}

TEST(EdgeChecker, NamesTheFirstRuleAnEdgeBreaks) {
  EdgeChecker c(3);
  EXPECT_EQ(c.check({-1, 1, 1.0}), EdgeFault::unknown_source);
  EXPECT_EQ(c.check({4, 1, 1.0}), EdgeFault::unknown_source);
  EXPECT_EQ(c.check({1, 0, 1.0}), EdgeFault::into_leader);
  EXPECT_EQ(c.check({0, 4, 1.0}), EdgeFault::unknown_target);
  EXPECT_EQ(c.check({2, 2, 1.0}), EdgeFault::self_loop);
  EXPECT_EQ(c.check({2, 2, -1.0}), EdgeFault::self_loop);  // the nodes are looked at first
  EXPECT_EQ(c.check({0, 1, 0.0}), EdgeFault::bad_weight);
  EXPECT_EQ(c.check({0, 1, HUGE_VAL}), EdgeFault::bad_weight);
  EXPECT_EQ(c.check({0, 1, std::nan("")}), EdgeFault::bad_weight);
  // Faulty edges are not accepted; the first good ones are, in order.
  EXPECT_EQ(c.check({0, 1, 1.0}), EdgeFault::none);
  EXPECT_EQ(c.check({1, 2, 2.0}), EdgeFault::none);
  EXPECT_EQ(c.check({2, 1, 1.0}), EdgeFault::none);  // the reverse edge is another edge
  EXPECT_EQ(c.check({1, 2, 5.0}), EdgeFault::duplicate);
  EXPECT_EQ(c.first_index({1, 2, 5.0}), 1u);
  // Without a count every node >= 0 is known; the other rules stay.
  EdgeChecker open(std::nullopt);
  EXPECT_EQ(open.check({0, 1000, 1.0}), EdgeFault::none);
  EXPECT_EQ(open.check({-1, 1, 1.0}), EdgeFault::unknown_source);
  EXPECT_EQ(open.check({5, 0, 1.0}), EdgeFault::into_leader);
  // The Digraph constructor applies the same rules.
  EXPECT_THROW(Digraph(2, {{0, 1, 1.0}, {0, 1, 1.0}}), std::invalid_argument);
  EXPECT_THROW(Digraph(2, {{0, 3, 1.0}}), std::invalid_argument);
}

TEST(Digraph, TheCsrSearchIsTheOneBothGraphFormsUse) {
  // The lists of g above, as CSR: 1 hears 0, 2 hears 1, 3 hears 4, 4 hears 3.
  const std::vector<std::uint32_t> row_start{0, 1, 2, 3, 4};
  const std::vector<std::int32_t> source{0, 1, 4, 3};
  EXPECT_EQ(unreachable_from_leader(4, row_start, source), (std::vector<int>{3, 4}));
  EXPECT_TRUE(unreachable_from_leader(0, {}, {}).empty());
  const std::vector<std::uint32_t> short_rows{0, 1};
  EXPECT_THROW(unreachable_from_leader(4, short_rows, source), std::invalid_argument);
}

TEST(Digraph, EigenvaluesOfHHavePositiveRealPartsUnderAssumption3) {
  const Eigen::VectorXcd lambda = paper_graph().H().eigenvalues();
  for (Eigen::Index k = 0; k < lambda.size(); ++k) EXPECT_GT(lambda[k].real(), 0.0);
}

TEST(Digraph, RejectsStructuralErrors) {
  EXPECT_THROW(Digraph(2, {{0, 1, 1.0}, {1, 1, 1.0}}), std::invalid_argument);
  EXPECT_THROW(Digraph(2, {{0, 1, 1.0}, {0, 1, 2.0}}), std::invalid_argument);
  EXPECT_THROW(Digraph(2, {{0, 3, 1.0}}), std::invalid_argument);
  EXPECT_THROW(Digraph(2, {{0, 1, 0.0}}), std::invalid_argument);
  EXPECT_THROW(Digraph(2, {{1, 0, 1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace cotrack
