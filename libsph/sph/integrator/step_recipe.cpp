#include "sph/integrator/step_recipe.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

#include "sph/core/error.hpp"
#include "sph/core/sfc.hpp"
#include "sph/integrator/diagnostics.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/parallel/agreement.hpp"
#include "sph/parallel/domain.hpp"
#include "sph/physics/damping/damping.hpp"
#include "sph/physics/fracture/fracture.hpp"
#include "sph/physics/fracture/seeding.hpp"
#include "sph/physics/hydro/equation_of_state.hpp"
#include "sph/physics/hydro/forces.hpp"
#include "sph/physics/strength/strength.hpp"

namespace sph::integrator {
namespace {

// The fields every scene needs; each effect declares its own beside its configuration
// (physics/<effect>/config.hpp), allocated once at set-up (an effect left out allocates
// nothing), half-step copies of the values it evolves included (core/fields.cpp).
constexpr std::array base_fields{Field::position, Field::velocity, Field::mass, Field::acceleration,
                                 Field::velocity_half};

template <std::size_t N>
void require(Particles& p, const std::array<Field, N>& fields) {
  for (Field f : fields) p.require(f);
}

// The smallest entry (infinity for none): an exact reduction, the same on any thread count.
double smallest(const std::vector<double>& steps) {
  double dt = std::numeric_limits<double>::infinity();
#pragma omp parallel for reduction(min : dt) schedule(static)
  for (std::size_t i = 0; i < steps.size(); ++i) dt = std::min(dt, steps[i]);
  return dt;
}

eos::Materials configure_materials(const scene::Scene& scene, const Particles& p) {
  eos::Materials materials = eos::Materials::with_builtins();
  for (const auto& [id, keys] : scene.materials)
    materials.configure(id, keys, scene.path + " [materials." + std::to_string(id) + "]",
                        scene.directory);
  materials.require(p.integer(Field::material_id), "initial conditions");
  return materials;
}

}  // namespace

tree::Boundary boundary_of(const scene::Scene& s) {
  tree::Boundary b;
  if (!s.box) return b;
  for (int c = 0; c < 3; ++c) {
    const double L = s.box->periodic[static_cast<std::size_t>(c)];
    b.periodic[c] = L > 0;
    b.length[c] = L;
    b.lo[c] = 0;
  }
  return b;
}

StepRecipe::StepRecipe(const scene::Scene& scene, Particles& p,
                       const parallel::Communicator& share_of)
    : scene_(scene), boundary_(boundary_of(scene)), search_(boundary_) {
  require(p, base_fields);
  if (!p.has(Field::particle_id)) {
    p.require(Field::particle_id);
    auto id = p.integer(Field::particle_id);
    for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<std::int64_t>(i + 1);
  }
  if (scene_.hydro) {
    const bool has_density = p.has(Field::density);
    require(p, physics::hydro_fields);
    materials_ = configure_materials(scene_, p);
    if (continuity()) start_continuity(p, has_density, share_of);
  }
  if (scene_.strength) {
    require(p, physics::strength_fields);
    configure_strength(p);
  }
  // Flaws drawn at the start take the densities the continuity start sums (finish_start).
  if (scene_.fracture && !continuity_start_pending_) start_fracture(p, share_of);
  if (scene_.self_gravity) {
    require(p, physics::gravity_fields);
    self_gravity_.emplace(*scene_.self_gravity, scene_.hydro, scene_.run.dimension, p, scene_.path);
  }
  search_.share_tree(&tree_);
  drop_stale_fields(p);
}

// A derived or diagnostic field that the initial conditions carry but no stage of this scene
// updates (an IC's Densities in an N-body scene, its Temperatures anywhere) would be written
// again in every snapshot as if it were this run's: dropped (issue 25, item 11). Kept: the
// smoothing length (the input of kernel softening without [hydro]) and the peak pressure
// (the run loop decides on it, [run] track_peak_pressure).
void StepRecipe::drop_stale_fields(Particles& p) {
  std::vector<Field> kept(base_fields.begin(), base_fields.end());
  if (scene_.hydro)
    kept.insert(kept.end(), physics::hydro_fields.begin(), physics::hydro_fields.end());
  if (scene_.self_gravity)
    kept.insert(kept.end(), physics::gravity_fields.begin(), physics::gravity_fields.end());
  if (scene_.strength)
    kept.insert(kept.end(), physics::strength_fields.begin(), physics::strength_fields.end());
  if (scene_.fracture)
    kept.insert(kept.end(), physics::fracture_fields.begin(), physics::fracture_fields.end());
  if (continuity()) kept.insert(kept.end(), {Field::density_rate, Field::density_half});
  kept.push_back(Field::smoothing_length);
  kept.push_back(Field::peak_pressure);
  for (Field f : p.fields()) {
    const FieldRole role = info(f).role;
    if (role != FieldRole::derived && role != FieldRole::diagnostic) continue;
    if (std::find(kept.begin(), kept.end(), f) != kept.end()) continue;
    p.release(f);
    dropped_.push_back(f);
  }
}

std::vector<Field> StepRecipe::evolved() const {
  std::vector<Field> e{Field::position, Field::velocity};
  if (scene_.hydro)
    for (Field f : physics::hydro_evolved) e.push_back(f);
  if (continuity()) e.push_back(Field::density);
  if (scene_.strength)
    for (Field f : physics::strength_evolved) e.push_back(f);
  if (scene_.fracture)
    for (Field f : physics::fracture_evolved) e.push_back(f);
  return e;
}

// ---- the recipe ------------------------------------------------------------------------

void StepRecipe::derivatives(Particles& p, long step, double time, PhaseTimer& timer,
                             std::optional<std::int64_t> active_at, const StepLengths& lengths) {
  const bool relative = self_gravity_ && self_gravity_->relative_criterion() && step > 0;
  sort_and_build_tree(p, relative, timer);
  select_active(p, active_at);
  set_step_lengths(p, lengths);
  if (scene_.hydro) {
    if (domain_) {
      distributed_density(p, step, time, timer);
    } else {
      auto t = timer.time(Phase::density);
      density(p, step, time);
    }
    {
      auto t = timer.time(Phase::eos);
      physics::update_equation_of_state(p, materials_, scene_.run.track_peak_pressure);
      if (scene_.fracture) physics::damage_pressure(p);
    }
    if (domain_ && domain_->has_halos()) {
      // The force loop reads its neighbours' new h, rho, P, c, Omega, div v, curl v: the
      // owners' values, so that each pair term is the serial run's.
      auto t = timer.time(Phase::density);
      std::vector<Field> changing;
      for (Field f : p.fields())
        if (info(f).role != FieldRole::constant && info(f).kind != FieldKind::pool)
          changing.push_back(f);
      domain_->refresh_halos(p, changing);
    }
    {
      auto t = timer.time(Phase::forces);
      forces(p);
      if (scene_.strength) strength(p);
      if (scene_.fracture) fracture(p);
    }
  } else {
    auto a = p.vec(Field::acceleration);
    for (int c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < p.size(); ++i)
        if (active_.empty() || active_[i]) a[c][i] = 0.0;
  }
  if (self_gravity_) {
    auto t = timer.time(Phase::gravity);
    gravity(p, relative);
  }
  if (scene_.damping) {
    auto t = timer.time(Phase::integrate);
    physics::apply_damping(p, *scene_.damping, active_,
                           domain_ ? domain_->owned() : std::span<const std::uint8_t>{},
                           domain_ ? domain_->comm() : parallel::Communicator{});
  }
  if (domain_) {
    // The per-particle criteria follow the owned particles, as the fields do.
    const auto owned = domain_->owned();
    for (std::vector<double>* dt : {&stress_dt_, &damage_dt_}) {
      if (dt->size() != owned.size()) continue;
      std::size_t k = 0;
      for (std::size_t i = 0; i < owned.size(); ++i)
        if (owned[i]) (*dt)[k++] = (*dt)[i];
      dt->resize(k);
    }
    domain_->drop_halos(p);
    active_.clear();
  }
}

// After the sort: the mask follows the particles' new order.
void StepRecipe::select_active(const Particles& p, std::optional<std::int64_t> active_at) {
  active_.clear();
  active_at_ = active_at;
  const bool halos = domain_ && domain_->has_halos();
  if (!active_at && !halos) return;
  // Over ranks: this rank's own particles (halos are its neighbours' sources only); with time
  // bins, of those the ones whose step ends now.
  if (halos) {
    const auto owned = domain_->owned();
    active_.assign(owned.begin(), owned.end());
  } else {
    active_.assign(p.size(), 1);
  }
  if (!active_at) return;
  const auto end = p.integer(Field::step_end);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.size(); ++i)
    active_[i] = active_[i] && end[i] == *active_at ? 1 : 0;
}

