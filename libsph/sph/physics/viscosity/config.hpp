#pragma once
// [artificial_viscosity] and [artificial_conductivity]: the dissipation terms of the hydro pair
// force (physics/hydro/pair_terms.hpp). Keys declared once (scene/section_keys.hpp).
namespace sph::physics {

/// Monaghan (1992) viscosity, alpha (linear) and beta (quadratic) terms, with Balsara's
/// (1995) switch.
struct ArtificialViscosityConfig {
  double alpha = 1.0;
  double beta = 2.0;
  bool balsara = true;
};

template <class Keys>
void declare_keys(Keys& k, ArtificialViscosityConfig& c) {
  k.number("alpha", c.alpha);
  k.number("beta", c.beta);
  k.boolean("balsara", c.balsara);
}

struct ArtificialConductivityConfig {
  double alpha_u = 1.0;  ///< Price (2008), eq. 28
};

template <class Keys>
void declare_keys(Keys& k, ArtificialConductivityConfig& c) {
  k.number("alpha_u", c.alpha_u);
}

}  // namespace sph::physics
