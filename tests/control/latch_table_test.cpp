// The latch table and the delivery queue: the one receive rule, the one staleness rule, the
// one arrival test and the one tie rule, each with a case that would fail under another rule.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "cotrack/control/delivery_queue.hpp"
#include "cotrack/control/latch_table.hpp"

namespace cotrack {
namespace {

constexpr std::uint64_t kAll = ~std::uint64_t{0};

TEST(LatchTable, AMessageReplacesTheHeldOneUnlessItIsOlder) {
  LatchTable t(2, LatchTable::Columns::message);
  EXPECT_FALSE(t.heard(0));
  EXPECT_TRUE(t.receive(0, 5, 0.20, {5, 0, 0}, {0.5, 5.0}));
  EXPECT_FALSE(t.receive(0, 4, 0.16, {4, 0, 0}, {0.4, 4.0}));  // reordered: the newer one stays
  EXPECT_EQ(t.k(0), 5);
  EXPECT_EQ(t.broadcast(0).x_tilde, 5.0);
  EXPECT_EQ(t.pose(0).x, 5.0);
  EXPECT_EQ(t.sent_at_s(0), 0.20);
  EXPECT_TRUE(t.receive(0, 5, 0.20, {6, 0, 0}, {0.5, 6.0}));  // the same sample again: it replaces
  EXPECT_EQ(t.pose(0).x, 6.0);
  EXPECT_FALSE(t.heard(1));  // the other edge is untouched
  // A first message is kept whatever its index.
  EXPECT_TRUE(t.receive(1, -3, 0.0, {}, {}));
  EXPECT_TRUE(t.heard(1));
}

TEST(LatchTable, TheBranchFreeReceiveKeepsOrDropsByTheMask) {
  LatchTable t(1);
  t.receive_current(0, 0, {1.0, 2.0}, 0);  // lost: still not heard
  EXPECT_FALSE(t.heard(0));
  t.receive_current(0, 1, {1.0, 2.0}, kAll);
  EXPECT_EQ(t.k(0), 1);
  t.receive_current(0, 2, {3.0, 4.0}, 0);  // lost: the message of sample 1 is kept
  EXPECT_EQ(t.k(0), 1);
  EXPECT_EQ(t.broadcast(0).theta, 1.0);
  EXPECT_EQ(t.broadcast(0).x_tilde, 2.0);
  t.receive_current(0, 3, {-0.0, 5.0}, kAll);  // every bit of the new one, the sign of zero too
  EXPECT_EQ(t.k(0), 3);
  EXPECT_TRUE(std::signbit(t.broadcast(0).theta));
}

TEST(LatchTable, AtAnInstantTheNewestMessageThatHasArrivedIsHeld) {
  // Messages of samples 0..3 sent at m·0.1 s with delays 0.35, 0.05, 0.30, 0.20: at t = 0.3
  // messages 1 (arrived at 0.15) and 0 (0.35, not yet) — the newest arrived is 1; at t = 0.5,
  // 3 (0.5) has arrived exactly and 2 (0.5) too: 3, the newest.
  const std::vector<double> arrival{0.35, 0.15, 0.50, 0.50};
  const std::vector<RobotBroadcast> sent{{0, 0}, {1, 1}, {2, 2}, {3, 3}};
  LatchTable t(1);
  auto at = [&](std::int64_t k, double t_s) {
    t.receive_newest_arrived(
        0, k, 0, t_s, [&](std::int64_t m) { return arrival[static_cast<std::size_t>(m)]; },
        [&](std::int64_t m) -> const RobotBroadcast& { return sent[static_cast<std::size_t>(m)]; });
  };
  at(0, 0.0);
  EXPECT_FALSE(t.heard(0));
  at(2, 0.2);
  EXPECT_EQ(t.k(0), 1);
  at(3, 0.3);
  EXPECT_EQ(t.k(0), 1);  // 0 arrives later, 2 and 3 not yet
  at(3, 0.4);
  EXPECT_EQ(t.k(0), 1);  // message 0 has arrived now, but is older than the one held
  at(3, 0.5 - 0.5 * kArrivalTolerance_s);
  EXPECT_EQ(t.k(0), 3);
  EXPECT_EQ(t.broadcast(0).theta, 3.0);
}

TEST(LatchTable, AStaleEdgeIsLeftOutUntilItSpeaksAgainEachChangeReportedOnce) {
  LatchTable t(2, LatchTable::Columns::message);
  const double stale_after = 0.1;
  EXPECT_FALSE(t.latch(0, 0.0, stale_after).in_sums);  // never heard
  t.receive(0, 0, 0.0, {}, {});
  EdgeLatch l = t.latch(0, 0.1, stale_after);  // exactly stale_after old: still fresh
  EXPECT_TRUE(l.in_sums);
  EXPECT_EQ(l.age_s, 0.1);
  EXPECT_EQ(l.change, EdgeLatch::Change::none);
  l = t.latch(0, 0.12, stale_after);
  EXPECT_FALSE(l.in_sums);
  EXPECT_EQ(l.change, EdgeLatch::Change::became_stale);
  EXPECT_TRUE(t.stale(0));
  EXPECT_EQ(t.latch(0, 0.16, stale_after).change, EdgeLatch::Change::none);  // reported once
  t.receive(0, 4, 0.16, {}, {});
  l = t.latch(0, 0.2, stale_after);
  EXPECT_TRUE(l.in_sums);
  EXPECT_EQ(l.change, EdgeLatch::Change::recovered);
  EXPECT_NEAR(l.age_s, 0.04, 1e-16);
  EXPECT_TRUE(fresh(0.1, 0.1));
  EXPECT_FALSE(fresh(std::nextafter(0.1, 1.0), 0.1));
}

TEST(LatchTable, CarryMovesAnEdgeWithItsState) {
  LatchTable a(2, LatchTable::Columns::message);
  a.receive(1, 7, 0.28, {1, 2, 3}, {3.0, 4.0});
  a.latch(1, 1.0, 0.1);  // stale
  LatchTable b(1, LatchTable::Columns::message);
  b.carry(0, a, 1);
  EXPECT_EQ(b.k(0), 7);
  EXPECT_EQ(b.pose(0).y, 2.0);
  EXPECT_EQ(b.sent_at_s(0), 0.28);
  EXPECT_TRUE(b.stale(0));
  EXPECT_EQ(b.broadcast(0).x_tilde, 4.0);
}

TEST(LatchTable, TheFleetsColumnsHold24BytesAnEdge) {
  EXPECT_EQ(LatchTable(1000).memory_bytes(), 24000u);
}

TEST(DeliveryQueue, AMessageArrivesByAnInstantWithinOneNanosecond) {
  EXPECT_TRUE(arrived_by(1.0, 1.0));
  EXPECT_TRUE(arrived_by(1.0 + 0.9e-9, 1.0));
  EXPECT_FALSE(arrived_by(1.0 + 1.1e-9, 1.0));
  // 3 · 0.1 is 0.30000000000000004: a delay of 3 samples of 0.1 s counts as arrived at t = 0.3.
  EXPECT_TRUE(arrived_by(0.1 * 3, 0.3));
}

TEST(DeliveryQueue, EqualArrivalsAreHandedOverInTheOrderSent) {
  DeliveryQueue<int> q;
  // Many equal keys: a heap alone would hand them over in no particular order.
  for (int i = 0; i < 40; ++i) q.push(i % 2 == 0 ? 0.5 : 0.25, i);
  q.push(0.75, 100);
  EXPECT_EQ(q.next_arrival_s(), 0.25);
  std::vector<int> got;
  q.deliver_until(0.5, [&](int p) { got.push_back(p); });
  ASSERT_EQ(got.size(), 40u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], 2 * i + 1);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(got[static_cast<std::size_t>(20 + i)], 2 * i);
  EXPECT_EQ(q.size(), 1u);
  q.deliver_until(0.75 - 0.5e-9, [&](int p) { got.push_back(p); });
  EXPECT_EQ(got.back(), 100);
  EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace cotrack
