#include "sph/eos/sesame_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "sph/core/error.hpp"
#include "sph/io/atomic_file.hpp"

namespace sph::eos {

namespace {

// A stream of whitespace-separated tokens that remembers the line each came from, so that
// errors can say "line N".
class TokenReader {
 public:
  explicit TokenReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw InputError(path, "cannot open the EOS table file");
  }

  // Lines of the current data line (after skipping '#' headers); -1 at end of file.
  bool next_line_tokens(std::vector<std::string>& tokens) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos) continue;
      if (line[first] == '#') continue;
      std::istringstream ss(line);
      tokens.clear();
      for (std::string t; ss >> t;) tokens.push_back(t);
      return true;
    }
    return false;
  }

  std::string next_token(const std::string& what) {
    while (pos_ >= tokens_.size()) {
      pos_ = 0;
      if (!next_line_tokens(tokens_))
        throw InputError(path_, "file ends (after line " + std::to_string(line_no_) +
                                    ") before " + what + ": the table is truncated");
    }
    return tokens_[pos_++];
  }

  double next_double(const std::string& what) {
    const std::string t = next_token(what);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0')
      throw InputError(path_, "line " + std::to_string(line_no_) + ": " + what +
                                  ": expected a number, found '" + t + "'");
    return v;
  }

  long next_long(const std::string& what) {
    const std::string t = next_token(what);
    char* end = nullptr;
    const long v = std::strtol(t.c_str(), &end, 10);
    if (end == t.c_str() || *end != '\0')
      throw InputError(path_, "line " + std::to_string(line_no_) + ": " + what +
                                  ": expected an integer, found '" + t + "'");
    return v;
  }

  // Peek at the first data line to tell a version line (one token) from the sizes (two).
  std::size_t first_line_token_count() {
    if (!next_line_tokens(tokens_)) throw InputError(path_, "no data after the header lines");
    pos_ = 0;
    return tokens_.size();
  }

  int line() const { return line_no_; }

 private:
  std::string path_;
  std::ifstream in_;
  int line_no_ = 0;
  std::vector<std::string> tokens_;
  std::size_t pos_ = 0;
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Index i and weight w of x in an increasing array a[0..n-1], clamped to [0, 1] at the ends.
inline void locate(const double* a, int n, double x, int& i, double& w) {
  if (!(x > a[0])) {  // also NaN and -inf
    i = 0;
    w = 0.0;
    return;
  }
  if (x >= a[n - 1]) {
    i = n - 2;
    w = 1.0;
    return;
  }
  i = static_cast<int>(std::upper_bound(a, a + n, x) - a) - 1;
  const double d = a[i + 1] - a[i];
  w = d > 0 ? (x - a[i]) / d : 0.0;
}

}  // namespace

