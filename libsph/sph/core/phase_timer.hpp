#pragma once
// Wall time by phase, so that every run can say what its accuracy cost (PRODUCT.md, "What
// every run tells the user"). Phases are a fixed enum: no strings in the step loop.
#include <array>
#include <chrono>
#include <string_view>

namespace sph {

enum class Phase : int { sort, tree, density, eos, forces, gravity, integrate, io, count_ };
inline constexpr std::size_t phase_count = static_cast<std::size_t>(Phase::count_);
inline constexpr std::array<std::string_view, phase_count> phase_names{
    "sort", "tree", "density", "eos", "forces", "gravity", "integrate", "io"};

class PhaseTimer {
 public:
  using clock = std::chrono::steady_clock;
  /// Times the enclosing scope into `phase`.
  class Scope {
   public:
    Scope(PhaseTimer& t, Phase p) : t_(t), p_(p), start_(clock::now()) {}
    ~Scope() {
      t_.add(p_, std::chrono::duration<double>(clock::now() - start_).count());
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseTimer& t_;
    Phase p_;
    clock::time_point start_;
  };
  Scope time(Phase p) { return Scope(*this, p); }
  void add(Phase p, double seconds) {
    step_[static_cast<std::size_t>(p)] += seconds;
    total_[static_cast<std::size_t>(p)] += seconds;
  }
  /// Seconds in each phase since the last new_step().
  const std::array<double, phase_count>& step() const { return step_; }
  /// Seconds in each phase over the run.
  const std::array<double, phase_count>& total() const { return total_; }
  void new_step() { step_.fill(0.0); }

 private:
  std::array<double, phase_count> step_{}, total_{};
};

}  // namespace sph
