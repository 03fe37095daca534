#include "sph/icgen/test_problems_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

#include "sph/core/error.hpp"

namespace sph::icgen {

double shock_tube_l1_density(const io::Snapshot& s, const exact::RiemannSolution& exact,
                             const ShockTubeWindow& w) {
  const auto& p = s.particles;
  const auto x = p.vec(Field::position).x;
  const auto rho = p.real(Field::density);
  const auto m = p.real(Field::mass);
  const double t = s.header.time;
  double sum = 0, vol = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (x[i] < w.x_lo || x[i] > w.x_hi) continue;
    const double V = m[i] / rho[i];
    sum += V * std::abs(rho[i] - exact.sample((x[i] - w.x0) / t).rho);
    vol += V;
  }
  return vol > 0 ? sum / vol : 0;
}

double shock_tube_l1_density_binned(const io::Snapshot& s, const exact::RiemannSolution& exact,
                                    const ShockTubeWindow& w, std::size_t bins) {
  const auto& p = s.particles;
  const auto x = p.vec(Field::position).x;
  const auto rho = p.real(Field::density);
  const double t = s.header.time;
  std::vector<double> sim(bins, 0), ex(bins, 0);
  std::vector<std::size_t> n(bins, 0);
  const double width = (w.x_hi - w.x_lo) / static_cast<double>(bins);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (x[i] < w.x_lo || x[i] >= w.x_hi) continue;
    const auto b = std::min(bins - 1, static_cast<std::size_t>((x[i] - w.x_lo) / width));
    sim[b] += rho[i];
    ex[b] += exact.sample((x[i] - w.x0) / t).rho;
    ++n[b];
  }
  double sum = 0;
  std::size_t used = 0;
  for (std::size_t b = 0; b < bins; ++b)
    if (n[b] > 0) {
      sum += std::abs(sim[b] - ex[b]) / static_cast<double>(n[b]);
      ++used;
    }
  return used > 0 ? sum / static_cast<double>(used) : 0;
}

double shock_tube_star_pressure(const io::Snapshot& s, const exact::RiemannSolution& exact,
                                const ShockTubeWindow& w, double gamma, double margin) {
  const auto& p = s.particles;
  const auto x = p.vec(Field::position).x;
  const auto rho = p.real(Field::density);
  const auto u = p.real(Field::internal_energy);
  const double t = s.header.time;
  const double lo = w.x0 + exact.left_tail * t + margin;
  const double hi = w.x0 + exact.right_head * t - margin;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (x[i] > lo && x[i] < hi) {
      sum += (gamma - 1) * rho[i] * u[i];
      ++n;
    }
  return n > 0 ? sum / static_cast<double>(n) : 0;
}

double shock_tube_shock_position(const io::Snapshot& s, const exact::RiemannSolution& exact,
                                 const ShockTubeWindow& w, double dx) {
  const auto& p = s.particles;
  const auto x = p.vec(Field::position).x;
  const auto rho = p.real(Field::density);
  const auto bins = static_cast<std::size_t>(std::ceil((w.x_hi - w.x_lo) / dx));
  std::vector<double> sum(bins, 0);
  std::vector<std::size_t> n(bins, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (x[i] < w.x_lo || x[i] >= w.x_hi) continue;
    const auto b = std::min(bins - 1, static_cast<std::size_t>((x[i] - w.x_lo) / dx));
    sum[b] += rho[i];
    ++n[b];
  }
  const double level = 0.5 * (exact.rho_star_right + exact.right.rho);
  // Walk from the right (undisturbed gas) to the first bin above the level.
  double prev_x = w.x_hi, prev_rho = exact.right.rho;
  for (std::size_t k = bins; k-- > 0;) {
    if (n[k] == 0) continue;
    const double xc = w.x_lo + (static_cast<double>(k) + 0.5) * dx;
    const double r = sum[k] / static_cast<double>(n[k]);
    if (r > level) return xc + (prev_x - xc) * (r - level) / (r - prev_rho);
    prev_x = xc;
    prev_rho = r;
  }
  return w.x_lo;
}

std::vector<RadialBin> radial_density(const io::Snapshot& s, const double centre[3], double r_max,
                                      std::size_t bins) {
  const auto& p = s.particles;
  const auto x = p.vec(Field::position);
  const auto rho = p.real(Field::density);
  std::vector<RadialBin> out(bins);
  const double dr = r_max / static_cast<double>(bins);
  for (std::size_t b = 0; b < bins; ++b) out[b].r = (static_cast<double>(b) + 0.5) * dr;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = x.x[i] - centre[0], dy = x.y[i] - centre[1], dz = x.z[i] - centre[2];
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (r >= r_max) continue;
    const auto b = std::min(bins - 1, static_cast<std::size_t>(r / dr));
    out[b].rho += rho[i];
    ++out[b].count;
  }
  for (auto& b : out)
    if (b.count > 0) b.rho /= static_cast<double>(b.count);
  return out;
}

}  // namespace sph::icgen

namespace sph::icgen {
io::Snapshot last_snapshot(const std::string& dir) {
  std::string best;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("snapshot_", 0) == 0 && name.size() > 3 && name.substr(name.size() - 3) == ".h5" &&
        name > best)
      best = name;
  }
  if (best.empty()) throw InputError(dir, "no snapshot_NNNN.h5 in the folder");
  return io::read_snapshot(dir + "/" + best);
}
}  // namespace sph::icgen

namespace sph::icgen {
BlastRadius blast_radius(const io::Snapshot& s, const double centre[3],
                         const exact::SedovTaylor& exact, double rho0, double threshold) {
  const auto& p = s.particles;
  const auto x = p.vec(Field::position);
  const auto rho = p.real(Field::density);
  double sr = 0, sw = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (rho[i] <= threshold * rho0) continue;
    const double dx = x.x[i] - centre[0], dy = x.y[i] - centre[1], dz = x.z[i] - centre[2];
    sr += rho[i] * std::sqrt(dx * dx + dy * dy + dz * dz);
    sw += rho[i];
  }
  BlastRadius b;
  b.raw_mean = sw > 0 ? sr / sw : 0;
  // The exact statistic: int rho^2 r^3 dr / int rho^2 r^2 dr over rho > threshold (midpoint
  // rule, 20000 shells inside R).
  const double t = s.header.time;
  const double R = exact.shock_radius(t);
  const int n = 20000;
  double er = 0, ew = 0;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) / n * R;
    const double d = exact.sample(r, t).rho;
    if (d <= threshold * rho0) continue;
    er += d * d * r * r * r;
    ew += d * d * r * r;
  }
  b.exact_mean = ew > 0 ? er / ew : 0;
  b.radius = b.exact_mean > 0 ? b.raw_mean * R / b.exact_mean : 0;
  return b;
}
}  // namespace sph::icgen
