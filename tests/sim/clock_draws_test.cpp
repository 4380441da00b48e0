// The robots' clocks drawn from the seed (sim/clock_draws.hpp): constants kept as given,
// draws inside their ranges with the uniform's mean, robot i's clock independent of N and
// of the other range, the phase from the first draw and the drift from the second.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/clock_draws.hpp"

namespace cotrack {
namespace {

TEST(ClockDraws, TheStreamSpellsClockInAscii) {
  // 'c' 'l' 'o' 'c' 'k' = 0x63 0x6C 0x6F 0x63 0x6B, as docs/scenario-format.md says.
  EXPECT_EQ(kClockDrawStream, (0x63ULL << 32) | (0x6CULL << 24) | (0x6FULL << 16) | (0x63ULL << 8) | 0x6BULL);
}

TEST(ClockDraws, ConstantRangesAreEveryRobotsValue) {
  const std::vector<RobotClock> c = draw_robot_clocks(3, {0.01, 0.01}, {-20.0, -20.0}, 0.0005, 7);
  ASSERT_EQ(c.size(), 3u);
  for (const RobotClock& r : c) {
    EXPECT_EQ(r.phase_s, 0.01);
    EXPECT_EQ(r.drift_ppm, -20.0);
    EXPECT_EQ(r.jitter_s, 0.0005);
  }
  EXPECT_TRUE(draw_robot_clocks(2, {}, {}, 0.0, 7)[1].ideal());
}

TEST(ClockDraws, DrawsLieInTheirRangesWithTheUniformsMean) {
  const int n = 10000;
  const std::vector<RobotClock> c = draw_robot_clocks(n, {0.0, 0.04}, {-50.0, 50.0}, 0.0, 3);
  double phase_sum = 0.0, drift_sum = 0.0;
  for (const RobotClock& r : c) {
    EXPECT_GE(r.phase_s, 0.0);
    EXPECT_LT(r.phase_s, 0.04);
    EXPECT_GE(r.drift_ppm, -50.0);
    EXPECT_LT(r.drift_ppm, 50.0);
    phase_sum += r.phase_s;
    drift_sum += r.drift_ppm;
  }
  // The mean of n uniforms on [a, b] is (a + b)/2 with standard error (b - a)/sqrt(12 n):
  // 1.15e-4 s and 0.289 ppm here; 5 standard errors is far beyond chance for this fixed seed.
  EXPECT_NEAR(phase_sum / n, 0.02, 5 * 0.04 / std::sqrt(12.0 * n));
  EXPECT_NEAR(drift_sum / n, 0.0, 5 * 100.0 / std::sqrt(12.0 * n));
}

TEST(ClockDraws, ARobotsClockDependsOnItsIdAndTheSeedNotOnN) {
  const std::vector<RobotClock> three = draw_robot_clocks(3, {0.0, 0.04}, {-50.0, 50.0}, 0.0, 7);
  const std::vector<RobotClock> five = draw_robot_clocks(5, {0.0, 0.04}, {-50.0, 50.0}, 0.0, 7);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(three[i].phase_s, five[i].phase_s) << "robot " << i + 1;
    EXPECT_EQ(three[i].drift_ppm, five[i].drift_ppm) << "robot " << i + 1;
  }
  EXPECT_NE(three[0].phase_s, three[1].phase_s);
  EXPECT_NE(draw_robot_clocks(1, {0.0, 0.04}, {}, 0.0, 8)[0].phase_s, three[0].phase_s);
}

TEST(ClockDraws, ThePhaseIsTheFirstDrawAndTheDriftTheSecondWhetherOrNotTheOtherIsUsed) {
  // On [0, 1] a drawn value is the uniform itself: the phase is u1, the drift u2.
  const std::vector<RobotClock> both = draw_robot_clocks(4, {0.0, 1.0}, {0.0, 1.0}, 0.0, 11);
  const std::vector<RobotClock> drift_only = draw_robot_clocks(4, {0.0, 0.0}, {0.0, 1.0}, 0.0, 11);
  const std::vector<RobotClock> phase_only = draw_robot_clocks(4, {0.0, 1.0}, {2.0, 2.0}, 0.0, 11);
  for (std::size_t i = 0; i < 4; ++i) {
    // The documented generator, written out: SplitMix64(derive_seed(derive_seed(seed, stream), i)).
    SplitMix64 rng(derive_seed(derive_seed(11, kClockDrawStream), i + 1));
    const double u1 = rng.uniform();
    const double u2 = rng.uniform();
    EXPECT_EQ(both[i].phase_s, u1);
    EXPECT_EQ(both[i].drift_ppm, u2);
    EXPECT_NE(u1, u2);
    EXPECT_EQ(drift_only[i].drift_ppm, both[i].drift_ppm);
    EXPECT_EQ(drift_only[i].phase_s, 0.0);
    EXPECT_EQ(phase_only[i].phase_s, both[i].phase_s);
    EXPECT_EQ(phase_only[i].drift_ppm, 2.0);
  }
}

}  // namespace
}  // namespace cotrack
