#include "sph/analysis/conservation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sph/core/error.hpp"
#include "sph/io/numeric_table.hpp"

namespace sph::analysis {

double ConservationReport::get(const std::string& key) const {
  for (const auto& [k, v] : values)
    if (k == key) return v;
  return std::nan("");
}

namespace {

double norm3(double a, double b, double c) {
  return std::sqrt(a * a + b * b + c * c);
}

/// The run's diagnostics table, with the columns every report needs checked.
io::NumericTable read_diagnostics(const std::string& path) {
  namespace fs = std::filesystem;
  std::string file = path;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    file = (fs::path(path) / "diagnostics.tsv").string();
    if (!fs::exists(file, ec))
      throw InputError(path, "run folder has no diagnostics.tsv (written by sphrun)");
  } else if (!fs::exists(path, ec)) {
    throw InputError(path, "no such run folder or file");
  }
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  auto table = io::parse_numeric_table(text.str(), '\t', file);
  for (const char* need : {"step", "time", "E_kin", "E_int", "E_pot", "E_tot", "p_x", "p_y", "p_z",
                           "L_x", "L_y", "L_z", "wall_s", "updates_per_s"})
    if (!table.column(need)) throw InputError(file, std::string("lacks the column '") + need + "'");
  return table;
}

/// Per row, the drifts from the first row (E_tot - E_tot(0) signed, |p - p(0)|, |L - L(0)|),
/// and the scales they are judged by: the largest energy term, max |L|, max p_scale.
struct Drifts {
  std::vector<double> energy, momentum, angular_momentum;
  double e_scale = 0, l_max = 0, p_scale = 0;
  bool has_pscale = false;
};

Drifts drifts(const io::NumericTable& t) {
  const auto get = [&](const char* name) { return t.values(name); };
  const auto E = get("E_tot"), Ek = get("E_kin"), Ei = get("E_int"), Ep = get("E_pot"),
             px = get("p_x"), py = get("p_y"), pz = get("p_z"), Lx = get("L_x"), Ly = get("L_y"),
             Lz = get("L_z");
  Drifts d;
  d.has_pscale = t.column("p_scale").has_value();
  const auto ps = d.has_pscale ? t.values("p_scale") : std::vector<double>(E.size(), 0.0);
  for (std::size_t r = 0; r < E.size(); ++r) {
    d.e_scale = std::max({d.e_scale, std::abs(Ek[r]), std::abs(Ei[r]), std::abs(Ep[r])});
    d.l_max = std::max(d.l_max, norm3(Lx[r], Ly[r], Lz[r]));
    d.p_scale = std::max(d.p_scale, ps[r]);
    d.energy.push_back(E[r] - E[0]);
    d.momentum.push_back(norm3(px[r] - px[0], py[r] - py[0], pz[r] - pz[0]));
    d.angular_momentum.push_back(norm3(Lx[r] - Lx[0], Ly[r] - Ly[0], Lz[r] - Lz[0]));
  }
  return d;
}

}  // namespace

ConservationReport conservation_report(const std::string& path) {
  const auto table = read_diagnostics(path);
  const auto& header = table.header;
  const auto& rows = table.rows;
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 0; k < header.size(); ++k) col[header[k]] = k;
  auto at = [&](std::size_t r, const char* name) { return rows[r][col.at(name)]; };
  const std::size_t n = rows.size();
  const Drifts d = drifts(table);
  double de_max = 0, dp_max = 0, dl_max = 0;
  for (std::size_t r = 0; r < n; ++r) {
    de_max = std::max(de_max, std::abs(d.energy[r]));
    dp_max = std::max(dp_max, d.momentum[r]);
    dl_max = std::max(dl_max, d.angular_momentum[r]);
  }
  const std::size_t e = n - 1;
  auto rel = [](double x, double scale) { return scale > 0 ? x / scale : std::nan(""); };

  // Cost: wall_s is cumulative; weight each step's rate by its wall time.
  double weighted = 0, weight = 0;
  for (std::size_t r = 1; r < n; ++r) {
    const double dw = at(r, "wall_s") - at(r - 1, "wall_s");
    if (dw > 0 && at(r, "updates_per_s") > 0) {
      weighted += at(r, "updates_per_s") * dw;
      weight += dw;
    }
  }
  ConservationReport rep;
  auto& v = rep.values;
  v = {{"rows", static_cast<double>(n)},
       {"steps", at(e, "step") - at(0, "step")},
       {"t_start", at(0, "time")},
       {"t_end", at(e, "time")},
       {"E_tot_start", at(0, "E_tot")},
       {"E_tot_end", at(e, "E_tot")},
       {"E_scale", d.e_scale},
       {"dE_rel_max", rel(de_max, d.e_scale)},
       {"dE_rel_end", rel(std::abs(d.energy[e]), d.e_scale)},
       {"dp_abs_max", dp_max},
       {"dp_abs_end", d.momentum[e]},
       {"dp_rel_max", d.has_pscale ? rel(dp_max, d.p_scale) : std::nan("")},
       {"dL_abs_max", dl_max},
       {"dL_abs_end", d.angular_momentum[e]},
       {"dL_rel_max", rel(dl_max, d.l_max)},
       {"wall_s", at(e, "wall_s")},
       {"mean_updates_per_s", weight > 0 ? weighted / weight : std::nan("")}};
  // Per-phase totals (columns after updates_per_s).
  for (std::size_t k = col.at("updates_per_s") + 1; k < header.size(); ++k) {
    if (header[k] == "p_scale") continue;
    double sum = 0;
    for (const auto& row : rows) sum += row[k];
    v.emplace_back(header[k] + "_total_s", sum);
  }
  return rep;
}

ConservationHistory conservation_history(const std::string& path) {
  const auto t = read_diagnostics(path);
  const Drifts d = drifts(t);
  const std::size_t n = d.energy.size();
  ConservationHistory h;
  h.time = t.values("time");
  h.dt = t.column("dt") ? t.values("dt") : std::vector<double>(n, std::nan(""));
  h.momentum_relative = d.has_pscale && d.p_scale > 0;
  h.angular_relative = d.l_max > 0;
  for (std::size_t r = 0; r < n; ++r) {
    h.energy.push_back(d.e_scale > 0 ? d.energy[r] / d.e_scale : std::nan(""));
    h.momentum.push_back(h.momentum_relative ? d.momentum[r] / d.p_scale : d.momentum[r]);
    h.angular_momentum.push_back(h.angular_relative ? d.angular_momentum[r] / d.l_max
                                                    : d.angular_momentum[r]);
  }
  return h;
}

namespace {
std::string num(double x) {
  if (std::isnan(x)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}
}  // namespace

std::string format_report_tsv(const ConservationReport& r) {
  std::string s = "quantity\tvalue\n";
  for (const auto& [k, v] : r.values) s += k + "\t" + num(v) + "\n";
  return s;
}

std::string format_report_json(const ConservationReport& r) {
  std::string s = "{";
  for (std::size_t k = 0; k < r.values.size(); ++k)
    s += (k ? ", \"" : "\"") + r.values[k].first +
         "\": " + (std::isfinite(r.values[k].second) ? num(r.values[k].second) : "null");
  return s + "}\n";
}

}  // namespace sph::analysis
