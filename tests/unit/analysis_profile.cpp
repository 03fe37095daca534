// analyze profile: a uniform two-material sphere. The shell density must match
// rho0 = 3 M / (4 pi R^3) within 5% in shells holding ~2000 particles (Poisson noise
// 1/sqrt(2000) ~ 2%, so 5% is 2.5 sigma), and the enclosed mass at the last edge is M.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "sph/analysis/radial_profile.hpp"
#include "sph/core/error.hpp"

namespace {

using namespace sph;

TEST(AnalysisProfile, UniformSphere) {
  const std::size_t n = 40000;
  const double M = 1e24, R = 1e6;
  Particles p(n);
  for (Field f : {Field::position, Field::mass, Field::pressure, Field::internal_energy,
                  Field::material_id, Field::density})
    p.require(f);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < n; ++i) {
    double x, y, z;
    do {
      x = u(rng);
      y = u(rng);
      z = u(rng);
    } while (x * x + y * y + z * z >= 1);
    p.vec(Field::position).x[i] = R * x;
    p.vec(Field::position).y[i] = R * y;
    p.vec(Field::position).z[i] = R * z;
    p.real(Field::mass)[i] = M / static_cast<double>(n);
    p.real(Field::pressure)[i] = 5e9;
    p.real(Field::internal_energy)[i] = 2e5;
    // SPH densities 1000 or 3000 by particle parity: each shell's mass-weighted mean is 2000
    // within the parities' imbalance.
    p.real(Field::density)[i] = i % 2 == 0 ? 1000.0 : 3000.0;
    // Iron core inside R/2, granite outside.
    p.integer(Field::material_id)[i] = x * x + y * y + z * z < 0.25 ? 100 : 101;
  }
  analysis::ProfileOptions o;
  o.bins = 10;
  o.r_max = R;
  std::istringstream csv(analysis::radial_profile_csv(p, o, "test"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "r,m_enc,rho,P,T,u,material_id,frac_100,frac_101,rho_sph");
  const double rho0 = 3 * M / (4 * M_PI * R * R * R);
  int row = 0;
  double m_enc = 0;
  while (std::getline(csv, line)) {
    double r, rho, P, T, uu, frac100, frac101, rho_sph;
    int mat;
    char c;
    std::istringstream s(line);
    s >> r >> c >> m_enc >> c >> rho >> c >> P >> c;
    std::string t;
    std::getline(s, t, ',');
    T = t == "nan" ? std::nan("") : std::stod(t);
    s >> uu >> c >> mat >> c >> frac100 >> c >> frac101 >> c >> rho_sph;
    EXPECT_NEAR(r, (row + 0.5) * R / 10, 1e-6 * R);
    if (row >= 3) {  // inner shells hold few particles
      EXPECT_NEAR(rho / rho0, 1.0, 0.05) << "shell " << row;
    }
    EXPECT_EQ(P, 5e9);
    EXPECT_TRUE(std::isnan(T));  // no Temperatures in the snapshot
    EXPECT_EQ(uu, 2e5);
    EXPECT_EQ(mat, row < 5 ? 100 : 101);
    EXPECT_NEAR(frac100 + frac101, 1.0, 1e-9);  // printed to 10 digits
    if (row >= 3) {  // a shell of n particles: parity imbalance ~ 1/sqrt(n) of 1000
      EXPECT_NEAR(rho_sph, 2000.0, 300.0) << "shell " << row;
    }
    ++row;
  }
  EXPECT_EQ(row, 10);
  // The centre of mass is ~R/sqrt(N) off the origin: a few particles fall beyond r_max = R.
  EXPECT_NEAR(m_enc, M, 1e-2 * M);
}

TEST(AnalysisProfile, PotentialCentreNeedsPotentials) {
  Particles p(3);
  p.require(Field::position);
  p.require(Field::mass);
  for (std::size_t i = 0; i < 3; ++i) p.real(Field::mass)[i] = 1;
  analysis::ProfileOptions o;
  o.centre = analysis::ProfileCentre::potential;
  try {
    analysis::radial_profile_csv(p, o, "snap.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("snap.h5"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("Potentials"), std::string::npos);
  }
}

}  // namespace