SesameTable read_sesame_table(const std::string& path) {
  TokenReader r(path);
  SesameTable t;
  t.path = path;
  if (r.first_line_token_count() == 1) t.version_date = r.next_long("version_date (YYYYMMDD)");
  const long n_rho = r.next_long("num_rho");
  const long n_T = r.next_long("num_T");
  const int size_line = r.line();
  if (n_rho < 2 || n_T < 2 || n_rho > 100000 || n_T > 100000 || n_rho * n_T > 50000000)
    throw InputError(path, "line " + std::to_string(size_line) + ": num_rho = " +
                               std::to_string(n_rho) + ", num_T = " + std::to_string(n_T) +
                               ": need 2 to 100000 each");
  std::vector<double> rho(static_cast<std::size_t>(n_rho)), T(static_cast<std::size_t>(n_T));
  for (long i = 0; i < n_rho; ++i) {
    rho[static_cast<std::size_t>(i)] = r.next_double("density rho[" + std::to_string(i) + "]");
    const double v = rho[static_cast<std::size_t>(i)];
    if (!std::isfinite(v) || (i > 0 && !(v > rho[static_cast<std::size_t>(i - 1)])))
      throw InputError(path, "line " + std::to_string(r.line()) + ": density rho[" +
                                 std::to_string(i) + "] = " + num(v) +
                                 ": densities must be finite and strictly increasing");
  }
  for (long j = 0; j < n_T; ++j) {
    T[static_cast<std::size_t>(j)] = r.next_double("temperature T[" + std::to_string(j) + "]");
    const double v = T[static_cast<std::size_t>(j)];
    if (!std::isfinite(v) || (j > 0 && !(v > T[static_cast<std::size_t>(j - 1)])))
      throw InputError(path, "line " + std::to_string(r.line()) + ": temperature T[" +
                                 std::to_string(j) + "] = " + num(v) +
                                 ": temperatures must be finite and strictly increasing");
  }
  // Drop a first density / temperature that is not positive (SWIFT's rho = 0, T = 0 rows).
  const int skip_rho = rho[0] > 0 ? 0 : 1;
  const int skip_T = T[0] > 0 ? 0 : 1;
  if (n_rho - skip_rho < 2 || n_T - skip_T < 2)
    throw InputError(path, "fewer than 2 positive densities or temperatures");
  t.num_rho = static_cast<int>(n_rho) - skip_rho;
  t.num_T = static_cast<int>(n_T) - skip_T;
  for (int i = 0; i < t.num_rho; ++i)
    t.log_rho.push_back(std::log(rho[static_cast<std::size_t>(i + skip_rho)]));
  t.T.assign(T.begin() + skip_T, T.end());
  const auto cells = static_cast<std::size_t>(t.num_rho) * static_cast<std::size_t>(t.num_T);
  t.u.resize(cells);
  t.P.resize(cells);
  t.c.resize(cells);
  t.s.resize(cells);

  for (long j = 0; j < n_T; ++j) {
    for (long i = 0; i < n_rho; ++i) {
      const std::string entry = "entry (i_rho " + std::to_string(i) + ", i_T " + std::to_string(j) + ")";
      const double u = r.next_double(entry + " u");
      const double P = r.next_double(entry + " P");
      const double c = r.next_double(entry + " c");
      const double s = r.next_double(entry + " s");
      if (i < skip_rho || j < skip_T) continue;
      const auto k = static_cast<std::size_t>(i - skip_rho) * static_cast<std::size_t>(t.num_T) +
                     static_cast<std::size_t>(j - skip_T);
      const std::string at = "line " + std::to_string(r.line()) + ": " + entry + " (rho = " +
                             num(rho[static_cast<std::size_t>(i)]) + " kg/m^3, T = " +
                             num(T[static_cast<std::size_t>(j)]) + " K): ";
      if (!std::isfinite(u) || !std::isfinite(P) || !std::isfinite(c) || !std::isfinite(s))
        throw InputError(path, at + "non-finite value (u = " + num(u) + ", P = " + num(P) +
                                   ", c = " + num(c) + ", s = " + num(s) + ")");
      if (c < 0)
        throw InputError(path, at + "sound speed c = " + num(c) +
                                   " is negative (c^2 < 0: thermodynamically unstable entry)");
      t.u[k] = u;
      t.P[k] = P;
      t.c[k] = c;
      t.s[k] = s;
    }
  }
  // Anything left over means the sizes do not match the data.
  {
    std::string extra;
    bool more = false;
    try {
      extra = r.next_token("");
      more = true;
    } catch (const InputError&) {
    }
    if (more)
      throw InputError(path, "line " + std::to_string(r.line()) + ": unexpected value '" + extra +
                                 "' after the " + std::to_string(n_rho * n_T) +
                                 " entries that num_rho x num_T announce");
  }

  // u non-decreasing in T along each density (SWIFT's prepare_table_SESAME), then ln u.
  t.log_u.resize(cells);
  double u_tiny = 0;
  for (double v : t.u)
    if (v > 0 && (u_tiny == 0 || v < u_tiny)) u_tiny = v;
  u_tiny = u_tiny > 0 ? 1e-3 * u_tiny : 1e-300;
  for (int i = 0; i < t.num_rho; ++i) {
    double* col = t.u.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(t.num_T);
    for (int j = t.num_T - 1; j > 0; --j)
      if (col[j - 1] > col[j]) col[j - 1] = col[j];
    for (int j = 0; j < t.num_T; ++j) {
      const auto k = static_cast<std::size_t>(i) * static_cast<std::size_t>(t.num_T) + static_cast<std::size_t>(j);
      t.log_u[k] = std::log(std::max(t.u[k], u_tiny));
    }
  }
  return t;
}

namespace {
// The bilinear stencil of (rho, u): cells a, a+1 in the lower density's column and b, b+1 in
// the upper one, with weights.
struct Stencil {
  std::size_t a, b;
  int j1, j2;
  double w, w1, w2;
};
inline Stencil stencil(const SesameTable& t, double rho, double u_q) {
  Stencil st;
  int i;
  locate(t.log_rho.data(), t.num_rho, std::log(rho), i, st.w);
  const double lu = u_q > 0 ? std::log(u_q) : -INFINITY;
  const std::size_t k1 = static_cast<std::size_t>(i) * static_cast<std::size_t>(t.num_T);
  const std::size_t k2 = k1 + static_cast<std::size_t>(t.num_T);
  locate(t.log_u.data() + k1, t.num_T, lu, st.j1, st.w1);
  locate(t.log_u.data() + k2, t.num_T, lu, st.j2, st.w2);
  st.a = k1 + static_cast<std::size_t>(st.j1);
  st.b = k2 + static_cast<std::size_t>(st.j2);
  return st;
}
inline double mix(const Stencil& s, const double* f) {
  return (1 - s.w) * ((1 - s.w1) * f[s.a] + s.w1 * f[s.a + 1]) +
         s.w * ((1 - s.w2) * f[s.b] + s.w2 * f[s.b + 1]);
}
}  // namespace