// After the sort. Only scenes with staged values (continuity rho, S) need them.
void StepRecipe::set_step_lengths(const Particles& p, const StepLengths& lengths) {
  lengths_ = lengths;
  step_length_.clear();
  if (!continuity() && !scene_.strength) return;
  if (lengths.timeline == nullptr && lengths.global == 0) return;
  step_length_.resize(p.size(), lengths.global);
  if (lengths.timeline == nullptr) return;
  const auto b = p.integer(Field::step_begin);
  const auto e = p.integer(Field::step_end);
  const Timeline& tl = *lengths.timeline;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.size(); ++i) step_length_[i] = tl.time(e[i]) - tl.time(b[i]);
}

// ---- the stages ------------------------------------------------------------------------

void StepRecipe::sort_and_build_tree(Particles& p, bool keep_previous_acceleration,
                                     PhaseTimer& timer) {
  // The relative opening criterion needs last step's total acceleration: it is still in the
  // acceleration field here; keep a copy that follows the sort (over ranks, taken after the
  // migration, which carries the field with its particles).
  auto keep_acceleration = [&] {
    const auto a = std::as_const(p).vec(Field::acceleration);
    prev_x_.assign(a.x.begin(), a.x.end());
    prev_y_.assign(a.y.begin(), a.y.end());
    prev_z_.assign(a.z.begin(), a.z.end());
  };
  if (keep_previous_acceleration && !domain_) keep_acceleration();
  const bool tree_gravity =  // the tree and the fmm walk the step's tree
      self_gravity_ && self_gravity_->solver().mode != gravity::GravityMode::direct;
  if (domain_) {
    // The decomposition sorts by (key, ID) on the global box and brings the halos for the
    // density loop's supports (reach covers its search margin).
    auto t = timer.time(Phase::sort);
    domain_->decompose(p);
    domain_->exchange_halos(p, support_radii(p));
    if (keep_previous_acceleration) keep_acceleration();
  } else if (!scene_.hydro && !tree_gravity) {
    return;
  } else {
    auto t = timer.time(Phase::sort);
    const auto order = sort_by_morton(p, &keys_);
    if (keep_previous_acceleration)
      for (auto* v : {&prev_x_, &prev_y_, &prev_z_}) {
        std::vector<double> sorted(order.size());
        for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = (*v)[order[i]];
        v->swap(sorted);
      }
  }
  build_tree(p, timer);
}

