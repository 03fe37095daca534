// analyze eos MATERIAL --rho MIN:MAX:N --u MIN:MAX:N [--log] [--table FILE]: P, c, T, s of a
// material on a (rho, u) grid as CSV (PRODUCT.md), so that a user can inspect a material before
// trusting it. Rows: rho outer, u inner. s is "nan" where the EOS defines no entropy
// (Tillotson).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sph/app/subcommands.hpp"
#include "sph/core/error.hpp"
#include "sph/eos/material_ids.hpp"
#include "sph/eos/materials.hpp"

namespace {

struct Grid {
  double min = 0, max = 0;
  long n = 0;
};

// MIN:MAX:N with N >= 1 (N = 1 takes MIN); InputError naming the option and the value.
Grid parse_grid(const std::string& option, const std::string& text, bool log) {
  auto bad = [&](const std::string& why) {
    throw sph::InputError(option, "bad grid '" + text + "': " + why + " (expected MIN:MAX:N)");
  };
  const auto a = text.find(':');
  const auto b = a == std::string::npos ? a : text.find(':', a + 1);
  if (a == std::string::npos || b == std::string::npos ||
      text.find(':', b + 1) != std::string::npos)
    bad("need three fields separated by ':'");
  auto number = [&](const std::string& s, const char* what) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v))
      bad(std::string(what) + " '" + s + "' is not a number");
    return v;
  };
  Grid g;
  g.min = number(text.substr(0, a), "MIN");
  g.max = number(text.substr(a + 1, b - a - 1), "MAX");
  const std::string ns = text.substr(b + 1);
  char* end = nullptr;
  g.n = std::strtol(ns.c_str(), &end, 10);
  if (ns.empty() || *end != '\0' || g.n < 1 || g.n > 10000000)
    bad("N '" + ns + "' must be an integer >= 1");
  if (g.max < g.min) bad("MAX < MIN");
  if (log && !(g.min > 0)) bad("--log needs MIN > 0");
  return g;
}

double grid_value(const Grid& g, long i, bool log) {
  if (g.n == 1) return g.min;
  const double t = static_cast<double>(i) / static_cast<double>(g.n - 1);
  return log ? g.min * std::pow(g.max / g.min, t) : g.min + (g.max - g.min) * t;
}

sph::app::Subcommand eos_command("analyze", [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand(
      "eos", "Equation of state on a grid: CSV rho,u,P,c,T,s (SI) on standard output");
  auto material = std::make_shared<std::string>();
  auto rho = std::make_shared<std::string>();
  auto u = std::make_shared<std::string>();
  auto table = std::make_shared<std::string>();
  auto log = std::make_shared<bool>(false);
  cmd->add_option("material", *material, "material name (iron, granite, ...) or SWIFT ID")
      ->required();
  cmd->add_option("--rho", *rho, "densities MIN:MAX:N, kg/m^3")->required();
  cmd->add_option("--u", *u, "specific internal energies MIN:MAX:N, J/kg")->required();
  cmd->add_flag("--log", *log, "logarithmic grids (linear otherwise)");
  cmd->add_option("--table", *table, "table file (SESAME-style) for a tabulated material");
  cmd->callback([=] {
    const auto id = sph::eos::material_id_from_string(*material);
    if (!id) {
      std::string names;
      for (const auto& m : sph::eos::material_ids())
        names += (names.empty() ? "" : ", ") + std::string(m.name);
      throw sph::InputError("MATERIAL", "unknown material '" + *material + "' (names: " + names +
                                            "; or a SWIFT material ID)");
    }
    const Grid gr = parse_grid("--rho", *rho, *log);
    const Grid gu = parse_grid("--u", *u, *log);
    if (!(gr.min > 0))
      throw sph::InputError("--rho",
                            "densities must be > 0 (got MIN " + std::to_string(gr.min) + ")");
    auto mats = sph::eos::Materials::with_builtins();
    if (!table->empty()) {
      mats.configure(*id, {{"eos", std::string("table")}, {"table", *table}}, "--table");
    } else if (!mats.has(*id)) {
      throw sph::InputError("--table", sph::eos::material_name(*id) + " (ID " +
                                           std::to_string(*id) +
                                           ") is tabulated: give its table file with --table FILE");
    }
    std::string out = "rho,u,P,c,T,s\n";
    char line[256];
    for (long i = 0; i < gr.n; ++i) {
      const double r = grid_value(gr, i, *log);
      for (long j = 0; j < gu.n; ++j) {
        const double e = grid_value(gu, j, *log);
        // The same floor the runs hold u at (Materials::lowest_internal_energy).
        const double floor = mats.lowest_internal_energy(*id, r);
        if (e < floor) {
          char why[256];
          std::snprintf(why, sizeof why,
                        "u = %g J/kg at rho = %g kg/m^3 is below the floor of %s there (%g J/kg; "
                        "0 for an ideal gas or a table, -E0 eta^2/2 for Tillotson)",
                        e, r, sph::eos::material_name(*id).c_str(), floor);
          throw sph::InputError("--u", why);
        }
        const auto st = mats.state(*id, r, e);
        std::snprintf(line, sizeof line, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", r, e, st.P, st.c,
                      mats.temperature(*id, r, e), mats.entropy(*id, r, e));
        out += line;
      }
    }
    std::cout << out << std::flush;
  });
});

}  // namespace
