#pragma once
// Bit-for-bit comparison of particle sets and snapshots (reproducibility tests: thread counts,
// resumed runs, an effect that must change nothing): every component of every field of `a`
// compared byte for byte with `b`'s (memcmp: -0 differs from +0, as a changed sum would);
// pools (flaw thresholds) whole, with their lengths.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "sph/core/particles.hpp"
#include "sph/io/snapshot.hpp"

namespace sph::test {

/// Every field of `a` is in `b` with the same bytes; `what` names the comparison in failures.
inline void expect_same_bits(const Particles& a, const Particles& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (Field f : a.fields()) {
    const FieldInfo& fi = info(f);
    ASSERT_TRUE(b.has(f)) << what << ": " << fi.name;
    if (fi.kind == FieldKind::integer) {
      const auto x = a.integer(f), y = b.integer(f);
      EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size_bytes()), 0) << what << ": " << fi.name;
      continue;
    }
    if (fi.kind == FieldKind::pool) {  // the whole pool, referenced or not, and its length
      const auto x = a.pool(f), y = b.pool(f);
      ASSERT_EQ(x.size(), y.size()) << what << ": " << fi.name << " length";
      EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size_bytes()), 0) << what << ": " << fi.name;
      continue;
    }
    for (int c = 0; c < component_count(fi.kind); ++c) {
      const auto x = a.component(f, c), y = b.component(f, c);
      EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size_bytes()), 0)
          << what << ": " << fi.name << " component " << c;
    }
  }
}

/// The two snapshots: the same time, the same fields, the same bytes.
inline void expect_same_bits(const io::Snapshot& a, const io::Snapshot& b,
                             const std::string& what = "snapshot") {
  EXPECT_EQ(std::memcmp(&a.header.time, &b.header.time, sizeof(double)), 0) << what;
  ASSERT_EQ(a.particles.fields(), b.particles.fields()) << what;
  expect_same_bits(a.particles, b.particles, what);
}

}  // namespace sph::test
