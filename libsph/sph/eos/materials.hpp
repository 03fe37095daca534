#pragma once
// The materials of a run, by SWIFT material ID, for the hot loop.
//
// Lookup is a dense array from ID (0-999) to a slot; each slot holds the EOS kind and its
// parameters, and evaluation is a `switch` on the kind: no virtual call, no string, no map
// per particle.
//
//   sph::eos::Materials mats = sph::eos::Materials::with_builtins();   // IDs 0, 100-104
//   mats.configure(400, {{"table", std::string("ANEOS_forsterite_S19.txt")}}, "scene.toml",
//                  scene_dir);                                           // a table by path
//   mats.configure(0, {{"gamma", 1.4}}, "scene.toml [materials.0]", scene_dir);  // override
//   mats.require(ids_in_snapshot, "ic.h5");      // once, before the loop
//   for (i ...) { auto [P, c] = mats.state(mat_id[i], rho[i], u[i]); ... }   // hot loop
//
// An ID without a material in the hot path gives P = c = NaN (no throw inside OpenMP loops);
// call require() first so that this cannot happen.
#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "sph/eos/material.hpp"

namespace sph::eos {

/// A scene table's entries for one material, e.g. [materials.101]: numbers or strings.
using MaterialValue = std::variant<double, std::string>;
using MaterialKeys = std::map<std::string, MaterialValue, std::less<>>;

/// Build a material for `id` from key/values. Keys:
///  - `eos` = "ideal_gas" | "tillotson" | "table" (alias "sesame"); may be left out when `id`
///    is built in (its parameters are the base and the keys override them) or is a tabulated
///    SWIFT ID (300s, 400s) and `table` is given;
///  - `preset` = a built-in name or "ice_benz_asphaug_1999": start from that set;
///  - ideal gas: `gamma`, `mu`;
///  - Tillotson: `rho0 a b A B E0 E_iv E_cv alpha beta c_v P_min eta_zero eta_min
///    c_min_fraction`;
///  - table: `table` (path; relative paths from `base_dir`), optional `rho0`;
///  - any: `name`, `source`.
/// Without `eos` or `preset`, the keys override `base` (default: the built-in with this ID).
/// Unknown keys, missing parameters and bad values throw InputError(where, ...).
Material material_from_keys(std::int64_t id, const MaterialKeys& keys, const std::string& where,
                            const std::filesystem::path& base_dir = {},
                            const Material* base = nullptr);

class Materials {
 public:
  static constexpr std::int64_t max_id = 999;

  Materials();
  /// Ideal gas (0) and the Tillotson materials (100-104).
  static Materials with_builtins();

  /// Add or replace a material (finalized).
  void add(Material m);
  /// Add the built-in `id`; InputError if there is none (e.g. a table ID without a file).
  void add_builtin(std::int64_t id);
  /// Add or replace `id` from a scene's key/values (see material_from_keys); an existing
  /// material with this ID is the base that keys override.
  void configure(std::int64_t id, const MaterialKeys& keys, const std::string& where,
                 const std::filesystem::path& base_dir = {});

  bool has(std::int64_t id) const {
    return id >= 0 && id <= max_id && slot_[static_cast<std::size_t>(id)] >= 0;
  }
  /// InputError(where, ...) naming the first ID in `ids` that has no material.
  void require(std::span<const std::int64_t> ids, const std::string& where) const;
  /// The material for `id`; InputError if absent.
  const Material& material(std::int64_t id) const;
  std::vector<std::int64_t> ids() const;

  // ---- Hot loop -------------------------------------------------------------------------
  /// Pressure (Pa) and sound speed (m/s) of material `material_id` at density rho (kg/m^3)
  /// and specific internal energy u (J/kg). NaN for an ID without a material.
  EosState state(std::int64_t material_id, double rho, double u) const {
    const Material* m = lookup(material_id);
    if (m == nullptr) return {kNaN, kNaN};
    return evaluate_state(*m, rho, u);
  }
  double pressure(std::int64_t material_id, double rho, double u) const;
  /// The floor of u at density rho (J/kg), held by the kicks and checked after each step:
  /// ideal gas and tables 0 (P < 0, or no ln u); Tillotson -E0 eta^2/2 (see
  /// tillotson_lowest_internal_energy). 0 for an ID without a material.
  double lowest_internal_energy(std::int64_t material_id, double rho) const {
    const Material* m = lookup(material_id);
    if (m == nullptr || m->kind != EosKind::tillotson) return 0.0;
    return tillotson_lowest_internal_energy(m->tillotson, rho);
  }
  /// True when every material's floor of u is 0 (no Tillotson material): the kicks then hold
  /// u >= 0 without looking up materials.
  bool lowest_internal_energy_is_zero() const;
  double sound_speed(std::int64_t material_id, double rho, double u) const {
    return state(material_id, rho, u).c;
  }
  /// Temperature, K. Ideal gas u/c_v; Tillotson (u - u_cold(rho))/c_v, 0 below the cold curve
  /// (as SWIFT); table: interpolated.
  double temperature(std::int64_t material_id, double rho, double u) const;
  /// Specific entropy, J/K/kg, where defined: ideal gas (see ideal_gas.hpp), tables with an s
  /// column. NaN for Tillotson (it has no entropy: only u and rho enter it).
  double entropy(std::int64_t material_id, double rho, double u) const;

  // ---- Profile helpers (hydrostatic bodies; not for the hot loop) -----------------------
  /// u(rho, T): ideal gas c_v T; Tillotson u_cold(rho) + c_v T; table: interpolated in T.
  double internal_energy(std::int64_t material_id, double rho, double T) const;
  /// The density at pressure P and temperature T (GSL Brent): the densest root, i.e. the
  /// condensed branch, found by scanning down from the top of the material's density range.
  /// Throws NumericalError if P is not reached.
  double density(std::int64_t material_id, double P, double T) const;
  /// u at density rho on the adiabat through (rho_ref, u_ref): du = P/rho^2 drho (first law
  /// at ds = 0). Ideal gas: closed form; Tillotson: GSL ODE; tables with entropy: s(rho, u) =
  /// s(rho_ref, u_ref) solved for u (GSL Brent), else the ODE.
  double internal_energy_on_adiabat(std::int64_t material_id, double rho_ref, double u_ref,
                                    double rho) const;
  /// Tillotson rho0; tables: the given rho0 or the density at 1e5 Pa and 300 K; NaN for ideal
  /// gas.
  double reference_density(std::int64_t material_id) const;

 private:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const Material* lookup(std::int64_t id) const {
    if (id < 0 || id > max_id) return nullptr;
    const int s = slot_[static_cast<std::size_t>(id)];
    return s < 0 ? nullptr : &materials_[static_cast<std::size_t>(s)];
  }
  std::array<std::int16_t, max_id + 1> slot_;
  std::vector<Material> materials_;
};

}  // namespace sph::eos