std::vector<double> StepRecipe::support_radii(const Particles& p) const {
  // Without [hydro] no pair loop reads neighbours: gravity fetches what its walks open.
  if (!scene_.hydro) return std::vector<double>(p.size(), 0.0);
  const double gamma = kernels::kernel_gamma(scene_.hydro->kernel, scene_.run.dimension);
  const auto h = p.real(Field::smoothing_length);
  std::vector<double> support(h.size());
  for (std::size_t i = 0; i < support.size(); ++i) support[i] = gamma * h[i];
  return support;
}

void StepRecipe::build_tree(const Particles& p, PhaseTimer& timer) {
  auto t = timer.time(Phase::tree);
  if (domain_) keys_ = domain_->keys();
  // Radii are each stage's own (supports of the SPH loops, softening reach of gravity).
  tree_.build(std::as_const(p).vec(Field::position), keys_, {}, 1.0, search_.leaf_size());
}

// The density stage over ranks. Every rank sums its own particles with its halos as
// neighbours; the halos hold every particle within reach (1.1) of the supports they were
// found for, which covers the loop's search and every pair of the force loop while no support
// grows past it. One that does (h grew by more than 10% in a step) sends every rank back to
// the step's starting h with halos found for the grown supports, so that the sums are the
// serial run's whatever happened. A failure on one rank is every rank's, with its message.
void StepRecipe::distributed_density(Particles& p, long step, double time, PhaseTimer& timer) {
  const parallel::Communicator& comm = domain_->comm();
  const double gamma = kernels::kernel_gamma(scene_.hydro->kernel, scene_.run.dimension);
  // The owned particles' h and rho at the step's start: a restart begins from them (the
  // interface estimate's sweeps start from the density on entry).
  std::vector<double> start_h, start_rho;
  {
    const auto h = std::as_const(p).real(Field::smoothing_length);
    const auto rho = std::as_const(p).real(Field::density);
    const auto owned = domain_->owned();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (owned[i]) start_h.push_back(h[i]), start_rho.push_back(rho[i]);
  }
  for (int attempt = 0;; ++attempt) {
    {
      auto t = timer.time(Phase::density);
      parallel::agreed(comm, [&] { density(p, step, time, /*defer_interface=*/true); });
    }
    // Supports grown past the halos' reach, and the supports to find new halos for.
    const auto h = std::as_const(p).real(Field::smoothing_length);
    const auto owned = domain_->owned();
    const auto found = domain_->halo_support();
    std::vector<double> support(start_h.size());
    bool grown = false;
    for (std::size_t i = 0, k = 0; i < p.size(); ++i) {
      if (!owned[i]) continue;
      support[k] = std::max(found[k], gamma * h[i]);
      grown = grown || gamma * h[i] > domain_->reach() * found[k];
      ++k;
    }
    if (!comm.any(grown)) {
      auto t = timer.time(Phase::density);
      interface_sweeps_over_ranks(p);
      return;
    }
    if (attempt == 4)
      throw NumericalError("smoothing lengths kept growing past the halos' reach at step " +
                           std::to_string(step) + ", t = " + std::to_string(time) + " s");
    auto t = timer.time(Phase::sort);
    domain_->drop_halos(p);
    std::copy(start_h.begin(), start_h.end(), p.real(Field::smoothing_length).begin());
    std::copy(start_rho.begin(), start_rho.end(), p.real(Field::density).begin());
    domain_->exchange_halos(p, support);
    build_tree(p, timer);
    select_active(p, active_at_);
    set_step_lengths(p, lengths_);
  }
}

