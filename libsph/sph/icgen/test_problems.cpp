#include "sph/icgen/test_problems.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/icgen/lattice.hpp"
#include "sph/kernels/kernel_eval.hpp"
#include "sph/kernels/kernel_shapes.hpp"

namespace sph::icgen {
namespace {

using Points = std::vector<std::array<double, 3>>;

/// Allocate the IC fields and fill positions, IDs 1..N and material 0.
Particles make_particles(const Points& pts) {
  Particles p(pts.size());
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::internal_energy, Field::particle_id, Field::material_id})
    p.require(f);
  auto x = p.vec(Field::position);
  auto id = p.integer(Field::particle_id);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    x.x[i] = pts[i][0];
    x.y[i] = pts[i][1];
    x.z[i] = pts[i][2];
    id[i] = static_cast<std::int64_t>(i + 1);
  }
  return p;
}

Points lattice(LatticeKind kind, const LatticeSpec& s) {
  return kind == LatticeKind::fcc ? fcc_lattice(s) : cubic_lattice(s);
}
double number_density(LatticeKind kind, const LatticeSpec& s) {
  return kind == LatticeKind::fcc ? fcc_number_density(s) : cubic_number_density(s);
}

/// Uniform double in [0,1) from 53 random bits (portable, unlike uniform_real_distribution).
double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

}  // namespace

std::string lattice_name(LatticeKind kind) { return kind == LatticeKind::fcc ? "fcc" : "cubic"; }

LatticeKind parse_lattice(const std::string& name) {
  if (name == "cubic") return LatticeKind::cubic;
  if (name == "fcc" || name == "closepacked") return LatticeKind::fcc;
  throw InputError("lattice", "unknown lattice '" + name + "' (known: cubic, fcc)");
}

// ---- Sod ---------------------------------------------------------------------------------
SodSpec sod_spec_for_particles(int dimension, std::size_t total) {
  SodSpec s;
  s.dimension = dimension;
  if (dimension == 1) {
    // dense + dense/8 = 9/8 dense; dense a multiple of 8.
    const double dense = static_cast<double>(total) * 8.0 / 9.0;
    s.resolution = std::max<std::size_t>(8, 8 * static_cast<std::size_t>(std::lround(dense / 8.0)));
  } else {
    // 9 n^3 particles, n even.
    const double n = std::cbrt(static_cast<double>(total) / 9.0);
    s.resolution = std::max<std::size_t>(2, 2 * static_cast<std::size_t>(std::lround(n / 2.0)));
  }
  return s;
}

