// New steps of individual time steps (integrator/time_bins.hpp) on hand-made neighbourhoods,
// against values worked out by hand from the rules: the largest aligned bin of the criterion,
// the limiter (at most the neighbours' smallest bin + 2, Saitoh & Makino 2009), and waking
// (an inactive neighbour 4 times longer than an active particle's new step, or longer than
// its own CFL step with the pair's signal velocity, ends its step with the waker's next one
// and restarts now: Durier & Dalla Vecchia 2012).
#include "sph/integrator/time_bins.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace sph::integrator {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// Ten particles on the x axis, 1 m apart, h = 1 m, support H = 1.5 h: each sees the next one
// on either side. At rest, sound speed 1 m/s. Timeline [0, 1] s: bin b steps 2^(b-52) s.
struct Line {
  Particles p{10};
  tree::NeighbourSearch search;
  TimeBins bins;
  std::vector<std::uint8_t> active = std::vector<std::uint8_t>(10, 0);
  std::vector<double> wanted = std::vector<double>(10, inf);
  std::vector<double> opening, correction;
  std::vector<std::uint8_t> woken;

  Line() {
    for (Field f : {Field::position, Field::velocity, Field::smoothing_length, Field::sound_speed})
      p.require(f);
    auto x = p.vec(Field::position);
    for (std::size_t i = 0; i < 10; ++i) {
      x.x[i] = static_cast<double>(i);
      p.real(Field::smoothing_length)[i] = 1.0;
      p.real(Field::sound_speed)[i] = 1.0;
    }
    bins.start_interval(p, 0.0, 1.0);
  }
  // Particle i's current step [begin, end] in ticks.
  void step(std::size_t i, IntegerTime begin, IntegerTime end) {
    p.integer(Field::step_begin)[i] = begin;
    p.integer(Field::step_end)[i] = end;
  }
  TimeBins::NewSteps begin_steps(double courant = 0) {
    search.build(std::as_const(p).vec(Field::position), p.real(Field::smoothing_length), 1.5);
    TimeBins::Limiter limiter;
    limiter.search = &search;
    limiter.courant = courant;
    return bins.begin_steps(p, active, wanted, limiter, opening, correction, woken);
  }
  IntegerTime end(std::size_t i) const { return p.integer(Field::step_end)[i]; }
  IntegerTime begin(std::size_t i) const { return p.integer(Field::step_begin)[i]; }
};

IntegerTime ticks(int b) {
  return Timeline::ticks(static_cast<TimeBin>(b));
}
double seconds(int b) {
  return std::ldexp(1.0, b - max_bin);
}

TEST(TimeBins, ShortStepWakesItsNeighboursAtItsNextEnd) {
  Line l;
  for (std::size_t i = 0; i < 10; ++i) l.step(i, 0, max_ticks);  // all on the whole interval
  // At t = 0.5 s particle 5 ends a step and wants 1.5 * 2^-12 s: bin 40 (2^-12 s).
  l.bins.advance(max_ticks / 2);
  l.step(5, 0, max_ticks / 2);
  l.active[5] = 1;
  l.wanted[5] = 1.5 * seconds(40);
  const TimeBins::NewSteps s = l.begin_steps();
  EXPECT_EQ(l.begin(5), max_ticks / 2);
  EXPECT_EQ(l.end(5), max_ticks / 2 + ticks(40));
  EXPECT_EQ(l.opening[5], 0.5 * seconds(40));
  // Its neighbours 4 and 6 (bin 52 > 40 + 2) end with it and restart now; the correction
  // makes their half-step values q_b + r (t - t_b) + r dt_new/2: (0.5 + 2^-13) - 0.5.
  EXPECT_EQ(s.woken, 2u);
  for (std::size_t i : {4u, 6u}) {
    EXPECT_EQ(l.woken[i], 1);
    EXPECT_EQ(l.begin(i), max_ticks / 2);
    EXPECT_EQ(l.end(i), max_ticks / 2 + ticks(40));
    EXPECT_DOUBLE_EQ(l.correction[i], 0.5 + 0.5 * seconds(40) - 0.5);
  }
  // Particles beyond the support are left alone (they follow when 4 and 6 step).
  for (std::size_t i : {0u, 1u, 2u, 3u, 7u, 8u, 9u}) {
    EXPECT_EQ(l.woken[i], 0);
    EXPECT_EQ(l.end(i), max_ticks);
  }
}

