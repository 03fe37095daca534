#pragma once
// The scene's kernel as an image needs it, in dimensionless tables on q = r/H in [0, 1]:
//   value(q)       = C_3 f(q):                          W(r, h) = value(r/H) / H^3
//   column(q)      = C_3 Int f(sqrt(q^2 + s^2)) ds:     Int W dz = column(R/H) / H^2
//                    (the projected kernel of a line of sight at distance R; Price 2007, sec. 4.3)
//   plane_total(q) = 2 pi C_3 Int_q^1 f(t) t dt:        Int_plane W dA = plane_total(|z|/H) / H
//                    (a cross-section at distance z from the particle holds this much of it)
// Integrals by GSL's adaptive quadrature at 8193 nodes, linear between them (relative error
// below 1e-6 away from q = 1, where all three vanish). value and column are tabulated in q^2,
// so that the pixel loops look them up without a square root.
#include <vector>

#include "sph/kernels/kernel_type.hpp"

namespace sph::render {

class ProjectedKernel {
 public:
  explicit ProjectedKernel(kernels::KernelType type);
  kernels::KernelType type() const { return type_; }
  double gamma() const { return gamma_; }  ///< H / h in 3D
  double value(double q) const { return lookup(value_, q * q); }
  double column(double q) const { return lookup(column_, q * q); }
  double plane_total(double q) const { return lookup(plane_total_, q); }
  /// The same at q^2 (q2 >= 0).
  double value_sq(double q2) const { return lookup(value_, q2); }
  double column_sq(double q2) const { return lookup(column_, q2); }

 private:
  static double lookup(const std::vector<double>& table, double t) {
    if (!(t < 1.0)) return 0.0;
    const double x = t * static_cast<double>(table.size() - 1);
    const auto k = static_cast<std::size_t>(x);
    const double f = x - static_cast<double>(k);
    return table[k] + f * (table[k + 1] - table[k]);
  }
  kernels::KernelType type_;
  double gamma_;
  std::vector<double> value_, column_;  // in q^2
  std::vector<double> plane_total_;     // in q
};

}  // namespace sph::render
