#include "sph/physics/gravity/self_gravity.hpp"

#include <limits>
#include <utility>

#include "sph/core/error.hpp"
#include "sph/parallel/distributed_gravity.hpp"

namespace sph::physics {

SelfGravity::SelfGravity(const scene::GravityConfig& g,
                         const std::optional<scene::HydroConfig>& hydro, int dimension,
                         const Particles& p, const std::string& scene_path)
    : time_step_factor_(g.time_step_factor),
      kernel_(hydro ? hydro->kernel : kernels::KernelType::wendland_c2),
      dimension_(dimension),
      time_step_(std::numeric_limits<double>::infinity()) {
  solver_ = g.solver;
  // Each solver's own opening keys; the other's would be silently ignored.
  if (const std::string problem = gravity::solver_problem(solver_); !problem.empty())
    throw InputError(scene_path, "[self_gravity] " + problem);
  if (!g.kernel_softening) {
    solver_.softening = gravity::SofteningKind::fixed;
  } else {
    // Softening with the SPH kernel of each particle's h (Price & Monaghan 2007): the cubic
    // spline's own softened potential, Wendland C2's for the Wendland family and the Gaussian
    // (closest shape with a closed form).
    if (!p.has(Field::smoothing_length))
      throw InputError(scene_path,
                       "[self_gravity] softening = \"kernel\" needs smoothing lengths in the "
                       "initial conditions (or [hydro]); give a fixed softening length in m");
    const bool cubic = hydro && hydro->kernel == kernels::KernelType::cubic_spline;
    solver_.softening =
        cubic ? gravity::SofteningKind::cubic_spline : gravity::SofteningKind::wendland_c2;
  }
  // Kernel softening with h from the density loop: the grad-h softening terms (gravity.hpp)
  // with its Omega and rho, so that the total energy is conserved while h changes. Without
  // hydro, with fixed h, or with the continuity density (h follows the evolved rho, not the
  // kernel sum of the positions), no terms (exactly).
  grad_h_terms_ = hydro && !hydro->fixed_h &&
                  hydro->density_estimate != DensityEstimate::continuity && dimension == 3 &&
                  solver_.softening != gravity::SofteningKind::fixed;
}

gravity::GravityResult SelfGravity::apply(Particles& p, ConstVec3Span previous_acc,
                                          tree::Octree* tree,
                                          std::span<const std::uint8_t> active) {
  const std::size_t n = p.size();
  for (auto* g : {&ax_, &ay_, &az_}) g->assign(n, 0.0);
  const Particles& cp = p;
  const std::span<const double> h = cp.has(Field::smoothing_length)
                                        ? cp.real(Field::smoothing_length)
                                        : std::span<const double>{};
  const gravity::GradHTerms grad_h = grad_h_of(p);
  const gravity::GravityResult result = gravity::compute_gravity(
      cp.vec(Field::position), cp.real(Field::mass), h, solver_, Vec3Span{ax_, ay_, az_},
      p.real(Field::potential), previous_acc, grad_h,
      solver_.mode != gravity::GravityMode::direct ? tree : nullptr, active);
  auto a = p.vec(Field::acceleration);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    a.x[i] += ax_[i];
    a.y[i] += ay_[i];
    a.z[i] += az_[i];
  }
  if (active.empty()) {
    time_step_ =
        gravity::gravity_time_step(ConstVec3Span{ax_, ay_, az_}, h, solver_, time_step_factor_);
  } else {
    particle_steps_.resize(n);
    gravity::gravity_time_steps(ConstVec3Span{ax_, ay_, az_}, h, solver_, time_step_factor_,
                                particle_steps_, active);
  }
  return result;
}

gravity::GradHTerms SelfGravity::grad_h_of(const Particles& p) const {
  gravity::GradHTerms grad_h;
  if (grad_h_terms_) {
    grad_h.omega = p.real(Field::grad_h);
    grad_h.density = p.real(Field::density);
    grad_h.kernel = kernel_;
    grad_h.dimension = dimension_;
  }
  return grad_h;
}

gravity::GravityResult SelfGravity::apply_over_ranks(Particles& p, ConstVec3Span previous_acc,
                                                     std::span<const std::uint64_t> keys,
                                                     std::span<const std::uint8_t> owned,
                                                     std::span<const std::uint8_t> active,
                                                     bool per_particle,
                                                     const parallel::Communicator& comm) {
  const Particles& cp = p;
  // The owned particles' inputs, in their (global) order.
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (owned[i]) at.push_back(i);
  const std::size_t n = at.size();
  auto owned_part = [&](std::span<const double> v) {
    std::vector<double> out(v.empty() ? 0 : n);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = v[at[k]];
    return out;
  };
  const ConstVec3Span x = cp.vec(Field::position);
  const std::vector<double> px = owned_part(x.x), py = owned_part(x.y), pz = owned_part(x.z),
                            mass = owned_part(cp.real(Field::mass)),
                            h = cp.has(Field::smoothing_length)
                                    ? owned_part(cp.real(Field::smoothing_length))
                                    : std::vector<double>{};
  const gravity::GradHTerms all_grad_h = grad_h_of(p);
  gravity::GradHTerms grad_h = all_grad_h;
  const std::vector<double> omega = owned_part(all_grad_h.omega),
                            rho = owned_part(all_grad_h.density);
  grad_h.omega = omega;
  grad_h.density = rho;
  const std::vector<double> prev_x = owned_part(previous_acc.x),
                            prev_y = owned_part(previous_acc.y),
                            prev_z = owned_part(previous_acc.z);
  std::vector<std::uint64_t> own_keys(n);
  std::vector<std::uint8_t> own_active(n, 1);
  for (std::size_t k = 0; k < n; ++k) {
    own_keys[k] = keys[at[k]];
    if (!active.empty()) own_active[k] = active[at[k]];
  }
  for (auto* g : {&ax_, &ay_, &az_}) g->assign(n, 0.0);
  std::vector<double> phi(n, 0.0);
  const gravity::GravityResult result = parallel::distributed_gravity(
      own_keys, ConstVec3Span{px, py, pz}, mass, h, solver_, Vec3Span{ax_, ay_, az_}, phi,
      ConstVec3Span{prev_x, prev_y, prev_z}, grad_h, own_active, comm);
  auto a = p.vec(Field::acceleration);
  auto potential = p.real(Field::potential);
  for (std::size_t k = 0; k < n; ++k) {
    if (!own_active[k]) continue;
    a.x[at[k]] += ax_[k];
    a.y[at[k]] += ay_[k];
    a.z[at[k]] += az_[k];
    potential[at[k]] = phi[k];
  }
  if (per_particle) {
    particle_steps_.resize(n);
    gravity::gravity_time_steps(ConstVec3Span{ax_, ay_, az_}, h, solver_, time_step_factor_,
                                particle_steps_, own_active);
  } else {
    time_step_ = comm.min(
        gravity::gravity_time_step(ConstVec3Span{ax_, ay_, az_}, h, solver_, time_step_factor_));
  }
  return result;
}

}  // namespace sph::physics