io::Snapshot make_sod(const SodSpec& s) {
  if (s.dimension != 1 && s.dimension != 3)
    throw InputError("sod", "dimension " + std::to_string(s.dimension) + " (known: 1, 3)");
  if (!(s.gamma > 1)) throw InputError("sod", "gamma must be > 1");
  Points pts;
  std::size_t n_left = 0;
  double m = 0, h_left = 0, h_right = 0;
  io::Snapshot snap;
  if (s.dimension == 1) {
    if (s.resolution < 8 || s.resolution % 8 != 0)
      throw InputError("sod", "1D resolution " + std::to_string(s.resolution) +
                                  " must be a positive multiple of 8");
    // Equal masses: spacing 1/N on the left, rho_L/rho_R times that on the right.
    const std::size_t nl = s.resolution;
    const double dxl = 1.0 / static_cast<double>(nl);
    m = s.rho_left * dxl;
    const double dxr = m / s.rho_right;
    const auto nr = static_cast<std::size_t>(std::lround(1.0 / dxr));
    for (std::size_t i = 0; i < nl; ++i) pts.push_back({(static_cast<double>(i) + 0.5) * dxl, 0, 0});
    for (std::size_t i = 0; i < nr; ++i)
      pts.push_back({1.0 + (static_cast<double>(i) + 0.5) * dxr, 0, 0});
    n_left = nl;
    h_left = s.eta * dxl;
    h_right = s.eta * dxr;
    snap.header.box_size = {2.0, 0.0, 0.0};
  } else {
    const std::size_t n = s.resolution;
    if (n < 2 || n % 2 != 0)
      throw InputError("sod", "3D resolution " + std::to_string(n) + " must be even and >= 2");
    const double a = 0.5 / static_cast<double>(n);
    LatticeSpec left{{0, 0, 0}, {2 * n, n, n}, a};
    // Spacing 2a on the right: 1/8 of the number density, 8:1 by particle number with equal
    // masses (SWIFT's Sod 3D set-up). Assumes rho_left/rho_right = 8.
    if (std::abs(s.rho_left / s.rho_right - 8.0) > 1e-12)
      throw InputError("sod", "3D lattices need rho_left/rho_right = 8");
    LatticeSpec right{{1, 0, 0}, {n, n / 2, n / 2}, 2 * a};
    pts = fcc_lattice(left);
    n_left = pts.size();
    const Points r = fcc_lattice(right);
    pts.insert(pts.end(), r.begin(), r.end());
    m = s.rho_left / fcc_number_density(left);
    h_left = s.eta * std::cbrt(1.0 / fcc_number_density(left));
    h_right = s.eta * std::cbrt(1.0 / fcc_number_density(right));
    snap.header.box_size = {2.0, 0.5, 0.5};
  }
  snap.particles = make_particles(pts);
  auto& p = snap.particles;
  auto mass = p.real(Field::mass);
  auto h = p.real(Field::smoothing_length);
  auto u = p.real(Field::internal_energy);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool left = i < n_left;
    mass[i] = m;
    h[i] = left ? h_left : h_right;
    u[i] = left ? s.p_left / ((s.gamma - 1) * s.rho_left) : s.p_right / ((s.gamma - 1) * s.rho_right);
  }
  snap.header.periodic = true;
  snap.header.dimension = s.dimension;
  snap.parameters = {{"icgen:problem", "sod"},
                     {"icgen:lattice", s.dimension == 1 ? "uniform-1d" : "fcc"},
                     {"icgen:gamma", std::to_string(s.gamma)}};
  return snap;
}

// ---- Sedov-Taylor ------------------------------------------------------------------------
SedovSpec sedov_spec_for_particles(std::size_t total, LatticeKind lattice_kind) {
  SedovSpec s;
  s.lattice = lattice_kind;
  const double per_cell = lattice_kind == LatticeKind::fcc ? 4.0 : 1.0;
  const double n = std::cbrt(static_cast<double>(total) / per_cell);
  // Even n: the centre is a lattice vertex, the deposit is symmetric.
  s.n_side = std::max<std::size_t>(2, 2 * static_cast<std::size_t>(std::lround(n / 2.0)));
  return s;
}

io::Snapshot make_sedov(const SedovSpec& s) {
  if (s.n_side < 2) throw InputError("sedov", "n_side must be >= 2");
  if (!(s.energy_contrast >= 1)) throw InputError("sedov", "energy_contrast must be >= 1");
  const double a = 1.0 / static_cast<double>(s.n_side);
  const LatticeSpec ls{{0, 0, 0}, {s.n_side, s.n_side, s.n_side}, a};
  io::Snapshot snap;
  snap.particles = make_particles(lattice(s.lattice, ls));
  auto& p = snap.particles;
  const double nd = number_density(s.lattice, ls);
  const double m = s.rho0 / nd;
  const double h0 = s.eta * std::cbrt(1.0 / nd);
  const double hd = s.deposit_h_factor * h0;
  using K = kernels::CubicSpline<3>;
  const auto x = std::as_const(p).vec(Field::position);
  auto mass = p.real(Field::mass);
  auto h = p.real(Field::smoothing_length);
  auto u = p.real(Field::internal_energy);
  double wsum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = x.x[i] - 0.5, dy = x.y[i] - 0.5, dz = x.z[i] - 0.5;
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    mass[i] = m;
    h[i] = h0;
    u[i] = kernels::kernel_W<K>(r, hd);
    wsum += m * u[i];
  }
  if (!(wsum > 0)) throw InputError("sedov", "no particle inside the deposit kernel");
  double umax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    u[i] *= s.energy / wsum;
    umax = std::max(umax, u[i]);
  }
  const double u_bg = umax / s.energy_contrast;
  for (std::size_t i = 0; i < p.size(); ++i) u[i] += u_bg;
  snap.header.box_size = {1, 1, 1};
  snap.header.periodic = true;
  snap.header.dimension = 3;
  snap.parameters = {{"icgen:problem", "sedov"},
                     {"icgen:lattice", lattice_name(s.lattice)},
                     {"icgen:energy", std::to_string(s.energy)},
                     {"icgen:u_background", std::to_string(u_bg)}};
  return snap;
}

