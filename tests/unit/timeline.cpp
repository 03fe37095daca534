// The integer timeline of individual time steps (integrator/timeline.hpp) against hand values
// (exact: integer arithmetic and powers of two), and its invariant on random bin histories:
// every particle's steps start aligned to their own length, so all end together at t_end.
#include "sph/integrator/timeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace sph::integrator {
namespace {

TEST(Timeline, TimesAndStepsArePowerOfTwoFractionsOfTheInterval) {
  const Timeline tl(100.0, 164.0);  // 64 s: step(b) = 64 * 2^(b - 52) s exactly
  EXPECT_EQ(tl.time_base(), std::ldexp(64.0, -52));
  EXPECT_EQ(tl.step(static_cast<TimeBin>(max_bin)), 64.0);
  EXPECT_EQ(tl.step(static_cast<TimeBin>(max_bin - 6)), 1.0);
  EXPECT_EQ(tl.time(0), 100.0);
  EXPECT_EQ(tl.time(max_ticks), 164.0);
  EXPECT_EQ(tl.time(max_ticks / 2), 132.0);
  EXPECT_EQ(tl.time(3 * (max_ticks / 64)), 103.0);
  EXPECT_THROW(Timeline(1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Timeline(0.0, NAN), std::invalid_argument);
}

TEST(Timeline, BinIsTheLargestStepNotAboveTheCriterion) {
  const Timeline tl(0.0, 64.0);
  EXPECT_EQ(tl.bin_for(1.0), max_bin - 6);                       // exactly 1 s
  EXPECT_EQ(tl.bin_for(std::nextafter(1.0, 0.0)), max_bin - 7);  // just below: 0.5 s
  EXPECT_EQ(tl.bin_for(1.999), max_bin - 6);
  EXPECT_EQ(tl.bin_for(64.0), max_bin);
  EXPECT_EQ(tl.bin_for(1e9), max_bin);
  EXPECT_EQ(tl.bin_for(tl.time_base()), 0);
  EXPECT_EQ(tl.bin_for(0.5 * tl.time_base()), -1);  // collapsed
  EXPECT_EQ(tl.bin_for(NAN), -1);
  // Every bin's own step maps back to it, and the step is never above the criterion.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> e(-45.9, 6.5);  // a tick is 2^-46 s
  for (int k = 0; k < 2000; ++k) {
    const double dt = std::exp2(e(rng));
    const TimeBin b = tl.bin_for(dt);
    ASSERT_GE(b, 0);
    ASSERT_LE(tl.step(b), dt);
    if (b < max_bin) {
      ASSERT_GT(tl.step(static_cast<TimeBin>(b + 1)), dt);
    }
  }
}

TEST(Timeline, ActiveBinsAndTheRulesForChangingBin) {
  EXPECT_EQ(Timeline::max_active_bin(0), max_bin);
  EXPECT_EQ(Timeline::max_active_bin(max_ticks), max_bin);
  EXPECT_EQ(Timeline::max_active_bin(12), 2);  // 0b1100
  EXPECT_EQ(Timeline::max_active_bin(1), 0);
  EXPECT_TRUE(Timeline::active(2, 12));
  EXPECT_FALSE(Timeline::active(3, 12));
  // At ti = 8 a particle may grow only to bin 3; shrinking is always allowed.
  EXPECT_EQ(Timeline::next_bin(5, 8), 3);
  EXPECT_EQ(Timeline::next_bin(2, 8), 2);
  EXPECT_EQ(Timeline::next_bin(7, 0), 7);
  // Saitoh & Makino: at most 4x the smallest neighbour's step.
  EXPECT_EQ(Timeline::limited_bin(10, 5), 7);
  EXPECT_EQ(Timeline::limited_bin(6, 5), 6);
}

// Random wanted bins (small bins, so that the history is short): each particle, whenever it
// ends a step, takes next_bin of a random wish; its steps must never straddle the end, every
// step must start at a multiple of its own length, and all particles must end at max_ticks.
TEST(Timeline, RandomHistoriesStayAlignedAndEndTogether) {
  constexpr int top = 10;  // bins 0..10 within the first 2^10 ticks' worth of interval
  const IntegerTime end = IntegerTime{1} << top;
  std::mt19937_64 rng(5);
  std::vector<TimeBin> bin(200, 0);
  std::vector<IntegerTime> start(bin.size(), 0);
  for (auto& b : bin) b = static_cast<TimeBin>(rng() % (top + 1));
  IntegerTime ti = 0;
  std::size_t steps = 0;
  while (ti < end) {
    IntegerTime next = end;
    for (std::size_t i = 0; i < bin.size(); ++i) {
      if (start[i] + Timeline::ticks(bin[i]) == ti || (ti == 0 && start[i] == 0 && steps == 0)) {
        ASSERT_TRUE(Timeline::active(bin[i], ti)) << i;
        // Within the sub-interval [0, end) the largest aligned bin is capped at `top`.
        const TimeBin room = std::min<TimeBin>(Timeline::max_active_bin(ti), top);
        bin[i] = std::min(Timeline::next_bin(static_cast<TimeBin>(rng() % (top + 1)), ti), room);
        start[i] = ti;
        ASSERT_EQ(start[i] % Timeline::ticks(bin[i]), 0) << i;
        ASSERT_LE(start[i] + Timeline::ticks(bin[i]), end) << i;
      }
      next = std::min(next, start[i] + Timeline::ticks(bin[i]));
    }
    ti = next;
    ++steps;
  }
  for (std::size_t i = 0; i < bin.size(); ++i) EXPECT_EQ(start[i] + Timeline::ticks(bin[i]), end);
  EXPECT_GT(steps, 20u);
}

}  // namespace
}  // namespace sph::integrator
