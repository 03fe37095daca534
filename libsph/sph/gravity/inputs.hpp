#pragma once
// What the gravity solvers read per particle (internal to sph/gravity): the positions and
// masses, the softening supports H, with the grad-h terms the density kernel's supports Hw,
// the reach max(H, Hw) and z = zeta/Omega; the checks of a call's sizes and keys; the
// potential energy of the sinks; and the dispatch to the sums' template parameters (the
// softening shape, the pair softening, the grad-h kernel). Conventions are gravity.hpp's.
#include <cstdint>
#include <span>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/gravity/gravity.hpp"
#include "sph/gravity/pair_sums.hpp"
#include "sph/kernels/kernel_dispatch.hpp"

namespace sph::gravity::detail {

// Everything the sums need per particle (arrays owned by a Supports).
struct Inputs {
  ConstVec3Span x;
  std::span<const double> mass, H;       // H: softening supports
  std::span<const double> Hw, zo;        // grad-h: density kernel supports; zeta/Omega
  std::span<const double> reach;         // max(H, Hw): what the tree's separation must clear
  const GradHTerms* gh;                  // null: no grad-h terms
  std::span<const std::uint8_t> active;  // sinks to sum for (empty: all)
  bool is_active(std::uint32_t i) const { return active.empty() || active[i] != 0; }
  pairs::Sinks sinks() const {
    return pairs::Sinks{x.x.data(), x.y.data(),   x.z.data(), mass.data(),
                        H.data(),   reach.data(), Hw.data(),  zo.data()};
  }
};

/// The per-particle supports of a call: H for every particle, and with the grad-h terms
/// (`grad_h` active and kernel softening) Hw, the reach and room for z.
struct Supports {
  std::vector<double> H, Hw, zo, reach;
  bool grad_h = false;
  Supports(const GravityConfig& config, std::span<const double> h, const GradHTerms& grad_h,
           std::size_t n);
  Inputs inputs(ConstVec3Span x, std::span<const double> mass, const GradHTerms& gh,
                std::span<const std::uint8_t> active) const;
};

/// compute_gravity's checks of the arrays' sizes and the configuration (InputError).
void check_sizes(std::size_t n, std::span<const double> mass, std::span<const double> h,
                 const GravityConfig& cfg, ConstVec3Span prev, const GradHTerms& gh);
void check_outputs(std::size_t n, Vec3Span acc, std::span<double> pot);

/// E = 1/2 sum m_i Phi_i over the active particles, summed exactly (the same bits whatever the
/// order of the particles, the thread count or the ranks that hold them).
double potential_energy(const Inputs& in, std::span<const double> phi);

/// Where the specific potentials go: the caller's array, or the call's own when it wants none.
class PotentialOut {
 public:
  PotentialOut(std::span<double> pot, std::size_t n) : phi(pot) {
    if (phi.empty()) {
      own_.resize(n);
      phi = own_;
    }
  }
  PotentialOut(const PotentialOut&) = delete;
  PotentialOut& operator=(const PotentialOut&) = delete;
  std::span<double> phi;

 private:
  std::vector<double> own_;
};

/// Calls f.template operator()<S, P, C>() with the call's softening shape S, pair softening P
/// and grad-h kernel C (pairs::NoGradH without the terms).
template <class F>
decltype(auto) with_solver(const Inputs& in, const GravityConfig& cfg, F&& f) {
  auto pair = [&]<SofteningKind S>() -> decltype(auto) {
    if (in.gh)  // grad-h terms: average pairs (checked), the density loop's kernel
      return kernels::with_kernel<3>(in.gh->kernel, [&](auto kernel) -> decltype(auto) {
        return f.template operator()<S, PairSoftening::average, decltype(kernel)>();
      });
    // Fixed softening: every H is the same, so all pair forms agree; max evaluates once.
    if (cfg.softening == SofteningKind::fixed || cfg.pair == PairSoftening::max)
      return f.template operator()<S, PairSoftening::max, pairs::NoGradH>();
    if (cfg.pair == PairSoftening::mean)
      return f.template operator()<S, PairSoftening::mean, pairs::NoGradH>();
    return f.template operator()<S, PairSoftening::average, pairs::NoGradH>();
  };
  if (cfg.softening == SofteningKind::cubic_spline)
    return pair.template operator()<SofteningKind::cubic_spline>();
  return pair.template operator()<SofteningKind::wendland_c2>();
}

}  // namespace sph::gravity::detail
