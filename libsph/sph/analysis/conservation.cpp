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

double norm3(double a, double b, double c) { return std::sqrt(a * a + b * b + c * c); }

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
  for (const char* need : {"step", "time", "E_kin", "E_int", "E_pot", "E_tot", "p_x", "p_y",
                           "p_z", "L_x", "L_y", "L_z", "wall_s", "updates_per_s"})
    if (!table.column(need)) throw InputError(file, std::string("lacks the column '") + need + "'");
  return table;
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
  double e_scale = 0, de_max = 0, dp_max = 0, dl_max = 0, l_max = 0, p_scale = 0;
  const bool has_pscale = col.count("p_scale") > 0;
  for (std::size_t r = 0; r < n; ++r) {
    e_scale = std::max({e_scale, std::abs(at(r, "E_kin")), std::abs(at(r, "E_int")),
                        std::abs(at(r, "E_pot"))});
    de_max = std::max(de_max, std::abs(at(r, "E_tot") - at(0, "E_tot")));
    dp_max = std::max(dp_max, norm3(at(r, "p_x") - at(0, "p_x"), at(r, "p_y") - at(0, "p_y"),
                                    at(r, "p_z") - at(0, "p_z")));
    dl_max = std::max(dl_max, norm3(at(r, "L_x") - at(0, "L_x"), at(r, "L_y") - at(0, "L_y"),
                                    at(r, "L_z") - at(0, "L_z")));
    l_max = std::max(l_max, norm3(at(r, "L_x"), at(r, "L_y"), at(r, "L_z")));
    if (has_pscale) p_scale = std::max(p_scale, at(r, "p_scale"));
  }
  const std::size_t e = n - 1;
  const double de_end = std::abs(at(e, "E_tot") - at(0, "E_tot"));
  const double dp_end = norm3(at(e, "p_x") - at(0, "p_x"), at(e, "p_y") - at(0, "p_y"),
                              at(e, "p_z") - at(0, "p_z"));
  const double dl_end = norm3(at(e, "L_x") - at(0, "L_x"), at(e, "L_y") - at(0, "L_y"),
                              at(e, "L_z") - at(0, "L_z"));
  auto rel = [](double d, double scale) { return scale > 0 ? d / scale : std::nan(""); };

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
       {"E_scale", e_scale},
       {"dE_rel_max", rel(de_max, e_scale)},
       {"dE_rel_end", rel(de_end, e_scale)},
       {"dp_abs_max", dp_max},
       {"dp_abs_end", dp_end},
       {"dp_rel_max", has_pscale ? rel(dp_max, p_scale) : std::nan("")},
       {"dL_abs_max", dl_max},
       {"dL_abs_end", dl_end},
       {"dL_rel_max", rel(dl_max, l_max)},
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
  const auto get = [&](const char* name) { return t.values(name); };
  const auto time = get("time"), E = get("E_tot"), Ek = get("E_kin"), Ei = get("E_int"),
             Ep = get("E_pot"), px = get("p_x"), py = get("p_y"), pz = get("p_z"), Lx = get("L_x"),
             Ly = get("L_y"), Lz = get("L_z");
  const std::size_t n = time.size();
  double e_scale = 0, l_max = 0, p_scale = 0;
  const bool has_pscale = t.column("p_scale").has_value();
  const auto ps = has_pscale ? t.values("p_scale") : std::vector<double>(n, 0.0);
  for (std::size_t r = 0; r < n; ++r) {
    e_scale = std::max({e_scale, std::abs(Ek[r]), std::abs(Ei[r]), std::abs(Ep[r])});
    l_max = std::max(l_max, norm3(Lx[r], Ly[r], Lz[r]));
    p_scale = std::max(p_scale, ps[r]);
  }
  ConservationHistory h;
  h.time = time;
  h.dt = t.column("dt") ? t.values("dt") : std::vector<double>(n, std::nan(""));
  h.momentum_relative = has_pscale && p_scale > 0;
  h.angular_relative = l_max > 0;
  for (std::size_t r = 0; r < n; ++r) {
    h.energy.push_back(e_scale > 0 ? (E[r] - E[0]) / e_scale : std::nan(""));
    const double dp = norm3(px[r] - px[0], py[r] - py[0], pz[r] - pz[0]);
    h.momentum.push_back(h.momentum_relative ? dp / p_scale : dp);
    const double dl = norm3(Lx[r] - Lx[0], Ly[r] - Ly[0], Lz[r] - Lz[0]);
    h.angular_momentum.push_back(h.angular_relative ? dl / l_max : dl);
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
    s += (k ? ", \"" : "\"") + r.values[k].first + "\": " +
         (std::isfinite(r.values[k].second) ? num(r.values[k].second) : "null");
  return s + "}\n";
}

}  // namespace sph::analysis
