// Checkpoints (integrator/checkpoint.hpp): the run state round-trips exactly (hex floats), every
// allocated field is kept (internal ones and the symmetric tensor kind included), and a
// checkpoint without a run-state key is refused naming the key.
#include "sph/integrator/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "sph/core/error.hpp"
#include "sph/io/snapshot.hpp"
#include "support/particles_fixture.hpp"
#include "support/temp_dir.hpp"

namespace sph::integrator {
namespace {

RunState odd_state() {
  RunState s;
  s.step = 123456789;
  s.time = std::nextafter(1.0 / 3.0, 1.0);  // not a short decimal
  s.next_snapshot_time = 600.0 + 1e-13;
  s.snapshot_index = 17;
  s.initial.kinetic = 1.2345678901234567e31;
  s.initial.internal = std::nextafter(2.0, 0.0);
  s.initial.potential = -3.0e32 / 7.0;
  s.initial.momentum = {1.0 / 7.0, -2.0 / 9.0, 3.0e20 / 11.0};
  s.initial.angular_momentum = {-1e30 / 13.0, 0.0, 5e-300};
  s.initial.momentum_scale = 4.0 / 17.0;
  s.gravity_time_step = std::numeric_limits<double>::infinity();
  return s;
}

TEST(Checkpoint, RunStateAndEveryFieldRoundTripExactly) {
  test::TempDir dir;
  Particles p = test::random_particles(50);
  p.require(Field::velocity_half);      // internal: never in snapshots
  p.require(Field::deviatoric_stress);  // a symmetric tensor
  for (int c = 0; c < 6; ++c)
    for (std::size_t i = 0; i < p.size(); ++i)
      p.component(Field::deviatoric_stress, c)[i] = 1e8 * (c + 1) + static_cast<double>(i) / 3;
  const Particles before = p;
  const RunState s = odd_state();
  io::SnapshotHeader h;
  write_checkpoint(dir.file("checkpoint.h5"), h, {{"run:x", "1"}}, s, p);
  // p is unchanged by the write (moved out and back).
  ASSERT_EQ(p.fields(), before.fields());
  io::ReadOptions ro;
  ro.required = {Field::position};
  const io::Snapshot back = io::read_snapshot(dir.file("checkpoint.h5"), ro);
  EXPECT_EQ(back.particles.fields(), before.fields());
  for (Field f : before.fields()) {
    if (info(f).kind == FieldKind::integer) {
      for (std::size_t i = 0; i < p.size(); ++i)
        EXPECT_EQ(back.particles.integer(f)[i], before.integer(f)[i]);
      continue;
    }
    for (int c = 0; c < component_count(info(f).kind); ++c)
      for (std::size_t i = 0; i < p.size(); ++i)
        EXPECT_EQ(back.particles.component(f, c)[i], before.component(f, c)[i])
            << info(f).name << " component " << c;
  }
  const RunState r = read_run_state(back.parameters, "checkpoint.h5");
  EXPECT_EQ(r.step, s.step);
  EXPECT_EQ(r.time, s.time);
  EXPECT_EQ(r.next_snapshot_time, s.next_snapshot_time);
  EXPECT_EQ(r.snapshot_index, s.snapshot_index);
  EXPECT_EQ(r.initial.kinetic, s.initial.kinetic);
  EXPECT_EQ(r.initial.internal, s.initial.internal);
  EXPECT_EQ(r.initial.potential, s.initial.potential);
  EXPECT_EQ(r.initial.momentum, s.initial.momentum);
  EXPECT_EQ(r.initial.angular_momentum, s.initial.angular_momentum);
  EXPECT_EQ(r.initial.momentum_scale, s.initial.momentum_scale);
  EXPECT_EQ(r.gravity_time_step, s.gravity_time_step);
}

TEST(Checkpoint, MissingRunStateIsNamed) {
  Parameters params{{"checkpoint:step", "3"}, {"checkpoint:time", "0x1p+0"}};
  try {
    read_run_state(params, "out/checkpoint.h5");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("out/checkpoint.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("checkpoint:next_snapshot_time"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sph::integrator