// ---- Noh -----------------------------------------------------------------------------------
NohSpec noh_spec_for_particles(std::size_t total, LatticeKind lattice_kind) {
  NohSpec s;
  s.lattice = lattice_kind;
  // The sphere holds pi/6 of the cube's particles.
  const double per_cell = lattice_kind == LatticeKind::fcc ? 4.0 : 1.0;
  const double n = std::cbrt(static_cast<double>(total) / (per_cell * std::acos(-1.0) / 6.0));
  s.n_side = std::max<std::size_t>(2, 2 * static_cast<std::size_t>(std::lround(n / 2.0)));
  return s;
}

io::Snapshot make_noh(const NohSpec& s) {
  if (s.n_side < 2) throw InputError("noh", "n_side must be >= 2");
  const double a = 2.0 / static_cast<double>(s.n_side);
  const LatticeSpec ls{{-1, -1, -1}, {s.n_side, s.n_side, s.n_side}, a};
  Points pts;
  for (const auto& q : lattice(s.lattice, ls))
    if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] <= 1.0) pts.push_back(q);
  io::Snapshot snap;
  snap.particles = make_particles(pts);
  auto& p = snap.particles;
  const double nd = number_density(s.lattice, ls);
  const double m = s.rho0 / nd;
  const double h0 = s.eta * std::cbrt(1.0 / nd);
  const double u0 = s.p0 / ((s.gamma - 1) * s.rho0);
  const auto x = std::as_const(p).vec(Field::position);
  auto v = p.vec(Field::velocity);
  auto mass = p.real(Field::mass);
  auto h = p.real(Field::smoothing_length);
  auto u = p.real(Field::internal_energy);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::sqrt(x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i]);
    const double f = r > 0 ? -s.speed / r : 0.0;
    v.x[i] = f * x.x[i];
    v.y[i] = f * x.y[i];
    v.z[i] = f * x.z[i];
    mass[i] = m;
    h[i] = h0;
    u[i] = u0;
  }
  snap.header.box_size = {2, 2, 2};
  snap.header.periodic = false;
  snap.header.dimension = 3;
  snap.parameters = {{"icgen:problem", "noh"}, {"icgen:lattice", lattice_name(s.lattice)}};
  return snap;
}

// ---- random cloud ------------------------------------------------------------------------
io::Snapshot make_random_cloud(const RandomCloudSpec& s) {
  if (s.particles == 0) throw InputError("cloud", "particles must be > 0");
  std::mt19937_64 g(s.seed);
  Points pts;
  pts.reserve(s.particles);
  while (pts.size() < s.particles) {
    const double x = 2 * uniform(g) - 1, y = 2 * uniform(g) - 1, z = 2 * uniform(g) - 1;
    if (x * x + y * y + z * z <= 1) pts.push_back({s.radius * x, s.radius * y, s.radius * z});
  }
  io::Snapshot snap;
  snap.particles = make_particles(pts);
  auto& p = snap.particles;
  auto v = p.vec(Field::velocity);
  auto mass = p.real(Field::mass);
  auto h = p.real(Field::smoothing_length);
  auto u = p.real(Field::internal_energy);
  const double n = static_cast<double>(s.particles);
  const double volume = 4.0 / 3.0 * std::acos(-1.0) * s.radius * s.radius * s.radius;
  const double m_mean = s.mass / n;
  double total = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mass[i] = m_mean * (0.5 + uniform(g));
    total += mass[i];
    v.x[i] = s.speed * (2 * uniform(g) - 1);
    v.y[i] = s.speed * (2 * uniform(g) - 1);
    v.z[i] = s.speed * (2 * uniform(g) - 1);
    u[i] = s.u * (0.5 + uniform(g));
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    mass[i] *= s.mass / total;
    h[i] = s.eta * std::cbrt(volume / n);
  }
  snap.header.box_size = {2 * s.radius, 2 * s.radius, 2 * s.radius};
  snap.header.periodic = false;
  snap.header.dimension = 3;
  snap.parameters = {{"icgen:problem", "random_cloud"}, {"icgen:seed", std::to_string(s.seed)}};
  return snap;
}

}  // namespace sph::icgen
