// Tabulated (SESAME-style) EOS: tables generated here from analytic EOS, written in SWIFT's
// format, read back; interpolation error order; out-of-table clamping; corrupt files.
// The sound speed against an exact one (ideal gas), and a file in SWIFT's published table
// format written here line by line (not by write_sesame_table), with the rho = 0 and T = 0
// rows SWIFT's and WoMa's tables carry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
  for (int i = 0; i < n; ++i)
    v[static_cast<std::size_t>(i)] = a * std::pow(b / a, double(i) / (n - 1));
  return v;
}

// Ideal gas with a cold term, written from the definitions: u = c_v T + k rho (so each density
// has its own u column), P = (gamma - 1) rho c_v T, c^2 = gamma P / rho, s = c_v ln T - R ln rho.
constexpr double kGamma = 1.4, kCv = 700.0, kK = 50.0;
double true_P(double rho, double u) {
  return (kGamma - 1) * rho * (u - kK * rho);
}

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
  std::uniform_real_distribution<double> lr(std::log(2.0), std::log(500.0)),
      lt(std::log(200.0), std::log(5e4));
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
void write_all(const std::string& p, const std::string& s) {
  std::ofstream(p) << s;
}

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
    max_errors(
        sph::eos::read_sesame_table(write_gas_table(n, "order_" + std::to_string(n) + ".txt")), p,
        t);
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
// u = u_cold(rho) + c_v T, P and c from the library's Tillotson; order 2 +- 0.3 for both P and
// the sound speed c against the library's Tillotson c (its own test: eos_tillotson.cpp). Queries
// keep T >= 500 K above the table's 1 K: closer to the cold curve a query falls below the
// neighbouring density's coldest entry (u_cold rises by ~1e5 J/kg per cell) and is clamped,
// which is first order (as in SWIFT).
TEST(EosTable, TillotsonTableSecondOrder) {
  const auto mats = sph::eos::Materials::with_builtins();
  std::vector<double> err, err_c;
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
    double e = 0, ec = 0;
    for (int k = 0; k < 1000; ++k) {
      const double r = 2680 * fr(gen), uu = mats.internal_energy(101, r, std::exp(lt(gen)));
      const auto v = t.interpolate(r, uu);
      e = std::fmax(e, std::fabs(v.P / mats.pressure(101, r, uu) - 1));
      ec = std::fmax(ec, std::fabs(v.c / mats.state(101, r, uu).c - 1));
    }
    err.push_back(e);
    err_c.push_back(ec);
  }
  for (std::size_t k = 0; k + 1 < err.size(); ++k) {
    EXPECT_NEAR(std::log2(err[k] / err[k + 1]), 2.0, 0.3) << err[k] << " -> " << err[k + 1];
    EXPECT_NEAR(std::log2(err_c[k] / err_c[k + 1]), 2.0, 0.3) << err_c[k] << " -> " << err_c[k + 1];
  }
  std::printf(
      "Tillotson granite table: max relative error of P %.3g %.3g %.3g, of c %.3g %.3g %.3g\n",
      err[0], err[1], err[2], err_c[0], err_c[1], err_c[2]);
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

namespace {

// Pure ideal gas (no cold term): u = c_v T, P = (gamma - 1) rho u, c = sqrt(gamma (gamma - 1) u)
// exactly (SWIFT's EoS docs, "Ideal Gas"; the sound speed of a gamma-law gas).
constexpr double kGasGamma = 5.0 / 3.0, kGasCv = 1000.0;
double gas_c(double u) {
  return std::sqrt(kGasGamma * (kGasGamma - 1) * u);
}

// Linear interpolation of f(x) = exp(k x) over a step h: |error| <= h^2/8 max|f''| =
// (k h)^2/8 f(x_hi) <= (k h)^2/8 exp(k h) f(x): the relative bound at any point of the step.
double linear_exp_bound(double k, double h) {
  return (k * h) * (k * h) / 8 * std::exp(k * h);
}

}  // namespace