void StepRecipe::density(Particles& p, long step, double time, bool defer_interface) {
  try {
    density_stats_ =
        physics::compute_density(p, search_, density_config_ ? *density_config_ : *scene_.hydro,
                                 scene_.run.dimension, active_, step_length_, defer_interface);
    density_floors_.omega +=
        static_cast<long>(density_stats_.omega_floored + density_stats_.interface_omega_floored);
    density_floors_.interface += static_cast<long>(density_stats_.interface_floored);
  } catch (const NumericalError& e) {
    std::ostringstream m;
    m << e.what() << " at step " << step << ", t = " << time << " s";
    throw NumericalError(m.str());
  }
}

physics::HaloSync StepRecipe::halo_sync(Particles& p) const {
  return physics::HaloSync{
      [this](std::span<double> v, std::size_t width) { domain_->refresh_values(v, width); },
      [this, &p](std::span<const Field> fields) { domain_->refresh_halos(p, fields); },
      [this](double x) { return domain_->comm().max(x); }};
}

// The interface estimate's sweeps over ranks, once the halos cover every support: each
// sweep's densities reach the halos before the next (physics/hydro/density.hpp).
void StepRecipe::interface_sweeps_over_ranks(Particles& p) {
  if (scene_.hydro->density_estimate != physics::DensityEstimate::interface) return;
  const physics::HaloSync sync = halo_sync(p);
  physics::DensityStats& s = density_stats_;
  physics::interface_sweeps_over_ranks(p, *scene_.hydro, scene_.run.dimension, sync, s);
  density_floors_.omega += static_cast<long>(s.interface_omega_floored);
  density_floors_.interface += static_cast<long>(s.interface_floored);
}

