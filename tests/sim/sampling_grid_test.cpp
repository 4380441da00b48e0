// The sampling grid: K intervals of [0, t_final], t_k as k·T0.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cotrack/sim/leader_track.hpp"
#include "cotrack/sim/sampling_grid.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack {
namespace {

TEST(SamplingGrid, CountsTheSmallestKWhoseProductReachesTFinal) {
  EXPECT_EQ(count_intervals(0.04, 100.0), 2500u);  // 2500 · 0.04 is 100 exactly
  EXPECT_EQ(count_intervals(0.04, 0.1), 3u);       // the last interval [0.08, 0.1] is short
  EXPECT_EQ(count_intervals(0.1, 0.3), 3u);        // 3 · 0.1 rounds above 0.3: no 4th interval
  EXPECT_EQ(count_intervals(5.0, 1.0), 1u);        // a period longer than the run
  for (double T0 : {0.01, 0.04, 0.1, 0.3, 0.7}) {
    for (double tf : {0.3, 1.0, 2.5, 100.0}) {
      const std::size_t K = count_intervals(T0, tf);
      EXPECT_GE(sample_time(K, T0), tf) << T0 << " " << tf;
      if (K > 1) {
        EXPECT_LT(sample_time(K - 1, T0), tf) << T0 << " " << tf;
      }
    }
  }
}

TEST(SamplingGrid, InstantsAreProductsNotSums) {
  double sum = 0.0;
  for (int k = 0; k < 2500; ++k) sum += 0.04;
  EXPECT_EQ(sample_time(2500, 0.04), 100.0);
  EXPECT_NE(sum, 100.0);  // why the grid never accumulates
}

TEST(SamplingGrid, TheLeaderTrackUsesIt) {
  const LeaderStepper stepper(testing::paper_scenario(Law::sampled).leader, 0.04, 0.1, 5);
  EXPECT_EQ(stepper.num_intervals(), count_intervals(0.04, 0.1));
  EXPECT_EQ(stepper.time(2), sample_time(2, 0.04));
  EXPECT_EQ(stepper.time(3), 0.1);  // t_K = t_final
}

TEST(SamplingGrid, RefusesPeriodsAndHorizonsThatAreNotPositiveAndFinite) {
  EXPECT_THROW(count_intervals(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(count_intervals(0.1, -1.0), std::invalid_argument);
  EXPECT_THROW(count_intervals(HUGE_VAL, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace cotrack
