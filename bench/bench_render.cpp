// SPH rendering benchmark (issue 24): `analyze image`'s interpolation (sph/render/sph_map.hpp)
// of a uniform random sphere of n particles (h for ~58 neighbours of Wendland C2) onto a
// square picture that the sphere fills, projection and cross-section, and the figure layout.
// Prints wall seconds per call and particles per second.
// Usage: bench_render [n...] [--pixels P]   (default 100000 1000000, 800 pixels)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "sph/render/figure.hpp"
#include "sph/render/sph_map.hpp"

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes;
  int pixels = 800;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--pixels") == 0 && k + 1 < argc)
      pixels = std::atoi(argv[++k]);
    else
      sizes.push_back(static_cast<std::size_t>(std::atof(argv[k])));
  }
  if (sizes.empty()) sizes = {100000, 1000000};
  const sph::render::ProjectedKernel kernel(sph::kernels::KernelType::wendland_c2);
  std::printf("n\tpixels\tprojection_s\tslice_s\tfigure_s\tprojected_particles_per_s\n");
  for (const std::size_t n : sizes) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> x, y, z, m(n, 1.0 / static_cast<double>(n)), h(n), rho(n, 1.0);
    const double spacing = std::cbrt(4.18879 / static_cast<double>(n));
    while (x.size() < n) {
      const double a = u(rng), b = u(rng), c = u(rng);
      if (a * a + b * b + c * c > 1) continue;
      x.push_back(a);
      y.push_back(b);
      z.push_back(c);
    }
    for (auto& v : h) v = 1.487 * spacing;
    sph::render::MapParticles p{x, y, z, m, h, {}, rho};
    sph::render::View view;
    view.width = 2.2;
    view.pixels_x = view.pixels_y = pixels;
    double t0 = now();
    const auto proj = sph::render::project(p, view, kernel);
    const double t_proj = now() - t0;
    t0 = now();
    const auto cut = sph::render::cross_section(p, view, kernel);
    const double t_slice = now() - t0;
    t0 = now();
    const auto scale =
        sph::render::auto_scale(proj.mass, std::nullopt, sph::render::ColourMapName::viridis);
    sph::render::FigureText text{"Surface density", "kg m^{-2}", "bench", 0.0, view.width};
    const auto figure = sph::render::compose_figure(proj.mass, pixels, pixels, scale, text);
    const double t_fig = now() - t0;
    std::printf("%zu\t%d\t%.3f\t%.3f\t%.3f\t%.3g\n", n, pixels, t_proj, t_slice, t_fig,
                static_cast<double>(n) / t_proj);
    (void)cut;
    (void)figure;
  }
  return 0;
}
