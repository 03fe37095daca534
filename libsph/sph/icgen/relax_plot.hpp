#pragma once
// `icgen body --relax --plot relax.png`: the relax report's shell density errors against
// radius, placed and relaxed, the interior shells (which the criterion judges) apart from
// those within one kernel support of the surface or a layer boundary, with the criterion's
// band shaded.
#include "sph/icgen/relax.hpp"
#include "sph/render/plot.hpp"

namespace sph::icgen {

render::PlotSpec relax_plot(const RelaxReport& report, const RelaxOptions& options);

}  // namespace sph::icgen
