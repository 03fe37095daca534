#pragma once
// Power-of-two time-step bins on an integer timeline, for individual time steps (issue 20;
// SWIFT's timeline.h is the model, the numbers are ours). The interval between two full
// synchronisations [t_begin, t_end] (outputs, checkpoints and the end fall on them) is
// max_ticks = 2^max_bin integer ticks; a particle in bin b steps 2^b ticks and starts its
// steps only at multiples of 2^b, so every bin's steps stay aligned with every larger bin's and
// all end together at t_end. Which particles are active at a time is then an exact integer
// question, the same on every thread and every rank.
#include <cstdint>

namespace sph::integrator {

using IntegerTime = std::int64_t;
using TimeBin = std::int8_t;

/// 2^52 ticks per interval: every integer time is exact as a double, so time(ti) rounds once.
inline constexpr int max_bin = 52;
inline constexpr IntegerTime max_ticks = IntegerTime{1} << max_bin;

class Timeline {
 public:
  /// Throws std::invalid_argument unless t_begin < t_end (both finite).
  Timeline(double t_begin, double t_end);

  double t_begin() const { return t_begin_; }
  double t_end() const { return t_end_; }
  /// Seconds per tick, (t_end - t_begin) / 2^max_bin.
  double time_base() const { return time_base_; }
  /// The physical time of integer time ti in [0, max_ticks]; t_end exactly at max_ticks.
  double time(IntegerTime ti) const;
  /// The step of bin b in seconds, 2^b ticks.
  double step(TimeBin b) const;
  /// The largest bin whose step does not exceed dt: max_bin for dt at or above the whole
  /// interval, -1 for dt below one tick (or not a number): the step has collapsed.
  TimeBin bin_for(double dt) const;

  /// 2^b.
  static IntegerTime ticks(TimeBin b) { return IntegerTime{1} << b; }
  /// Whether a particle of bin b ends a step (and may start the next) at ti.
  static bool active(TimeBin b, IntegerTime ti) { return ti % ticks(b) == 0; }
  /// The largest bin that ends a step at ti: every bin up to it is active there (the
  /// trailing zero bits of ti; max_bin at 0 and at max_ticks).
  static TimeBin max_active_bin(IntegerTime ti);
  /// The bin a particle ending a step at ti takes next: the bin it wants, but no larger than
  /// max_active_bin(ti), since a longer step may start only where it is aligned. A smaller bin
  /// is always allowed (a shock reaching a particle shortens its step at once).
  static TimeBin next_bin(TimeBin wanted, IntegerTime ti);
  /// The time-step limiter (Saitoh & Makino 2009): no particle's step more than 4 times its
  /// neighbours' smallest, i.e. its bin at most smallest_neighbour_bin + 2.
  static TimeBin limited_bin(TimeBin wanted, TimeBin smallest_neighbour_bin);

 private:
  double t_begin_, t_end_, time_base_;
};

}  // namespace sph::integrator
