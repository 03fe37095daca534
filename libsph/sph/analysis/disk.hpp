#pragma once
// `analyze disk`: the matter around the largest remnant split into planet, disk and escaping
// matter by Keplerian orbits, the classification of the giant-impact literature (Canup &
// Asphaug 2001, Nature 412, 708; Canup 2004, Icarus 168, 433):
//  1. Seed the planet with the largest bound remnant (remnants.hpp, without merging bound
//     pairs, so that a companion still in orbit is not part of the seed).
//  2. The planet's body: its members denser than dense_fraction times the seed's median
//     density (condensed matter, not vapour or sparse debris) within 2 R_p of its centre
//     (the whole body, not a companion further out). From the body take the centre R, the
//     velocity V and the radius R_p = (3 V_b / 4 pi)^(1/3), V_b = sum m_i / rho_i (the body's
//     SPH volume; this stands for the assumed bulk density of the older analyses). The first
//     body is centred on the seed's densest concentration (shrinking_sphere.hpp), with R_p
//     from the volume of all the seed's dense members.
//  3. Every particle, in the planet's frame (d = x - R, u = v - V, mu = G (M_-i + m_i), M_-i
//     the mass of the planet's members without i):
//       |d| < R_p                        -> planet;
//       e = u^2/2 - mu/|d| >= 0          -> escaping (unbound from the planet);
//       periapsis q = a (1 - ecc) <= R_p -> planet (it falls back within an orbit);
//       otherwise                        -> disk.
//  4. Repeat 2-3 until neither the planet's members nor its body change (at most
//     max_iterations).
// The planet's mass counts matter still falling back; mass_within_planet_radius is the part
// within R_p. A small ratio says the merger is not over (e.g. a companion on a grazing orbit).
// Per component: the summary of group_summary.hpp, with the angular momentum about the
// planet's centre in the planet's frame (for the planet its spin, with the spin period).
// From the disk, as Canup 2004 (Annu. Rev. Astron. Astrophys. 42, 441) reports it:
//  - the fluid Roche radius a_R = 2.456 R_p (rho_p / rho_s)^(1/3), rho_p = M_p / (4/3 pi R_p^3)
//    and rho_s the satellite's density (Chandrasekhar 1969);
//  - the disk mass whose equivalent circular orbit a_eq = |d x u|^2 / mu lies beyond a_R;
//  - the satellite mass predicted by Ida, Canup & Stewart 1997 (Nature 389, 353), from N-body
//    accretion of impact-generated disks:
//      M_s = 1.9 L_D / sqrt(G M_p a_R) - 1.1 M_D - 1.9 M_esc,
//    L_D = |L_disk|, with M_esc (disk mass lost during accretion) taken as 0; reported as
//    max(M_s, 0).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sph/analysis/group_summary.hpp"
#include "sph/analysis/remnants.hpp"
#include "sph/core/constants.hpp"

namespace sph::analysis {

struct DiskOptions {
  RemnantOptions remnant;  ///< for the seed (its G is the G of the orbits)
  /// Satellite bulk density for the Roche radius, kg/m^3: the Moon's mean density (NASA Moon
  /// fact sheet, 3344 kg/m^3).
  double satellite_density = constants::moon_density;
  /// The planet's body counts particles denser than this fraction of the seed's median
  /// density (step 2).
  double dense_fraction = 0.1;
  int max_iterations = 100;
};

enum class DiskComponent : std::int8_t { planet = 0, disk = 1, escaping = 2 };

struct DiskResult {
  GroupSummary planet, disk, escaping;  ///< angular momenta about the planet (its frame)
  double total_mass = 0.0;
  double planet_radius = 0.0;            ///< R_p, m
  double mass_within_planet_radius = 0.0;  ///< planet members with |d| < R_p, kg
  double roche_radius = 0.0;             ///< a_R, m
  double disk_mass_beyond_roche = 0.0;   ///< disk mass with a_eq > a_R, kg
  double predicted_satellite_mass = 0.0; ///< Ida et al. 1997, kg (>= 0)
  int iterations = 0;
  bool converged = true;
  std::vector<DiskComponent> component;  ///< per particle
};

/// Needs Coordinates, Velocities, Masses, SmoothingLengths (the seed) and Densities (R_p).
/// Throws InputError if there is no remnant to seed the planet.
DiskResult find_disk(const Particles& particles, const DiskOptions& options = {});

/// Table of the three components: `component n_particles mass mass_fraction x y z vx vy vz`,
/// `mass_<material_id>`..., `spin_period L_x L_y L_z` (TSV), or JSON with the disk figures.
std::string format_disk_tsv(const DiskResult& r, const std::vector<std::int64_t>& materials);
std::string format_disk_json(const DiskResult& r, const std::vector<std::int64_t>& materials);

}  // namespace sph::analysis
