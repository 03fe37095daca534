#pragma once
// Sedov-Taylor point blast in 3D in a uniform, cold (p = 0) ideal gas (Sedov 1959, ch. IV;
// Landau & Lifshitz, Fluid Mechanics, sec. 106; Kamm & Timmes 2007, LA-UR-07-2849, the
// "standard" case j = 3, omega = 0). The shock is at R(t) = xi0 (E t^2 / rho0)^(1/5); xi0 is
// computed from the energy integral E = Int 4 pi r^2 (rho v^2/2 + p/(gamma-1)) dr of the
// self-similar profile (not hard-coded). The profile is the closed form in the similarity
// velocity V (v = 2 r V / (5 t)): lambda(V) = r/R and rho(V) from L&L eqs. 106.13-106.14
// (Kamm & Timmes eqs. 17-23 with j = 3, omega = 0), and p from the energy first integral
// c^2 = (2r/5t)^2 Z, Z = gamma (gamma-1) (1-V) V^2 / (2 (gamma V - 1)) (L&L eq. 106.11).
// Valid for 1 < gamma < 7, gamma != 2 (where the exponents nu4, nu5 are singular).
namespace sph::exact {

struct SedovState {
  double rho;  ///< density [kg m^-3]
  double u;    ///< radial velocity [m s^-1]
  double p;    ///< pressure [Pa]
};

/// The dimensionless constant xi0 of R = xi0 (E t^2/rho0)^(1/5), 3D. Throws InputError for
/// gamma outside (1, 7) or gamma == 2.
double sedov_xi0(double gamma);

/// Strong-shock density jump rho2/rho0 = (gamma+1)/(gamma-1) (Rankine-Hugoniot).
double strong_shock_density_jump(double gamma) noexcept;

class SedovTaylor {
 public:
  /// gamma: adiabatic index; energy E [J]; ambient density rho0 [kg m^-3].
  SedovTaylor(double gamma, double energy, double rho0);

  double gamma() const noexcept { return gamma_; }
  double xi0() const noexcept { return xi0_; }
  /// R(t) = xi0 (E t^2/rho0)^(1/5).
  double shock_radius(double t) const;
  /// dR/dt = 2 R / (5 t).
  double shock_speed(double t) const;
  /// rho, u, p just behind the shock (strong-shock Rankine-Hugoniot conditions):
  /// rho2 = rho0 (g+1)/(g-1), u2 = 2 Rdot/(g+1), p2 = 2 rho0 Rdot^2/(g+1).
  SedovState post_shock(double t) const;
  /// The self-similar profile at radius r >= 0 and time t > 0; ambient (rho0, 0, 0) for
  /// r > R(t). At r = 0: rho = 0, u = 0 and the finite central pressure.
  SedovState sample(double r, double t) const;

 private:
  double gamma_, energy_, rho0_, xi0_;
};

}  // namespace sph::exact