void StepRecipe::forces(Particles& p) {
  physics::ForceConfig fc;
  fc.hydro = &*scene_.hydro;
  fc.viscosity = scene_.artificial_viscosity ? &*scene_.artificial_viscosity : nullptr;
  fc.conductivity = scene_.artificial_conductivity ? &*scene_.artificial_conductivity : nullptr;
  fc.dimension = scene_.run.dimension;
  fc.active = active_;
  physics::compute_hydro_forces(p, search_, fc);
}

void StepRecipe::gravity(Particles& p, bool relative) {
  const ConstVec3Span prev = relative ? ConstVec3Span{prev_x_, prev_y_, prev_z_} : ConstVec3Span{};
  const gravity::GravityResult r =
      domain_ ? self_gravity_->apply_over_ranks(p, prev, domain_->keys(), domain_->owned(), active_,
                                                active_at_.has_value(), domain_->comm())
              : self_gravity_->apply(p, prev, &tree_, active_);
  gravity_totals_.seconds_tree += r.seconds_tree;
  gravity_totals_.seconds_grad_h += r.seconds_grad_h;
  gravity_totals_.seconds_walk += r.seconds_walk;
  gravity_totals_.particle_interactions += static_cast<double>(r.particle_interactions);
  gravity_totals_.multipole_interactions += static_cast<double>(r.multipole_interactions);
  ++gravity_totals_.calls;
  gravity_totals_.nodes_held =
      std::max(gravity_totals_.nodes_held, static_cast<double>(r.nodes_held));
  gravity_totals_.particles_held =
      std::max(gravity_totals_.particles_held, static_cast<double>(r.particles_held));
}

std::size_t StepRecipe::structure_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return tree_.bytes() + search_.bytes() + bytes(keys_) + bytes(prev_x_) + bytes(prev_y_) +
         bytes(prev_z_) + bytes(active_) + bytes(stress_dt_) + bytes(damage_dt_) +
         bytes(step_length_);
}

bool StepRecipe::continuity() const {
  return scene_.hydro && scene_.hydro->density_estimate == physics::DensityEstimate::continuity;
}

// The continuity equation starts from the IC's densities; where the IC has none (or a
// non-positive one), from the kernel sums at the IC's positions, which wait for finish_start:
// the density stage's own path on the sorted particles (over ranks, with the halos of the
// decomposition), so that they are the same bits for every rank count. Every rank must agree
// that its share is usable.
void StepRecipe::start_continuity(Particles& p, bool has_density,
                                  const parallel::Communicator& share_of) {
  p.require(Field::density_rate);
  p.require(Field::density_half);
  const auto rho = std::as_const(p).real(Field::density);
  const bool usable =
      has_density && std::all_of(rho.begin(), rho.end(), [](double r) { return r > 0; });
  if (!share_of.any(!usable)) return;
  continuity_start_pending_ = true;
}

physics::HydroConfig StepRecipe::summed_start() const {
  physics::HydroConfig summed = *scene_.hydro;
  summed.density_estimate = physics::DensityEstimate::standard;
  return summed;
}

void StepRecipe::finish_start(Particles& p, const parallel::Communicator& share_of) {
  if (!continuity_start_pending_) return;
  // The standard estimate's kernel sums, as the first step's sort and tree give them (over
  // ranks: the decomposition, its halos and the density stage's restarts when h outgrows
  // them); the start's floors are not the run's.
  PhaseTimer unused;
  const DensityFloors floors = density_floors_;
  const physics::HydroConfig summed = summed_start();
  density_config_ = &summed;
  sort_and_build_tree(p, /*keep_previous_acceleration=*/false, unused);
  select_active(p, std::nullopt);
  set_step_lengths(p, StepLengths{});
  if (domain_) {
    distributed_density(p, 0, 0.0, unused);
    domain_->drop_halos(p);
    active_.clear();
  } else {
    density(p, 0, 0.0);
  }
  density_config_ = nullptr;
  density_floors_ = floors;
  continuity_start_pending_ = false;
  if (scene_.fracture) start_fracture(p, share_of);  // deferred by the constructor
}

