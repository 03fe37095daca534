// Tabulated (SESAME-style) EOS: tables generated here from analytic EOS, written in SWIFT's
// format, read back; interpolation error order; out-of-table clamping; corrupt files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/eos/materials.hpp"
#include "sph/eos/sesame_table.hpp"

namespace fs = std::filesystem;
using sph::eos::SesameTable;

namespace {

fs::path tmp_dir() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("sph_eos_table_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

std::vector<double> logspace(double a, double b, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = a * std::pow(b / a, double(i) / (n - 1));
  return v;
}

// Ideal gas with a cold term, written from the definitions: u = c_v T + k rho (so each density
// has its own u column), P = (gamma - 1) rho c_v T, c^2 = gamma P / rho, s = c_v ln T - R ln rho.
constexpr double kGamma = 1.4, kCv = 700.0, kK = 50.0;
double true_P(double rho, double u) { return (kGamma - 1) * rho * (u - kK * rho); }

std::string write_gas_table(int n, const std::string& name) {
  const auto rho = logspace(1.0, 1000.0, n), T = logspace(100.0, 1e5, n);
  std::vector<double> u, P, c, s;
  for (double r : rho)
    for (double t : T) {
      u.push_back(kCv * t + kK * r);
      P.push_back((kGamma - 1) * r * kCv * t);
      c.push_back(std::sqrt(kGamma * (kGamma - 1) * kCv * t));
      s.push_back(kCv * std::log(t) - (kGamma - 1) * kCv * std::log(r));
    }
  const std::string path = (tmp_dir() / name).string();
  sph::eos::write_sesame_table(path, "test_gas", rho, T, u, P, c, s);
  return path;
}

// Max relative error of P and T at fixed random points well inside the table.
void max_errors(const SesameTable& t, double& eP, double& eT) {
  std::mt19937 gen(12345);
  std::uniform_real_distribution<double> lr(std::log(2.0), std::log(500.0)), lt(std::log(200.0), std::log(5e4));
  eP = eT = 0;
  for (int k = 0; k < 2000; ++k) {
    const double rho = std::exp(lr(gen)), T = std::exp(lt(gen));
    const double u = kCv * T + kK * rho;
    const auto v = t.interpolate(rho, u);
    eP = std::fmax(eP, std::fabs(v.P / true_P(rho, u) - 1));
    eT = std::fmax(eT, std::fabs(v.T / T - 1));
  }
}

std::string read_all(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
void write_all(const std::string& p, const std::string& s) { std::ofstream(p) << s; }

std::string error_of(const std::string& path) {
  try {
    sph::eos::read_sesame_table(path);
  } catch (const sph::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Written values come back (15 significant digits in the file): 1e-13 relative at the nodes.
TEST(EosTable, RoundTripAtNodes) {
  const auto t = sph::eos::read_sesame_table(write_gas_table(12, "nodes.txt"));
  EXPECT_EQ(t.num_rho, 12);
  EXPECT_EQ(t.num_T, 12);
  EXPECT_EQ(t.version_date, 20220714);
  const auto rho = logspace(1.0, 1000.0, 12), T = logspace(100.0, 1e5, 12);
  for (int i : {1, 5, 10})
    for (int j : {2, 7, 11}) {
      const double r = rho[std::size_t(i)], tt = T[std::size_t(j)], u = kCv * tt + kK * r;
      const auto v = t.interpolate(r, u);
      EXPECT_NEAR(v.P, true_P(r, u), 1e-12 * true_P(r, u));
      EXPECT_NEAR(v.T, tt, 1e-12 * tt);
    }
}

// Bilinear interpolation in (ln rho, ln u) is second order in the grid step: doubling the
// points should divide the error by ~4. Observed order required within 2 +- 0.3 for each
// refinement (the error is h^2-dominated; 0.3 allows the pre-asymptotic drift).
TEST(EosTable, InterpolationErrorFallsAtSecondOrder) {
  std::vector<double> eP, eT;
  for (int n : {11, 21, 41, 81}) {
    double p, t;
    max_errors(sph::eos::read_sesame_table(write_gas_table(n, "order_" + std::to_string(n) + ".txt")), p, t);
    eP.push_back(p);
    eT.push_back(t);
  }
  for (std::size_t k = 0; k + 1 < eP.size(); ++k) {
    const double order_P = std::log2(eP[k] / eP[k + 1]), order_T = std::log2(eT[k] / eT[k + 1]);
    EXPECT_NEAR(order_P, 2.0, 0.3) << "errors " << eP[k] << " -> " << eP[k + 1];
    EXPECT_NEAR(order_T, 2.0, 0.3) << "errors " << eT[k] << " -> " << eT[k + 1];
  }
  // h = ln(1000)/80 per axis: bilinear error ~ (h_x^2 + h_y^2)/8 ~ 2e-3 here.
  EXPECT_LT(eP.back(), 3e-3);
}

// Same with a table generated from Tillotson granite in its compressed region (smooth there):
// u = u_cold(rho) + c_v T, P and c from the library's Tillotson; order 2 +- 0.3. Queries keep
// T >= 500 K above the table's 1 K: closer to the cold curve a query falls below the
// neighbouring density's coldest entry (u_cold rises by ~1e5 J/kg per cell) and is clamped,
// which is first order (as in SWIFT).
TEST(EosTable, TillotsonTableSecondOrder) {
  const auto mats = sph::eos::Materials::with_builtins();
  std::vector<double> err;
  for (int n : {41, 81, 161}) {
    const auto rho = logspace(2680.0, 2.2 * 2680.0, n), T = logspace(1.0, 1e4, n);
    std::vector<double> u, P, c, s;
    for (double r : rho)
      for (double t : T) {
        const double uu = mats.internal_energy(101, r, t);
        const auto st = mats.state(101, r, uu);
        u.push_back(uu);
        P.push_back(st.P);
        c.push_back(st.c);
        s.push_back(0.0);
      }
    const std::string path = (tmp_dir() / ("til_" + std::to_string(n) + ".txt")).string();
    sph::eos::write_sesame_table(path, "granite", rho, T, u, P, c, s);
    const auto t = sph::eos::read_sesame_table(path);
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> fr(1.05, 2.0), lt(std::log(500.0), std::log(5000.0));
    double e = 0;
    for (int k = 0; k < 1000; ++k) {
      const double r = 2680 * fr(gen), uu = mats.internal_energy(101, r, std::exp(lt(gen)));
      e = std::fmax(e, std::fabs(t.interpolate(r, uu).P / mats.pressure(101, r, uu) - 1));
    }
    err.push_back(e);
  }
  for (std::size_t k = 0; k + 1 < err.size(); ++k)
    EXPECT_NEAR(std::log2(err[k] / err[k + 1]), 2.0, 0.3) << err[k] << " -> " << err[k + 1];
}

// Out of the table: clamped to the edge (documented in sesame_table.hpp), finite, flagged.
TEST(EosTable, OutOfTableIsClampedAndFlagged) {
  const auto t = sph::eos::read_sesame_table(write_gas_table(11, "edge.txt"));
  const double u_mid = kCv * 3000 + kK * 1000;
  const auto above = t.interpolate(5000.0, u_mid), at = t.interpolate(1000.0, u_mid);
  EXPECT_EQ(above.P, at.P);
  EXPECT_EQ(above.c, at.c);
  EXPECT_FALSE(t.in_table(5000.0, u_mid));
  EXPECT_TRUE(t.in_table(500.0, u_mid));
  const double u_max = kCv * 1e5 + kK * 1000;  // above every column
  EXPECT_EQ(t.interpolate(10.0, 10 * u_max).P, t.interpolate(10.0, u_max).P);
  const auto cold = t.interpolate(10.0, 0.0);  // u <= 0: the coldest state of the column
  EXPECT_TRUE(std::isfinite(cold.P));
  EXPECT_NEAR(cold.T, 100.0, 1e-9);
}

// Corrupt, truncated and unphysical files: InputError naming the file, line and value.
TEST(EosTable, BadFilesGiveClearErrors) {
  const std::string good = read_all(write_gas_table(5, "good.txt"));
  const std::string dir = tmp_dir().string();

  EXPECT_NE(error_of(dir + "/missing.txt").find("cannot open"), std::string::npos);

  const std::string trunc = dir + "/trunc.txt";
  std::size_t cut = good.size() - 1;
  for (int k = 0; k < 3; ++k) cut = good.rfind('\n', cut - 1);
  write_all(trunc, good.substr(0, cut + 1));  // the last three entry lines missing
  std::string e = error_of(trunc);
  EXPECT_NE(e.find("trunc.txt"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;

  // A word instead of a number in the entries.
  std::string bad = good;
  const auto pos = bad.rfind('\n', bad.size() - 2);
  bad.replace(pos + 1, 5, "abcde");
  write_all(dir + "/word.txt", bad);
  e = error_of(dir + "/word.txt");
  EXPECT_NE(e.find("line"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;

  // NaN and negative sound speed in one entry (the ANEOS failure modes).
  const auto rho = logspace(1, 10, 3), T = logspace(100, 1000, 3);
  std::vector<double> u(9), P(9), c(9, 300.0), s(9, 1.0);
  for (std::size_t k = 0; k < 9; ++k) {
    u[k] = 1e5 * double(1 + k % 3);
    P[k] = 1e5;
  }
  c[4] = std::nan("");
  sph::eos::write_sesame_table(dir + "/nan.txt", "bad", rho, T, u, P, c, s);
  e = error_of(dir + "/nan.txt");
  EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
  EXPECT_NE(e.find("i_rho 1, i_T 1"), std::string::npos) << e;
  c[4] = -5.0;
  sph::eos::write_sesame_table(dir + "/negc.txt", "bad", rho, T, u, P, c, s);
  e = error_of(dir + "/negc.txt");
  EXPECT_NE(e.find("negative"), std::string::npos) << e;
  EXPECT_NE(e.find("line 21"), std::string::npos) << e;  // 12 header + 4 + entry 5

  // Extra values after the announced entries.
  write_all(dir + "/extra.txt", good + "1 2 3 4\n");
  EXPECT_NE(error_of(dir + "/extra.txt").find("unexpected value"), std::string::npos);
}

// A table material through Materials: state(), temperature(), entropy, adiabat, density.
TEST(EosTable, ThroughMaterials) {
  auto mats = sph::eos::Materials::with_builtins();
  const std::string path = write_gas_table(81, "mat.txt");
  mats.configure(400, {{"table", fs::path(path).filename().string()}}, "test scene", tmp_dir());
  const double rho = 30, T = 2000, u = kCv * T + kK * rho;
  EXPECT_NEAR(mats.state(400, rho, u).P, true_P(rho, u), 2e-3 * true_P(rho, u));
  EXPECT_NEAR(mats.temperature(400, rho, u), T, 2e-3 * T);
  EXPECT_NEAR(mats.internal_energy(400, rho, T), u, 2e-3 * u);
  const double s_true = kCv * std::log(T) - (kGamma - 1) * kCv * std::log(rho);
  EXPECT_NEAR(mats.entropy(400, rho, u), s_true, 2e-3 * std::fabs(s_true));
  // Adiabat by entropy: T rho^(1-gamma) constant for this gas.
  const double u2 = mats.internal_energy_on_adiabat(400, rho, u, 2 * rho);
  const double T2 = T * std::pow(2.0, kGamma - 1);
  EXPECT_NEAR(u2, kCv * T2 + kK * 2 * rho, 3e-3 * u2);
  const double P = true_P(rho, u);
  EXPECT_NEAR(mats.density(400, P, T), rho, 3e-3 * rho);
}
