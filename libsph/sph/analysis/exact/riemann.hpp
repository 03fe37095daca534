#pragma once
// Exact solution of the 1D Riemann problem for an ideal gas (Toro 2009, "Riemann Solvers and
// Numerical Methods for Fluid Dynamics", 3rd ed., ch. 4): Newton iteration for the star
// pressure p* on f(p) = f_L(p) + f_R(p) + u_R - u_L = 0 (eqs. 4.5-4.7, 4.37), star velocity
// (eq. 4.9), star densities (eqs. 4.50, 4.53, 4.57, 4.60), wave speeds (4.52, 4.55, 4.59) and
// the self-similar sampling of rho, u, p at x/t (sec. 4.5, eqs. 4.56, 4.63). Used as the
// reference for shock-tube tests (Sod 1978). Vacuum generation is not handled.
namespace sph::exact {

/// Primitive state: density [kg m^-3], velocity [m s^-1], pressure [Pa].
struct RiemannState {
  double rho;
  double u;
  double p;
};

enum class WaveKind { shock, rarefaction };

struct RiemannSolution {
  RiemannState left;   ///< initial state for x < 0
  RiemannState right;  ///< initial state for x > 0
  double gamma;        ///< adiabatic index
  double p_star;       ///< pressure between the non-linear waves
  double u_star;       ///< velocity between them (= contact speed)
  double rho_star_left;   ///< density left of the contact
  double rho_star_right;  ///< density right of the contact
  WaveKind left_wave;
  WaveKind right_wave;
  /// Wave speeds (positions are speed * t from the diaphragm). For a shock, head == tail ==
  /// shock speed; for a rarefaction, head is the outer edge (u_K -+ c_K) and tail the edge
  /// next to the star region (u* -+ c*_K).
  double left_head;
  double left_tail;
  double right_tail;
  double right_head;
  int iterations;  ///< Newton iterations used for p*

  double contact_speed() const noexcept { return u_star; }
  /// rho, u, p at x/t (x measured from the diaphragm), Toro sec. 4.5.
  RiemannState sample(double x_over_t) const noexcept;
};

/// Solves the Riemann problem. Throws InputError for non-positive densities/pressures or
/// gamma <= 1, NumericalError if the data generate vacuum (Toro eq. 4.82 violated) or the
/// Newton iteration fails to converge. p* is converged to 1e-14 relative.
RiemannSolution solve_riemann(const RiemannState& left, const RiemannState& right,
                              double gamma);

}  // namespace sph::exact