// The solids among the run's materials (those with a shear modulus); Tillotson solids that
// hold tension lose the P >= 0 floor (the floor stays for fluids). A tabulated solid has no
// tension: said at the start.
void StepRecipe::configure_strength(const Particles& p) {
  const auto ids_field = p.integer(Field::material_id);
  std::vector<std::int64_t> ids(ids_field.begin(), ids_field.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  solids_ = physics::SolidMaterials(materials_, ids, *scene_.strength, scene_.path + " [strength]");
  if (!solids_.solid_ids().empty() && !continuity())
    std::fprintf(stderr,
                 "sphrun: warning: [strength] with summed densities: at a free surface the "
                 "kernel sum falls short of the density, which in a solid is tension; "
                 "[hydro] density_estimate = \"continuity\" is the solid-body codes' choice\n");
  for (const std::int64_t id : solids_.solid_ids()) {
    eos::Material m = materials_.material(id);
    if (!solids_.holds_tension(id)) continue;
    if (m.kind == eos::EosKind::tillotson) {
      m.tillotson.P_min = -std::numeric_limits<double>::infinity();
      materials_.add(m);
    } else {
      std::fprintf(stderr,
                   "sphrun: warning: material %lld (%s) is a solid but its %s equation of state "
                   "holds no tension: [strength] gives it shear strength only\n",
                   static_cast<long long>(id), m.name.c_str(),
                   m.kind == eos::EosKind::table ? "tabulated" : "ideal-gas");
    }
  }
}

void StepRecipe::strength(Particles& p) {
  stress_dt_.resize(p.size(), std::numeric_limits<double>::infinity());
  const std::optional<physics::HaloSync> sync =
      domain_ ? std::optional<physics::HaloSync>(halo_sync(p)) : std::nullopt;
  physics::compute_strength(p, search_, *scene_.strength, solids_, *scene_.hydro,
                            scene_.run.dimension, active_, stress_dt_, step_length_,
                            /*staged_work=*/!scene_.run.time_bins, sync ? &*sync : nullptr);
}

void StepRecipe::fracture(Particles& p) {
  damage_dt_.resize(p.size(), std::numeric_limits<double>::infinity());
  physics::compute_fracture(p, solids_, *scene_.strength, *scene_.fracture,
                            kernels::kernel_gamma(scene_.hydro->kernel, scene_.run.dimension),
                            active_, damage_dt_);
}

// Flaws from the initial conditions, else drawn now (seeding.hpp); the damage from the
// initial conditions' D^(1/3), else from their D, else 0.
void StepRecipe::start_fracture(Particles& p, const parallel::Communicator& share_of) {
  const bool had_flaws = p.has(Field::activation_thresholds);
  const bool had_cuberoot = p.has(Field::damage_cuberoot);
  const bool had_damage = p.has(Field::damage);
  const bool had_active = p.has(Field::active_flaw_count);
  require(p, physics::fracture_fields);
  if (!had_flaws) {
    const std::size_t drawn = physics::fracture::seed_flaws_by_material(
        p, materials_, scene_.fracture->seed, scene_.path + " [fracture]", share_of);
    const auto particles = share_of.sum(static_cast<std::int64_t>(p.size()));
    if (parallel::Communicator::world().root())  // said once, also by a run over ranks
      std::fprintf(stderr,
                   "sphrun: the initial conditions have no flaws: drew %zu for %lld particles "
                   "([fracture] seed = %lld)\n",
                   drawn, static_cast<long long>(particles),
                   static_cast<long long>(scene_.fracture->seed));
  }
  auto d = p.real(Field::damage_cuberoot);
  const auto D = std::as_const(p).real(Field::damage);
  auto n_act = p.integer(Field::active_flaw_count);
  const auto count = std::as_const(p).integer(Field::flaw_count);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!had_cuberoot) d[i] = had_damage ? std::cbrt(std::clamp(D[i], 0.0, 1.0)) : 0.0;
    // A damaged IC without its activated-flaw count: as many active as its damage needs.
    if (!had_active)
      n_act[i] =
          static_cast<std::int64_t>(std::ceil(d[i] * d[i] * d[i] * static_cast<double>(count[i])));
  }
  physics::limit_damage(p, Field::damage_cuberoot);
}