// The table's sound speed against the exact c = sqrt(gamma (gamma - 1) u) of an ideal gas,
// through the hot path (Materials::state -> pressure_sound_speed) and interpolate(). The u
// weight is linear in ln u (ln u = ln T + const in every column), c = C exp(ln u / 2): relative
// error within linear_exp_bound(1/2, h_T), h_T the grid's step in ln T (5.9e-4 here). The
// columns are identical, so the density weight adds nothing to c. P = (gamma - 1) rho u is
// exp(ln rho) exp(ln u), interpolated linearly in both: for a product g(x) f(y) the bilinear
// error is within e_x + (1 + e_x) e_y of it, e_x = linear_exp_bound(1, h_rho) (1.6e-2 here),
// e_y = linear_exp_bound(1, h_T) (2.4e-3).
TEST(EosTable, SoundSpeedMatchesIdealGasTruth) {
  const int n_rho = 31, n_T = 61;
  const auto rho = logspace(1.0, 1e4, n_rho), T = logspace(10.0, 1e5, n_T);
  std::vector<double> u, P, c, s;
  for (double r : rho)
    for (double t : T) {
      u.push_back(kGasCv * t);
      P.push_back((kGasGamma - 1) * r * kGasCv * t);
      c.push_back(gas_c(kGasCv * t));
      s.push_back(0.0);
    }
  const std::string path = (tmp_dir() / "ideal_c.txt").string();
  sph::eos::write_sesame_table(path, "ideal_gas", rho, T, u, P, c, s);
  auto mats = sph::eos::Materials::with_builtins();
  mats.configure(401, {{"table", "ideal_c.txt"}}, "test scene", tmp_dir());
  const auto table = sph::eos::read_sesame_table(path);
  const double hT = std::log(1e4) / (n_T - 1), hr = std::log(1e4) / (n_rho - 1);
  const double bound_c = linear_exp_bound(0.5, hT), e_rho = linear_exp_bound(1.0, hr);
  const double bound_P = e_rho + (1 + e_rho) * linear_exp_bound(1.0, hT);
  std::mt19937 gen(99);
  std::uniform_real_distribution<double> lr(std::log(1.0), std::log(1e4)),
      lt(std::log(10.0), std::log(1e5));
  double e_c = 0, e_P = 0;
  for (int k = 0; k < 3000; ++k) {
    const double r = std::exp(lr(gen)), uu = kGasCv * std::exp(lt(gen));
    const auto st = mats.state(401, r, uu);
    e_c = std::fmax(e_c, std::fabs(st.c / gas_c(uu) - 1));
    e_P = std::fmax(e_P, std::fabs(st.P / ((kGasGamma - 1) * r * uu) - 1));
    EXPECT_EQ(table.interpolate(r, uu).c, st.c);
  }
  std::printf("ideal-gas table: max relative error c %.3g (bound %.3g), P %.3g (bound %.3g)\n", e_c,
              bound_c, e_P, bound_P);
  EXPECT_LE(e_c, bound_c);
  EXPECT_LE(e_P, bound_P);
  // At the nodes the written values (15 digits) come back: 1e-12.
  for (int j : {0, 17, 60}) {
    const double uu = kGasCv * T[std::size_t(j)];
    EXPECT_NEAR(mats.state(401, rho[7], uu).c, gas_c(uu), 1e-12 * gas_c(uu));
  }
}

namespace {

// A table file in SWIFT's SESAME-style format as SWIFT's documentation publishes it
// (doc/RTD/source/Planetary/equations_of_state.rst, "The format of the data files"; WoMa's
// write_table_SESAME writes the same): 12 header lines (the material name, then 11 describing
// the contents), version_date, "num_rho num_T", the densities (kg/m^3), the temperatures (K),
// then one "u P c s" line per (rho, T) with rho fastest (J/kg, Pa, m/s, J/K/kg). As SWIFT's
// tables, the first density is 0 and the first temperature 0 K (SWIFT skips both); their
// entries carry what such rows hold: zeros at T = 0, and at rho = 0 the gas's u and c with P = 0.
// Numbers as WoMa prints them (%.8e, a trailing space).
std::string write_swift_format_gas(const std::string& name, int n_rho, int n_T) {
  const auto rho_pos = logspace(1.0, 1e4, n_rho - 1), T_pos = logspace(10.0, 1e5, n_T - 1);
  std::vector<double> rho{0.0}, T{0.0};
  rho.insert(rho.end(), rho_pos.begin(), rho_pos.end());
  T.insert(T.end(), T_pos.begin(), T_pos.end());
  const std::string path = (tmp_dir() / name).string();
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, "# Material ideal gas, gamma 5/3 (test)\n");
  const char* lines[] = {
      "# version_date                                                (YYYYMMDD)",
      "# num_rho  num_T",
      "# rho[0]   rho[1]  ...  rho[num_rho-1]                        (kg/m^3)",
      "# T[0]     T[1]    ...  T[num_T-1]                            (K)",
      "# u[0, 0]                 P[0, 0]     c[0, 0]     s[0, 0]     (J/kg, Pa, m/s, J/K/kg)",
      "# u[1, 0]                 ...         ...         ...",
      "# ...                     ...         ...         ...",
      "# u[num_rho-1, 0]         ...         ...         ...",
      "# u[0, 1]                 ...         ...         ...",
      "# ...                     ...         ...         ...",
      "# u[num_rho-1, num_T-1]   ...         ...         s[num_rho-1, num_T-1]"};
  for (const char* l : lines) std::fprintf(f, "%s\n", l);
  std::fprintf(f, "%d \n%d %d \n", 20220714, n_rho, n_T);
  for (double r : rho) std::fprintf(f, "%.8e ", r);
  std::fprintf(f, "\n");
  for (double t : T) std::fprintf(f, "%.8e ", t);
  std::fprintf(f, "\n");
  for (double t : T)
    for (double r : rho) {
      const double uu = kGasCv * t;
      std::fprintf(f, "%.8e %.8e %.8e %.8e \n", uu, (kGasGamma - 1) * r * uu, gas_c(uu),
                   t > 0 && r > 0 ? kGasCv * (std::log(t) - (kGasGamma - 1) * std::log(r)) : 0.0);
    }
  std::fclose(f);
  return path;
}

}  // namespace