SesameTable::Values SesameTable::interpolate(double rho, double u_q) const {
  const Stencil st = stencil(*this, rho, u_q);
  const auto j1 = static_cast<std::size_t>(st.j1), j2 = static_cast<std::size_t>(st.j2);
  const double Tq = (1 - st.w) * ((1 - st.w1) * T[j1] + st.w1 * T[j1 + 1]) +
                    st.w * ((1 - st.w2) * T[j2] + st.w2 * T[j2 + 1]);
  return {mix(st, P.data()), mix(st, c.data()), Tq, mix(st, s.data())};
}

void SesameTable::pressure_sound_speed(double rho, double u_q, double& P_out, double& c_out) const {
  const Stencil st = stencil(*this, rho, u_q);
  P_out = mix(st, P.data());
  c_out = mix(st, c.data());
}

bool SesameTable::in_table(double rho, double u_q) const {
  const double x = std::log(rho);
  if (!(x >= log_rho.front() && x <= log_rho.back()) || !(u_q > 0)) return false;
  int i;
  double w;
  locate(log_rho.data(), num_rho, x, i, w);
  const double lu = std::log(u_q);
  for (int k : {i, i + 1}) {
    const double* col = log_u.data() + static_cast<std::size_t>(k) * static_cast<std::size_t>(num_T);
    if (lu < col[0] || lu > col[num_T - 1]) return false;
  }
  return true;
}

double SesameTable::internal_energy(double rho, double T_K) const {
  int i, j;
  double w, wt;
  locate(log_rho.data(), num_rho, std::log(rho), i, w);
  locate(T.data(), num_T, T_K, j, wt);
  const std::size_t a = static_cast<std::size_t>(i) * static_cast<std::size_t>(num_T) + static_cast<std::size_t>(j);
  const std::size_t b = a + static_cast<std::size_t>(num_T);
  return (1 - w) * ((1 - wt) * u[a] + wt * u[a + 1]) + w * ((1 - wt) * u[b] + wt * u[b + 1]);
}

void SesameTable::u_range(double rho, double& u_lo, double& u_hi) const {
  int i;
  double w;
  locate(log_rho.data(), num_rho, std::log(rho), i, w);
  const std::size_t a = static_cast<std::size_t>(i) * static_cast<std::size_t>(num_T);
  const std::size_t b = a + static_cast<std::size_t>(num_T);
  u_lo = std::exp(std::max(log_u[a], log_u[b]));
  u_hi = std::exp(std::min(log_u[a + static_cast<std::size_t>(num_T) - 1], log_u[b + static_cast<std::size_t>(num_T) - 1]));
}

double SesameTable::rho_min() const { return std::exp(log_rho.front()); }
double SesameTable::rho_max() const { return std::exp(log_rho.back()); }
bool SesameTable::has_entropy() const {
  return std::any_of(s.begin(), s.end(), [](double v) { return v != 0.0; });
}

void write_sesame_table(const std::string& path, const std::string& material_name,
                        const std::vector<double>& rho, const std::vector<double>& T,
                        const std::vector<double>& u, const std::vector<double>& P,
                        const std::vector<double>& c, const std::vector<double>& s,
                        long version_date) {
  const std::size_t nr = rho.size(), nt = T.size();
  if (u.size() != nr * nt || P.size() != nr * nt || c.size() != nr * nt || s.size() != nr * nt)
    throw InputError(path, "write_sesame_table: array sizes do not match num_rho x num_T");
  std::ostringstream f;
  f << "# Material " << material_name << "\n"
    << "# version_date                                                (YYYYMMDD)\n"
    << "# num_rho  num_T\n"
    << "# rho[0]   rho[1]  ...  rho[num_rho-1]                        (kg/m^3)\n"
    << "# T[0]     T[1]    ...  T[num_T-1]                            (K)\n"
    << "# u[0, 0]                 P[0, 0]     c[0, 0]     s[0, 0]     (J/kg, Pa, m/s, J/K/kg)\n"
    << "# u[1, 0]                 ...         ...         ...\n"
    << "# ...                     ...         ...         ...\n"
    << "# u[num_rho-1, 0]         ...         ...         ...\n"
    << "# u[0, 1]                 ...         ...         ...\n"
    << "# ...                     ...         ...         ...\n"
    << "# u[num_rho-1, num_T-1]   ...         ...         s[num_rho-1, num_T-1]\n";
  f << version_date << "\n" << nr << " " << nt << "\n";
  char buf[128];
  for (double v : rho) {
    std::snprintf(buf, sizeof buf, "%.15e ", v);
    f << buf;
  }
  f << "\n";
  for (double v : T) {
    std::snprintf(buf, sizeof buf, "%.15e ", v);
    f << buf;
  }
  f << "\n";
  for (std::size_t j = 0; j < nt; ++j)
    for (std::size_t i = 0; i < nr; ++i) {
      const std::size_t k = i * nt + j;
      std::snprintf(buf, sizeof buf, "%.15e %.15e %.15e %.15e\n", u[k], P[k], c[k], s[k]);
      f << buf;
    }
  io::write_file_atomically(path, f.str());
}

}  // namespace sph::eos
