// Numerical trouble names its cause (issue 25, item 12): a particle moving faster than light
// (its speed's square overflows) makes the pair forces of all its neighbours NaN; the message
// must name that particle and its speed, not the first neighbour in memory order whose
// acceleration came out NaN.
#include <gtest/gtest.h>

#include <string>

#include "sph/core/error.hpp"
#include "sph/icgen/test_problems.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/scene/scene.hpp"

namespace {

const char* kScene = R"([run]
t_end = 0.1
dimension = 1
checkpoint_every = 0
[box]
periodic = [2.0, 0, 0]
[hydro]
kernel = "cubic_spline"
eta = 1.2348
[artificial_viscosity]
[materials.0]
gamma = 1.4
)";

std::string failure_with_speed(double speed, std::size_t& culprit_id) {
  const sph::scene::Scene scene = sph::scene::parse_scene(kScene, "scene.toml", ".");
  sph::icgen::SodSpec spec;
  spec.dimension = 1;
  spec.resolution = 200;
  sph::io::Snapshot ic = sph::icgen::make_sod(spec);
  // The culprit is the last particle in memory: every neighbour before it meets its NaN first.
  const std::size_t k = ic.particles.size() - 1;
  ic.particles.vec(sph::Field::velocity).x[k] = speed;
  culprit_id = static_cast<std::size_t>(ic.particles.integer(sph::Field::particle_id)[k]);
  sph::integrator::RunOptions opt;
  opt.progress = false;
  opt.write_files = false;
  try {
    sph::integrator::run_scene(scene, ic, opt);
  } catch (const sph::NumericalError& e) {
    return e.what();
  }
  return "";
}

TEST(LoudTroubleBlame, NamesTheParticleFasterThanLight) {
  std::size_t id = 0;
  const std::string m = failure_with_speed(1e200, id);
  ASSERT_FALSE(m.empty()) << "the run did not stop";
  EXPECT_NE(m.find("particle ID " + std::to_string(id) + " "), std::string::npos) << m;
  EXPECT_NE(m.find("speed 1e+200 m/s, above the speed of light"), std::string::npos) << m;
  EXPECT_NE(m.find("at step 0"), std::string::npos) << m;
}

}  // namespace
