#pragma once
// The derivatives of one step, stage by stage, each only if the scene names its effect:
//
//   sort (Morton, keys once) -> tree (one octree, shared by every stage below)
//   -> density and h -> EOS (damaged tension) -> hydro forces -> strength -> fracture
//   -> self-gravity -> damping
//
// and the global time step from the criteria they leave behind. The recipe owns the step's
// tree: the SPH loops walk it with their own groups and supports, gravity refreshes its radii
// and takes its multipoles from it. Each stage is timed into its phase (diagnostics.tsv).
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/phase_timer.hpp"
#include "sph/eos/materials.hpp"
#include "sph/integrator/run_report.hpp"
#include "sph/integrator/time_step.hpp"
#include "sph/integrator/timeline.hpp"
#include "sph/parallel/communicator.hpp"
#include "sph/physics/gravity/self_gravity.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/physics/strength/solid_materials.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/boundary.hpp"
#include "sph/tree/neighbour_search.hpp"
#include "sph/tree/octree.hpp"

namespace sph::parallel {
class Domain;
}

namespace sph::integrator {

/// The periodic box of a scene (open without [box]).
tree::Boundary boundary_of(const scene::Scene& scene);

/// The step each particle has just taken: one for all (the global step), or each its own
/// [step_begin, step_end] on `timeline` (time bins).
struct StepLengths {
  double global = 0;
  const Timeline* timeline = nullptr;
};

class StepRecipe {
 public:
  /// Allocates the fields the scene's effects need on `p`, configures the materials and
  /// gravity. Throws InputError for materials or gravity the particles cannot run with.
  /// `share_of`: the ranks of which `p` is this rank's share (the flaws a start draws are
  /// then those of all the ranks' particles); one process when `p` is the whole state.
  StepRecipe(const scene::Scene& scene, Particles& p,
             const parallel::Communicator& share_of = parallel::Communicator{});

  /// Every rate at the current positions and velocities (acceleration, internal_energy_rate,
  /// potential, ...). Re-sorts `p` along the Morton curve. Throws NumericalError (naming the
  /// particle, `step` and `time`) when the density loop fails.
  /// `active_at` (individual time steps, time_bins.hpp): only the particles whose step ends
  /// at this integer time (Field::step_end) get new rates; the others keep theirs and are
  /// read by their neighbours as they are (predicted by the caller). The EOS is updated for
  /// all, so that an inactive particle's P and c follow its predicted rho and u.
  /// `lengths`: the step each particle has just taken, over which the staged values (S,
  /// continuity rho: core/fields.hpp) are advanced from their step's beginning with the
  /// half-step velocity; 0 (the default: the first call of a run) leaves them as they are.
  void derivatives(Particles& p, long step, double time, PhaseTimer& timer,
                   std::optional<std::int64_t> active_at = std::nullopt,
                   const StepLengths& lengths = {});
  /// Run over ranks (parallel/domain.hpp): derivatives() then decomposes the particles
  /// instead of sorting them, computes the rates of this rank's own particles with its halos
  /// as neighbours (the halos' densities and pressures refreshed between the density and
  /// force stages), and drops the halos at the end; the time step and the criteria's means
  /// are reduced over the ranks. nullptr (the default): one process.
  void set_domain(parallel::Domain* domain) { domain_ = domain; }
  /// The last derivatives()' active particles (one entry per particle, in the order it
  /// left them; empty: all were active).
  std::span<const std::uint8_t> active_mask() const { return active_; }
  /// Each active particle's own step (the other entries are left alone): the smallest of
  /// its CFL, acceleration and energy criteria, its gravity criterion and dt_max.
  void particle_time_steps(const Particles& p, std::span<double> out) const;
  /// The SPH support radii H = gamma_K h of `p`'s particles (the halos' and the time-step
  /// limiter's reach).
  std::vector<double> support_radii(const Particles& p) const;
  /// The step's neighbour search (valid after derivatives() with [hydro]).
  const tree::NeighbourSearch& search() const { return search_; }

  /// The global step and what set it (the smallest criterion; ties go to the first in
  /// StepLimit); `fallback` is the step when no criterion applies.
  std::pair<double, StepLimit> time_step(const Particles& p, double fallback) const;
  /// The particle that sets the particle criteria.
  std::size_t limiting_particle(const Particles& p) const;

