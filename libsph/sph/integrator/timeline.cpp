#include "sph/integrator/timeline.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sph::integrator {

Timeline::Timeline(double t_begin, double t_end) : t_begin_(t_begin), t_end_(t_end) {
  if (!std::isfinite(t_begin) || !std::isfinite(t_end) || !(t_begin < t_end))
    throw std::invalid_argument("timeline: need t_begin < t_end, got " + std::to_string(t_begin) +
                                " and " + std::to_string(t_end));
  time_base_ = std::ldexp(t_end - t_begin, -max_bin);
}

double Timeline::time(IntegerTime ti) const {
  if (ti >= max_ticks) return t_end_;
  // ti < 2^53 is exact as a double and the scaling by 2^-52 is exact: one product, one sum.
  return t_begin_ + (t_end_ - t_begin_) * std::ldexp(static_cast<double>(ti), -max_bin);
}

double Timeline::step(TimeBin b) const {
  return std::ldexp(t_end_ - t_begin_, b - max_bin);
}

TimeBin Timeline::bin_for(double dt) const {
  if (!(dt >= time_base_)) return -1;
  if (dt >= t_end_ - t_begin_) return static_cast<TimeBin>(max_bin);
  // The largest b with step(b) <= dt: from the exponent of dt / interval, then corrected for
  // rounding at exact powers of two.
  int b = max_bin + static_cast<int>(std::floor(std::log2(dt / (t_end_ - t_begin_))));
  b = std::clamp(b, 0, max_bin);
  while (b < max_bin && step(static_cast<TimeBin>(b + 1)) <= dt) ++b;
  while (b > 0 && step(static_cast<TimeBin>(b)) > dt) --b;
  return static_cast<TimeBin>(b);
}

TimeBin Timeline::max_active_bin(IntegerTime ti) {
  if (ti <= 0 || ti >= max_ticks) return static_cast<TimeBin>(max_bin);
  return static_cast<TimeBin>(std::min(max_bin, std::countr_zero(static_cast<std::uint64_t>(ti))));
}

TimeBin Timeline::next_bin(TimeBin wanted, IntegerTime ti) {
  return std::min(wanted, max_active_bin(ti));
}

TimeBin Timeline::limited_bin(TimeBin wanted, TimeBin smallest_neighbour_bin) {
  return static_cast<TimeBin>(std::min<int>(wanted, smallest_neighbour_bin + 2));
}

}  // namespace sph::integrator