void StepRecipe::constrain(Particles& p, std::span<const std::uint8_t> selected,
                           bool closing) const {
  if (scene_.fracture) {
    physics::limit_damage(p, Field::damage_cuberoot, selected);
    physics::limit_damage(p, Field::damage_cuberoot_half, selected);
  }
  if (!scene_.strength) return;
  physics::limit_stress(p, Field::deviatoric_stress, *scene_.strength, solids_, selected, closing);
  physics::limit_stress(p, Field::deviatoric_stress_half, *scene_.strength, solids_, selected);
}

// ---- the time step ---------------------------------------------------------------------

TimeStepCriteria StepRecipe::criteria(const Particles& p) const {
  TimeStepCriteria crit;
  if (!scene_.hydro) return crit;
  crit.cfl = scene_.hydro->cfl;
  crit.accel_factor = scene_.hydro->accel_factor;
  crit.u_change = scene_.hydro->u_change;
  crit.kernel_gamma = kernels::kernel_gamma(scene_.hydro->kernel, scene_.run.dimension);
  // u_floor = 1e-3 of the mass-weighted mean u (exact sums: independent of the thread and
  // rank counts); not below 0, where u < 0 is allowed (Tillotson).
  crit.u_floor = std::max(0.0, 1e-3 * integrator::mass_weighted_mean(
                                          p, Field::internal_energy, {},
                                          domain_ ? domain_->comm() : parallel::Communicator{}));
  crit.solid_scale = scene_.strength.has_value();
  crit.continuity = continuity();
  return crit;
}

std::pair<double, StepLimit> StepRecipe::time_step(const Particles& p, double fallback) const {
  CriterionSteps c = global_criteria(p, criteria(p), scene_.hydro.has_value());
  if (domain_) {
    std::array<double, 4> each{c.cfl, c.acceleration, c.energy, c.density};
    domain_->comm().min(each);
    c = CriterionSteps{each[0], each[1], each[2], each[3]};
  }
  double dt = c.cfl;
  StepLimit limit = StepLimit::cfl;
  auto take = [&](double d, StepLimit why) {
    if (d < dt) dt = d, limit = why;
  };
  take(c.acceleration, StepLimit::acceleration);
  take(c.energy, StepLimit::energy);
  take(c.density, StepLimit::density);
  if (self_gravity_) take(self_gravity_->time_step(), StepLimit::gravity);
  const auto over_ranks = [&](double d) { return domain_ ? domain_->comm().min(d) : d; };
  if (scene_.strength) take(over_ranks(smallest(stress_dt_)), StepLimit::stress);
  if (scene_.fracture) take(over_ranks(smallest(damage_dt_)), StepLimit::damage);
  take(scene_.run.dt_max, StepLimit::dt_max);
  if (!std::isfinite(dt)) {
    dt = fallback;
    limit = StepLimit::output;
  }
  return {dt, limit};
}

void StepRecipe::particle_time_steps(const Particles& p, std::span<double> out) const {
  const TimeStepCriteria crit = criteria(p);
  const bool hydro = scene_.hydro.has_value();
  const std::span<const double> gravity_steps =
      self_gravity_ ? self_gravity_->particle_time_steps() : std::span<const double>{};
  const double dt_max = scene_.run.dt_max;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!active_.empty() && !active_[i]) continue;
    double dt = std::min(particle_time_step(p, i, crit, hydro), dt_max);
    if (!gravity_steps.empty()) dt = std::min(dt, gravity_steps[i]);
    if (!stress_dt_.empty()) dt = std::min(dt, stress_dt_[i]);
    if (!damage_dt_.empty()) dt = std::min(dt, damage_dt_[i]);
    out[i] = dt;
  }
}

std::size_t StepRecipe::limiting_particle(const Particles& p) const {
  return argmin_time_step(p, criteria(p), scene_.hydro.has_value());
}

double StepRecipe::gravity_time_step() const {
  return self_gravity_ ? self_gravity_->time_step() : std::numeric_limits<double>::infinity();
}

void StepRecipe::restore_gravity_time_step(double dt) {
  if (self_gravity_) self_gravity_->restore_time_step(dt);
}

}  // namespace sph::integrator
