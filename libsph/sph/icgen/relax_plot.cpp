#include "sph/icgen/relax_plot.hpp"

#include <cstdio>
#include <string>

namespace sph::icgen {

render::PlotSpec relax_plot(const RelaxReport& r, const RelaxOptions& o) {
  render::PlotSpec spec;
  char title[200];
  std::snprintf(title, sizeof title,
                "Relaxed body: shell density error, criterion %s (RMS speed %.2g%% of %s)",
                r.criterion_met() ? "met" : "NOT met", 100 * r.rms_speed / r.rms_scale(),
                r.pressure_supported() ? "the sound speed" : "v_{esc}");
  spec.title = title;
  spec.x_label = "radius (km)";
  render::Panel panel;
  panel.y_label = "mean SPH density of the shell / profile - 1 (%)";
  panel.band = std::pair{-100 * o.density_criterion, 100 * o.density_criterion};
  auto shells = [](const ShellQuality& q, bool interior, bool all, std::string label, int colour) {
    render::Series s;
    s.label = std::move(label);
    s.line = false;
    s.markers = true;
    s.colour = colour;
    for (std::size_t k = 0; k < q.radius.size(); ++k) {
      if (!all && (q.zone[k] == ShellZone::interior) != interior) continue;
      s.x.push_back(q.radius[k] / 1000.0);
      s.y.push_back(100 * q.error[k]);
    }
    return s;
  };
  panel.series.push_back(shells(r.before, true, true, "placed", 4));
  panel.series.push_back(
      shells(r.after, false, false, "relaxed, within H of surface or boundary", 1));
  panel.series.push_back(shells(r.after, true, false, "relaxed, interior (judged)", 0));
  spec.panels.push_back(std::move(panel));
  spec.panel_height = 420;
  return spec;
}

}  // namespace sph::icgen
