#pragma once
// Runtime kernel choice: the enum read from scenes and command lines, its names, and the
// neighbour-number relations of SWIFT's convention (Dehnen & Aly 2012, sec. 2.1):
// H = gamma_K h, h = eta (m/rho)^(1/d), N_ngb = V_d (gamma_K eta)^d with V_d the volume of the
// unit ball (2, pi, 4 pi/3). The compile-time kernels are in kernel_shapes.hpp; dispatch from
// this enum to them is in kernel_dispatch.hpp.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace sph::kernels {

enum class KernelType { gaussian, cubic_spline, wendland_c2, wendland_c4, wendland_c6 };

/// All kernel types, in enum order (for tests, help texts and benchmarks).
inline constexpr std::array<KernelType, 5> all_kernel_types{
    KernelType::gaussian, KernelType::cubic_spline, KernelType::wendland_c2,
    KernelType::wendland_c4, KernelType::wendland_c6};

/// "gaussian", "cubic_spline", "wendland_c2", "wendland_c4", "wendland_c6".
std::string_view kernel_name(KernelType type) noexcept;

/// Inverse of kernel_name (exact, lower case). Throws InputError("kernel", ...) naming the
/// value and the accepted names.
KernelType parse_kernel_type(std::string_view name);
/// The same without throwing: nullopt for an unknown name.
std::optional<KernelType> find_kernel_type(std::string_view name);
/// The accepted names, comma separated, in enum order (for messages).
std::string kernel_names();

/// gamma_K = H/h of `type` in `dim` dimensions (kernel_shapes.hpp). Throws InputError for
/// dim outside 1..3.
double kernel_gamma(KernelType type, int dim);

/// Expected number of neighbours inside H for h = eta (m/rho)^(1/d):
/// 1D 2 gamma eta, 2D pi (gamma eta)^2, 3D 4 pi/3 (gamma eta)^3.
double neighbour_number(KernelType type, double eta, int dim);

/// Inverse of neighbour_number: eta = (N_ngb / V_d)^(1/d) / gamma. Throws InputError for a
/// non-positive n_ngb or dim outside 1..3.
double eta_for_neighbours(KernelType type, double n_ngb, int dim);

}  // namespace sph::kernels
