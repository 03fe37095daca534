#pragma once
// Points on a sphere by the stretched equal-area (SEA) method of Kegerreis et al. (2019, MNRAS
// 487, 5029, sec. 2.1; SEAGen): the sphere is cut into two polar caps and collars of equal
// area per point (Leopardi's recursive zonal equal-area partition in 2D, Kegerreis et al. eqs.
// 3-10), one point per region at the middle of its collar and of its longitude interval; then
// the colatitudes are stretched away from the equator (eq. 11, a = 0.2, b = 2) so that the
// spacing near the poles, where the equal-area regions are elongated, becomes isotropic.
#include <array>
#include <cstdint>
#include <vector>

namespace sph::icgen {

using Vec3 = std::array<double, 3>;

/// `n` unit vectors by the SEA method (n >= 1). n <= 4: the regular arrangements (a point,
/// antipodes, an equilateral triangle, a tetrahedron), for which the partition has no collar.
/// Collar i starts its longitudes at a golden-ratio fraction of its spacing, so that points
/// of neighbouring collars do not line up (SEAGen staggers them too); the caps' points sit on
/// the poles and are not stretched.
std::vector<Vec3> sea_unit_sphere(std::size_t n, double stretch_a = 0.2, double stretch_b = 2.0);

/// Number of points in each collar of the SEA partition (caps included: first and last are 1).
/// For tests and diagnostics.
std::vector<std::size_t> sea_collar_counts(std::size_t n);

/// A uniformly random rotation matrix (row-major) from three uniform deviates in [0, 1)
/// (Shoemake 1992: a uniform random unit quaternion).
std::array<double, 9> random_rotation(double u1, double u2, double u3);

}  // namespace sph::icgen