TEST(TimeBins, LongStepIsLimitedToFourTimesItsNeighbours) {
  Line l;
  for (std::size_t i = 0; i < 10; ++i) l.step(i, 0, max_ticks);
  l.step(4, 0, ticks(45));  // neighbour of 5 on steps of bin 45
  // At t = 0 (the interval's start: every bin is aligned) particle 5 wants the whole interval.
  l.step(5, 0, 0);
  l.active[5] = 1;
  l.wanted[5] = inf;
  l.begin_steps();
  EXPECT_EQ(l.end(5), ticks(47));  // bin 45 + 2
  EXPECT_EQ(l.woken[4], 0);        // bin 45 is not above 47 + 2
}

TEST(TimeBins, GrowingStepWaitsForAlignment) {
  Line l;
  for (std::size_t i = 0; i < 10; ++i) l.step(i, 0, max_ticks);
  // Particle 5 ends a step of bin 40 at 3 * 2^40 ticks; it wants bin 50, but 3 * 2^40 is a
  // multiple of 2^40 only: it keeps bin 40.
  l.bins.advance(3 * ticks(40));
  l.step(5, 2 * ticks(40), 3 * ticks(40));
  l.active[5] = 1;
  l.wanted[5] = seconds(50);
  l.begin_steps();
  EXPECT_EQ(l.end(5), 4 * ticks(40));
}

TEST(TimeBins, SignalVelocityOfAnApproachingPairWakesTheNeighbour) {
  Line l;
  for (std::size_t i = 0; i < 10; ++i) l.step(i, 0, ticks(42));
  // Particle 5 keeps bin 40 (no limiter walk needed by the bins alone: 42 <= 40 + 2), but it
  // moves at 1e9 m/s towards 6: 6's CFL step with the pair's signal velocity,
  // courant h / (c + c + 3 |v_r|) = 1 / (2 + 3e9) s, is far below its bin. The walk is done
  // because 5's bin changes (from 42 to 40).
  l.bins.advance(0);
  l.step(5, 0, 0);
  l.active[5] = 1;
  l.wanted[5] = 1.5 * seconds(40);
  l.p.vec(Field::velocity).x[5] = 1e9;
  const TimeBins::NewSteps s = l.begin_steps(1.0);
  EXPECT_EQ(l.end(5), ticks(40));
  EXPECT_EQ(s.woken, 1u);
  EXPECT_EQ(l.woken[6], 1);  // approached
  EXPECT_EQ(l.end(6), ticks(40));
  EXPECT_EQ(l.woken[4], 0);  // receding: signal velocity 2 m/s, CFL step 0.5 s
  // Without the signal-velocity criterion 6 keeps its step.
  Line m;
  for (std::size_t i = 0; i < 10; ++i) m.step(i, 0, ticks(42));
  m.step(5, 0, 0);
  m.active[5] = 1;
  m.wanted[5] = 1.5 * seconds(40);
  m.p.vec(Field::velocity).x[5] = 1e9;
  EXPECT_EQ(m.begin_steps(0.0).woken, 0u);
}

TEST(TimeBins, CollapsedStepIsNamed) {
  Line l;
  l.step(3, 0, 0);
  l.active[3] = 1;
  l.wanted[3] = 0.5 * l.bins.timeline().time_base();
  EXPECT_EQ(l.begin_steps().collapsed, 3u);
}

TEST(TimeBins, HistogramCountsStepsByBin) {
  Line l;
  for (std::size_t i = 0; i < 10; ++i) l.step(i, 0, i < 3 ? ticks(40) : ticks(41) + ticks(40));
  const auto h = l.bins.histogram(l.p);
  EXPECT_EQ(h[40], 3);
  EXPECT_EQ(h[41], 7);  // 3 * 2^40 ticks: floor(log2) = 41
}

}  // namespace
}  // namespace sph::integrator
