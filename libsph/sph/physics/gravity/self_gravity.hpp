#pragma once
// The self-gravity stage of a step: the scene's [self_gravity] (the solver's configuration,
// gravity/gravity.hpp) with its softening resolved against [hydro]'s kernel, the acceleration added
// to the particles', the potential, and the gravity time-step criterion dt = sqrt(2 eta eps / |a|)
// (GADGET-2 eq. 34, SWIFT).
#include <optional>
#include <string>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/gravity/gravity.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/octree.hpp"

namespace sph::physics {

class SelfGravity {
 public:
  /// Throws InputError (naming `scene_path`) when kernel softening lacks smoothing lengths.
  SelfGravity(const scene::GravityConfig& config, const std::optional<scene::HydroConfig>& hydro,
              int dimension, const Particles& p, const std::string& scene_path);

  /// Adds gravity to acceleration and sets potential. `previous_acc` (optional) feeds the
  /// relative opening criterion; `tree` (optional) is the step's octree over the positions.
  /// `active` (empty: all): only these particles are sinks (individual time steps); the
  /// others keep their acceleration and potential.
  gravity::GravityResult apply(Particles& p, ConstVec3Span previous_acc, tree::Octree* tree,
                               std::span<const std::uint8_t> active = {});

  /// The same over MPI ranks (parallel/distributed_gravity.hpp): `p` holds this rank's
  /// particles (`owned`) and halos in the global order, `keys` beside them; only the owned
  /// ones (of those, the ones `active` marks; empty: all) get gravity, the serial run's bits.
  /// `per_particle`: the criterion per particle (time bins, in the owned particles' order),
  /// else the global one (a minimum over the ranks). Collective.
  gravity::GravityResult apply_over_ranks(Particles& p, ConstVec3Span previous_acc,
                                          std::span<const std::uint64_t> keys,
                                          std::span<const std::uint8_t> owned,
                                          std::span<const std::uint8_t> active, bool per_particle,
                                          const parallel::Communicator& comm);

  /// The gravity criterion of the last apply() (infinity before the first).
  double time_step() const { return time_step_; }
  /// The same criterion per particle (individual time steps), set for the last apply()'s
  /// active particles, in the particles' order of that call.
  std::span<const double> particle_time_steps() const { return particle_steps_; }
  /// A checkpoint's value, so that a resumed run takes the same first step.
  void restore_time_step(double dt) { time_step_ = dt; }
  const gravity::GravityConfig& solver() const { return solver_; }
  /// Whether the solver's opening uses the previous accelerations (the tree's relative
  /// criterion or the fmm's accuracy criterion).
  bool relative_criterion() const { return solver_.relative_alpha > 0 || solver_.accuracy > 0; }

 private:
  gravity::GradHTerms grad_h_of(const Particles& p) const;

  gravity::GravityConfig solver_;
  double time_step_factor_;
  bool grad_h_terms_;  // kernel softening with h following the density (3D hydro, free h)
  kernels::KernelType kernel_;
  int dimension_;
  double time_step_;
  std::vector<double> ax_, ay_, az_;  // scratch: this step's gravity alone
  std::vector<double> particle_steps_;
};

}  // namespace sph::physics
