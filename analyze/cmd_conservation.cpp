// analyze conservation RUNDIR: drift of energy, momentum, angular momentum and the run's cost
// from RUNDIR/diagnostics.tsv (sph/analysis/conservation.hpp).
#include <memory>
#include <string>

#include "sph/analysis/conservation.hpp"
#include "sph/app/program.hpp"
#include "sph/app/subcommands.hpp"
#include "sph/io/streams.hpp"
#include "sph/render/plot.hpp"

namespace {

/// Four panels over time: |dE|/E_scale, |dp|, |dL| (log) and dt (log).
sph::render::PlotSpec conservation_plot(const std::string& dir) {
  const auto h = sph::analysis::conservation_history(dir);
  std::vector<double> t_h(h.time.size()), e(h.energy.size());
  for (std::size_t k = 0; k < h.time.size(); ++k) {
    t_h[k] = h.time[k] / 3600.0;
    e[k] = std::abs(h.energy[k]);
  }
  sph::render::PlotSpec spec;
  spec.title = "Conservation: " + dir;
  spec.x_label = "time (h)";
  auto panel = [&](std::string label, std::vector<double> y, int colour) {
    sph::render::Panel p;
    p.y_label = std::move(label);
    p.log_y = true;
    sph::render::Series s;
    s.x = t_h;
    s.y = std::move(y);
    s.colour = colour;
    p.series.push_back(std::move(s));
    spec.panels.push_back(std::move(p));
  };
  panel("|E_{tot} - E_{tot}(0)| / max(|E_{kin}|, |E_{int}|, |E_{pot}|)", e, 0);
  panel(h.momentum_relative ? "|p - p(0)| / sum m|v|" : "|p - p(0)| (kg m s^{-1})", h.momentum, 1);
  panel(h.angular_relative ? "|L - L(0)| / max |L|" : "|L - L(0)| (kg m^{2} s^{-1})",
        h.angular_momentum, 2);
  panel("time step dt (s)", h.dt, 3);
  spec.panel_height = 200;
  return spec;
}

sph::app::Subcommand conservation_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "conservation",
      "drift of E_tot (relative to the largest energy term), |p|, |L| and the "
      "cost (wall time, particle-updates per second) from diagnostics.tsv");
  auto dir = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("tsv");
  auto plot = std::make_shared<std::string>();
  cmd->add_option("run", *dir, "run folder (or its diagnostics.tsv)")->required();
  cmd->add_option("--format", *format, "tsv or json")
      ->check(CLI::IsMember({"tsv", "json"}))
      ->capture_default_str();
  cmd->add_option("--plot", *plot,
                  "also draw the energy, momentum and angular momentum drifts and the step size "
                  "against time (PNG)")
      ->check(sph::app::not_standard_output());
  cmd->callback([=] {
    const auto rep = sph::analysis::conservation_report(*dir);
    if (!plot->empty()) sph::render::write_plot(conservation_plot(*dir), *plot);
    sph::io::write_standard_output(*format == "json" ? sph::analysis::format_report_json(rep)
                                                     : sph::analysis::format_report_tsv(rep));
  });
});

}  // namespace