// Reading SWIFT's format: the rho = 0 and T = 0 rows are dropped (their u = 0, c = 0 and
// log(0) must not enter the grid), the grid and values come back (9 digits in the file:
// 1e-8 relative at the nodes), and between the nodes P and c keep the bounds derived above;
// below the first positive density or temperature the query is clamped to it (not to the
// dropped rows: P > 0, T = 10 K).
TEST(EosTable, ReadsSwiftFormatWithZeroRows) {
  const int n_rho = 31, n_T = 61;  // with the zero rows
  const std::string path = write_swift_format_gas("swift_format.txt", n_rho, n_T);
  const auto t = sph::eos::read_sesame_table(path);
  EXPECT_EQ(t.version_date, 20220714);
  EXPECT_EQ(t.num_rho, n_rho - 1);
  EXPECT_EQ(t.num_T, n_T - 1);
  EXPECT_NEAR(t.rho_min(), 1.0, 1e-8);
  EXPECT_NEAR(t.rho_max(), 1e4, 1e-8 * 1e4);
  EXPECT_NEAR(t.T.front(), 10.0, 1e-8 * 10);
  const auto rho = logspace(1.0, 1e4, n_rho - 1), T = logspace(10.0, 1e5, n_T - 1);
  for (int i : {0, 11, 29})
    for (int j : {0, 23, 59}) {
      const double r = rho[std::size_t(i)], uu = kGasCv * T[std::size_t(j)];
      const auto v = t.interpolate(r, uu);
      EXPECT_NEAR(v.P, (kGasGamma - 1) * r * uu, 1e-8 * (kGasGamma - 1) * r * uu);
      EXPECT_NEAR(v.c, gas_c(uu), 1e-8 * gas_c(uu));
      EXPECT_NEAR(v.T, T[std::size_t(j)], 1e-8 * T[std::size_t(j)]);
    }
  const double hT = std::log(1e4) / (n_T - 2), hr = std::log(1e4) / (n_rho - 2);
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> lr(0.0, std::log(1e4)), lt(std::log(10.0), std::log(1e5));
  double e_c = 0, e_P = 0;
  for (int k = 0; k < 2000; ++k) {
    const double r = std::exp(lr(gen)), uu = kGasCv * std::exp(lt(gen));
    const auto v = t.interpolate(r, uu);
    e_c = std::fmax(e_c, std::fabs(v.c / gas_c(uu) - 1));
    e_P = std::fmax(e_P, std::fabs(v.P / ((kGasGamma - 1) * r * uu) - 1));
  }
  EXPECT_LE(e_c, linear_exp_bound(0.5, hT) + 1e-8);
  const double e_rho = linear_exp_bound(1.0, hr);
  EXPECT_LE(e_P, e_rho + (1 + e_rho) * linear_exp_bound(1.0, hT) + 1e-8);
  // Below the first positive density / temperature: clamped to them, not to the zero rows.
  const auto low = t.interpolate(0.01, kGasCv * 1000);
  EXPECT_EQ(low.P, t.interpolate(1.0, kGasCv * 1000).P);
  EXPECT_GT(low.P, 0.0);
  const auto cold = t.interpolate(100.0, 1.0);  // u of 1e-3 K
  EXPECT_NEAR(cold.T, 10.0, 1e-8 * 10);
  EXPECT_GT(cold.c, 0.0);
  EXPECT_FALSE(t.in_table(0.01, kGasCv * 1000));
}
