#include "sph/analysis/radial_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <vector>

#include "sph/analysis/group_summary.hpp"
#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"

namespace sph::analysis {

std::string radial_profile_csv(const Particles& p, const ProfileOptions& opt,
                               const std::string& where) {
  if (opt.bins == 0) throw InputError("--bins", "must be at least 1");
  const std::size_t n = p.size();
  if (n == 0) throw InputError(where, "holds no particles");
  // More shells than particles leaves most empty, and 1e8 of them would write gigabytes
  // (issue 25, item 8).
  if (opt.bins > std::max<std::size_t>(1000, n))
    throw InputError("--bins", std::to_string(opt.bins) + " shells for " + std::to_string(n) +
                                   " particles: at most " +
                                   std::to_string(std::max<std::size_t>(1000, n)) +
                                   " (the larger of 1000 and the particle count)");
  const auto m = p.real(Field::mass);
  const auto x = p.vec(Field::position);
  std::array<double, 3> c{0, 0, 0};
  if (opt.centre == ProfileCentre::potential) {
    if (!p.has(Field::potential))
      throw InputError(where,
                       "--center potential needs /PartType0/Potentials, which the "
                       "snapshot lacks (run with [self_gravity] write_potential = true)");
    const auto phi = p.real(Field::potential);
    const auto k = static_cast<std::size_t>(std::min_element(phi.begin(), phi.end()) - phi.begin());
    c = {x.x[k], x.y[k], x.z[k]};
  } else {
    double M = 0;
    for (std::size_t i = 0; i < n; ++i) {
      M += m[i];
      for (int d = 0; d < 3; ++d) c[static_cast<std::size_t>(d)] += m[i] * x[d][i];
    }
    for (auto& v : c) v /= M;
  }
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i)
    r[i] = std::sqrt((x.x[i] - c[0]) * (x.x[i] - c[0]) + (x.y[i] - c[1]) * (x.y[i] - c[1]) +
                     (x.z[i] - c[2]) * (x.z[i] - c[2]));
  double r_max = 0;
  if (opt.r_max) {
    if (!(*opt.r_max > 0)) throw InputError("--r-max", "must be positive");
    r_max = *opt.r_max;
  } else {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return r[a] < r[b]; });
    const double total = std::accumulate(m.begin(), m.end(), 0.0);
    double acc = 0;
    for (std::size_t k : order) {
      acc += m[k];
      r_max = r[k];
      if (acc >= 0.99 * total) break;
    }
    if (!(r_max > 0)) r_max = 1.0;
  }
  const std::size_t nb = opt.bins;
  const double dr = r_max / static_cast<double>(nb);
  const auto materials = materials_present(p);
  std::vector<double> mass(nb, 0), mP(nb, 0), mT(nb, 0), mu(nb, 0), mrho(nb, 0);
  std::vector<std::map<std::int64_t, double>> mat(nb);
  for (std::size_t i = 0; i < n; ++i) {
    if (r[i] >= r_max) continue;
    const auto b = std::min(nb - 1, static_cast<std::size_t>(r[i] / dr));
    mass[b] += m[i];
    if (p.has(Field::pressure)) mP[b] += m[i] * p.real(Field::pressure)[i];
    if (p.has(Field::temperature)) mT[b] += m[i] * p.real(Field::temperature)[i];
    if (p.has(Field::internal_energy)) mu[b] += m[i] * p.real(Field::internal_energy)[i];
    if (p.has(Field::density)) mrho[b] += m[i] * p.real(Field::density)[i];
    if (p.has(Field::material_id)) mat[b][p.integer(Field::material_id)[i]] += m[i];
  }
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string("nan");
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  std::string s = "r,m_enc,rho,P,T,u,material_id";
  for (auto id : materials) s += ",frac_" + std::to_string(id);
  s += ",rho_sph\n";
  double enc = 0;
  const double nan = std::nan("");
  for (std::size_t b = 0; b < nb; ++b) {
    enc += mass[b];
    const double r0 = dr * static_cast<double>(b), r1 = r0 + dr;
    const double vol = 4.0 / 3.0 * constants::pi * (r1 * r1 * r1 - r0 * r0 * r0);
    const bool has = mass[b] > 0;
    std::int64_t dominant = -1;
    double best = 0;
    for (const auto& [id, mm] : mat[b])
      if (mm > best) {
        best = mm;
        dominant = id;
      }
    s += num(0.5 * (r0 + r1)) + "," + num(enc) + "," + num(mass[b] / vol) + "," +
         num(has && p.has(Field::pressure) ? mP[b] / mass[b] : nan) + "," +
         num(has && p.has(Field::temperature) ? mT[b] / mass[b] : nan) + "," +
         num(has && p.has(Field::internal_energy) ? mu[b] / mass[b] : nan) + "," +
         std::to_string(dominant);
    for (auto id : materials) {
      auto it = mat[b].find(id);
      s += "," + num(has ? (it == mat[b].end() ? 0.0 : it->second / mass[b]) : nan);
    }
    s += "," + num(has && p.has(Field::density) ? mrho[b] / mass[b] : nan) + "\n";
  }
  return s;
}

}  // namespace sph::analysis