  /// After any kick or prediction of `selected` particles (empty: all): the constraints of
  /// evolved values: [fracture]'s cap on D^(1/3) (which sets D), then [strength]'s yield
  /// limit on S and its half-step copy. `closing`:
  /// after a step's closing kick, whose S is its result (the plastic strain is counted then).
  void constrain(Particles& p, std::span<const std::uint8_t> selected = {},
                 bool closing = false) const;

  /// The evolved values whose rates the scene's stages set (for the leapfrog).
  std::vector<Field> evolved() const;
  const tree::Boundary& boundary() const { return boundary_; }
  const eos::Materials& materials() const { return materials_; }
  /// The initial conditions' fields that no stage of this scene keeps current, dropped at
  /// set-up so that snapshots never repeat them as this run's.
  const std::vector<Field>& dropped_fields() const { return dropped_; }
  /// What the start needs the particles' neighbours for (the continuity density's kernel
  /// sums where the initial conditions have no densities, then flaws drawn with those
  /// densities), once the domain is set over ranks. Collective; nothing to do when the
  /// initial conditions had all the start needs.
  void finish_start(Particles& p, const parallel::Communicator& share_of);
  /// Gravity's own split of its time and its interactions, over the run.
  const GravityTotals& gravity_totals() const { return gravity_totals_; }
  /// Bytes of what the recipe keeps between steps besides the particle fields: the step's
  /// tree, keys and neighbour groups, the previous accelerations, masks and criteria.
  std::size_t structure_bytes() const;
  /// The density stage's safeguards over the run, in particle-steps: Omega replaced by 1
  /// (standard and interface estimates) and the interface estimate's 1 - F floored.
  struct DensityFloors {
    long omega = 0, interface = 0;
  };
  const DensityFloors& density_floors() const { return density_floors_; }
  /// Gravity's time-step criterion, kept across a checkpoint.
  double gravity_time_step() const;
  void restore_gravity_time_step(double dt);

 private:
  void drop_stale_fields(Particles& p);
  void sort_and_build_tree(Particles& p, bool keep_previous_acceleration, PhaseTimer& timer);
  void density(Particles& p, long step, double time, bool defer_interface = false);
  void interface_sweeps_over_ranks(Particles& p);
  /// The Domain's refreshes, for the stages whose passes read their halos' results.
  physics::HaloSync halo_sync(Particles& p) const;
  void distributed_density(Particles& p, long step, double time, PhaseTimer& timer);
  void build_tree(const Particles& p, PhaseTimer& timer);
  void forces(Particles& p);
  void gravity(Particles& p, bool relative);
  void strength(Particles& p);
  void configure_strength(const Particles& p);
  void fracture(Particles& p);
  void start_fracture(Particles& p, const parallel::Communicator& share_of);
  physics::HydroConfig summed_start() const;
  bool continuity() const;
  void start_continuity(Particles& p, bool has_density, const parallel::Communicator& share_of);
  void select_active(const Particles& p, std::optional<std::int64_t> active_at);
  void set_step_lengths(const Particles& p, const StepLengths& lengths);
  TimeStepCriteria criteria(const Particles& p) const;

  const scene::Scene& scene_;
  parallel::Domain* domain_ = nullptr;
  tree::Boundary boundary_;
  tree::Octree tree_;
  std::vector<std::uint64_t> keys_;
  tree::NeighbourSearch search_;
  eos::Materials materials_;
  std::optional<physics::SelfGravity> self_gravity_;
  physics::DensityStats density_stats_;
  std::vector<double> prev_x_, prev_y_, prev_z_;  // last step's acceleration (relative criterion)
  GravityTotals gravity_totals_;
  DensityFloors density_floors_;
  std::vector<Field> dropped_;
  std::vector<std::uint8_t> active_;       // empty: all active
  bool continuity_start_pending_ = false;  // kernel sums (then flaws) for finish_start
  const physics::HydroConfig* density_config_ = nullptr;  // the density stage's, if not [hydro]'s
  std::optional<std::int64_t> active_at_;  // the step's active time (time bins), or none
  StepLengths lengths_;                    // the step's lengths (for a density restart)
  physics::SolidMaterials solids_;         // [strength]: the solids among the run's materials
  std::vector<double> stress_dt_;          // [strength]: each particle's stress-change criterion
  std::vector<double> damage_dt_;          // [fracture]: each particle's damage-growth criterion
  std::vector<double> step_length_;        // staged values: each particle's step (empty: none)
};

}  // namespace sph::integrator
