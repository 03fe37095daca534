// The static-planet check (relax_static.hpp).
#include "sph/icgen/relax_static.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>
#include <utility>

#include "sph/core/constants.hpp"
#include "sph/core/error.hpp"
#include "sph/icgen/relax.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"

namespace sph::icgen {
namespace {

namespace fs = std::filesystem;

struct Centre {
  double x[3] = {0, 0, 0}, v[3] = {0, 0, 0}, m = 0;
};

Centre centre(const Particles& p) {
  Centre c;
  const auto x = p.vec(Field::position);
  const auto v = p.vec(Field::velocity);
  const auto m = p.real(Field::mass);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      c.x[k] += m[i] * x[k][i];
      c.v[k] += m[i] * v[k][i];
    }
    c.m += m[i];
  }
  for (int k = 0; k < 3; ++k) {
    c.x[k] /= c.m;
    c.v[k] /= c.m;
  }
  return c;
}

double radius_of(const Particles& p, const Centre& c, std::size_t i) {
  const auto x = p.vec(Field::position);
  return std::sqrt(std::pow(x.x[i] - c.x[0], 2) + std::pow(x.y[i] - c.x[1], 2) +
                   std::pow(x.z[i] - c.x[2], 2));
}

}  // namespace

double radius_containing(const Particles& p, double fraction) {
  const Centre c = centre(p);
  const auto m = p.real(Field::mass);
  std::vector<std::pair<double, double>> rm(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) rm[i] = {radius_of(p, c, i), m[i]};
  std::sort(rm.begin(), rm.end());
  double acc = 0;
  for (const auto& [r, mi] : rm) {
    acc += mi;
    if (acc >= fraction * c.m) return r;
  }
  return rm.empty() ? 0.0 : rm.back().first;
}

StaticSample static_sample(const Particles& p, const Profile& profile, double r90_initial) {
  StaticSample s;
  const Centre c = centre(p);
  const auto v = p.vec(Field::velocity);
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) sum += std::pow(v[k][i] - c.v[k], 2);
  const double v_esc = std::sqrt(2 * constants::G * profile.mass / profile.radius);
  s.rms_over_vesc = std::sqrt(sum / static_cast<double>(p.size())) / v_esc;
  s.r90_ratio = r90_initial > 0 ? radius_containing(p, 0.9) / r90_initial : 1.0;
  if (profile.layer_radii.size() >= 2 && p.has(Field::material_id)) {
    const double rb = profile.layer_radii[0];
    const auto mat = p.integer(Field::material_id);
    const std::int64_t inner = profile.material_ids[0], outer = profile.material_ids[1];
    double r_in_max = 0, r_out_min = 1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double r = radius_of(p, c, i);
      if (mat[i] == inner) r_in_max = std::max(r_in_max, r);
      if (mat[i] == outer) r_out_min = std::min(r_out_min, r);
    }
    s.inner_beyond = r_in_max - rb;
    s.outer_inside = rb - r_out_min;
  }
  return s;
}

StaticReport evolve_static(const Particles& body, const Profile& profile, const StaticOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  StaticReport rep;
  const double G = constants::G;
  rep.t_dyn = std::sqrt(std::pow(profile.radius, 3) / (G * profile.mass));
  rep.v_esc = std::sqrt(2 * G * profile.mass / profile.radius);
  rep.boundary_radius = profile.layer_radii.empty() ? 0 : profile.layer_radii[0];
  rep.r90_initial = radius_containing(body, 0.9);

  const BodySceneSpec spec = body_scene_spec(o, "static planet (built-in scene)",
                                             o.duration * rep.t_dyn, o.snapshot_every * rep.t_dyn);
  scene::Scene scene = body_scene(spec);
  scene.run.time_bins = o.time_bins;
  rep.steps = run_body_scene(
      scene, body, profile, o.progress, "static planet", o.work_dir, [&](const io::Snapshot& s) {
        StaticSample x = static_sample(s.particles, profile, rep.r90_initial);
        x.time = s.header.time / rep.t_dyn;
        rep.samples.push_back(x);
        if (x.time > 0) {
          rep.max_rms_over_vesc = std::max(rep.max_rms_over_vesc, x.rms_over_vesc);
          rep.max_r90_deviation = std::max(rep.max_r90_deviation, std::abs(x.r90_ratio - 1));
          rep.max_inner_beyond = std::max(rep.max_inner_beyond, x.inner_beyond);
          rep.max_outer_inside = std::max(rep.max_outer_inside, x.outer_inside);
        }
      });
  rep.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

}  // namespace sph::icgen
