#pragma once
// Physical constants and planetary reference values, SI, in one place with their sources.
// Material parameters live with their equations of state (sph/eos/material_data.cpp).

namespace sph::constants {

/// Newtonian constant of gravitation, m^3 kg^-1 s^-2 (CODATA 2018).
inline constexpr double G = 6.67430e-11;
/// Boltzmann constant, J/K (SI 2019 exact).
inline constexpr double k_B = 1.380649e-23;
/// Atomic mass constant, kg (CODATA 2018).
inline constexpr double atomic_mass = 1.66053906660e-27;
/// Molar gas constant, J mol^-1 K^-1 (SI 2019 exact: N_A k_B).
inline constexpr double R_gas = 8.314462618;
/// Speed of light in vacuum, m/s (SI exact): Newtonian hydrodynamics is meaningless near it.
inline constexpr double speed_of_light = 299792458.0;

/// Earth mass, kg (IAU 2015 nominal GM_E = 3.986004e14 m^3 s^-2 divided by CODATA 2018 G).
inline constexpr double earth_mass = 5.9722e24;
/// Earth equatorial radius, m (IAU 2015 Resolution B3, nominal).
inline constexpr double earth_radius = 6.3781e6;
/// Mars mass, kg (NASA Mars fact sheet, GM = 4.282837e13 m^3 s^-2).
inline constexpr double mars_mass = 6.4171e23;
/// Mars volumetric mean radius, m (NASA Mars fact sheet).
inline constexpr double mars_radius = 3.3895e6;
/// Moon mean density, kg/m^3 (NASA Moon fact sheet).
inline constexpr double moon_density = 3344.0;
/// Solar mass, kg (IAU 2015 nominal GM_sun / CODATA 2018 G).
inline constexpr double sun_mass = 1.98841e30;
/// Astronomical unit, m (IAU 2012 Resolution B2, exact).
inline constexpr double au = 1.495978707e11;
/// Seconds per Julian year (IAU).
inline constexpr double year = 3.15576e7;

inline constexpr double pi = 3.14159265358979323846;

}  // namespace sph::constants

namespace sph::units {
/// SWIFT's /Units group gives each base unit in cgs. Files written here are SI, so a unit of
/// mass is 1000 g, a unit of length 100 cm; time, current and temperature are 1.
inline constexpr double si_mass_in_cgs = 1e3;
inline constexpr double si_length_in_cgs = 1e2;
inline constexpr double si_time_in_cgs = 1.0;
inline constexpr double si_current_in_cgs = 1.0;
inline constexpr double si_temperature_in_cgs = 1.0;
}  // namespace sph::units
