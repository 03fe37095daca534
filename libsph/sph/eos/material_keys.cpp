// A material from a scene's key/values ([materials.<id>] in a scene, see materials.hpp).
#include <cmath>
#include <cstdlib>
#include <set>
#include <utility>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/eos/material_data.hpp"
#include "sph/eos/material_ids.hpp"
#include "sph/eos/materials.hpp"

namespace sph::eos {

namespace {

std::string show(const MaterialValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return "'" + *s + "'";
  std::string t = std::to_string(std::get<double>(v));
  return t;
}

// Every material parameter is a finite number: inf passed the range checks (gamma = inf > 1)
// and nan would pass none of them silently (found by tests/unit/fuzz_readers.cpp).
double number(const MaterialKeys& keys, const std::string& key, const std::string& where) {
  const MaterialValue& v = keys.find(key)->second;
  double d = 0;
  if (const auto* x = std::get_if<double>(&v)) {
    d = *x;
  } else {
    const std::string& s = std::get<std::string>(v);
    char* end = nullptr;
    d = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0')
      throw InputError(where, "key '" + key + "': expected a number, got " + show(v));
  }
  if (!std::isfinite(d))
    throw InputError(where, "key '" + key + "': expected a finite number, got " + show(v));
  return d;
}

std::string text(const MaterialKeys& keys, const std::string& key, const std::string& where) {
  const MaterialValue& v = keys.find(key)->second;
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  throw InputError(where, "key '" + key + "': expected a string, got " + show(v));
}

EosKind kind_from_name(const std::string& name, const std::string& where) {
  if (name == "ideal_gas" || name == "ideal") return EosKind::ideal_gas;
  if (name == "tillotson") return EosKind::tillotson;
  if (name == "table" || name == "sesame" || name == "aneos") return EosKind::table;
  throw InputError(
      where, "key 'eos': unknown equation of state '" + name + "' (ideal_gas, tillotson, table)");
}

// The solid parameters' keys (solid.hpp), for any equation of state.
std::vector<std::pair<std::string, double*>> solid_keys(SolidParams& s) {
  return {{"shear_modulus", &s.shear_modulus},
          {"yield_strength", &s.yield_strength},
          {"melt_energy", &s.melt_energy},
          {"cohesion_intact", &s.cohesion_intact},
          {"friction_intact", &s.friction_intact},
          {"yield_limit", &s.yield_limit},
          {"cohesion_damaged", &s.cohesion_damaged},
          {"friction_damaged", &s.friction_damaged},
          {"weibull_k", &s.weibull_k},
          {"weibull_m", &s.weibull_m}};
}

}  // namespace

Material material_from_keys(std::int64_t id, const MaterialKeys& keys, const std::string& where,
                            const std::filesystem::path& base_dir, const Material* base) {
  if (id < 0 || id > Materials::max_id)
    throw InputError(where, "material ID " + std::to_string(id) + ": IDs run from 0 to 999");
  Material m;
  bool fresh = false;  // parameters not inherited: every one must be given
  if (keys.contains("preset")) {
    const std::string p = text(keys, "preset", where);
    const Material* b = nullptr;
    if (p == "ice_benz_asphaug_1999") {
      b = &ice_benz_asphaug_1999();
    } else if (auto pid = material_id_from_string(p)) {
      b = find_builtin_material(*pid);
    }
    if (b == nullptr)
      throw InputError(where, "key 'preset': no built-in material '" + p +
                                  "' (ideal_gas, iron, granite, water, basalt, ice, "
                                  "ice_benz_asphaug_1999 or their IDs)");
    m = *b;
  } else if (keys.contains("eos")) {
    m.kind = kind_from_name(text(keys, "eos", where), where);
    if (base != nullptr && base->kind == m.kind) {
      m = *base;
    } else if (const Material* b = find_builtin_material(id); b != nullptr && b->kind == m.kind) {
      m = *b;
    } else {
      fresh = true;
      m.name = material_name(id);
    }
  } else if (keys.contains("table")) {
    m.kind = EosKind::table;
    m.name = material_name(id);
  } else if (base != nullptr) {
    m = *base;
  } else if (const Material* b = find_builtin_material(id)) {
    m = *b;
  } else {
    throw InputError(where, "material ID " + std::to_string(id) + " (" + material_name(id) +
                                ") is not built in: give 'eos' (ideal_gas, tillotson, table), "
                                "'table' or 'preset'");
  }
  m.id = id;

  std::set<std::string> allowed{"eos", "preset", "name", "source"};
  for (const auto& [key, field] : solid_keys(m.solid)) allowed.insert(key);
  std::vector<std::string> required;
  switch (m.kind) {
    case EosKind::ideal_gas:
      allowed.insert({"gamma", "mu"});
      break;
    case EosKind::tillotson:
      allowed.insert({"rho0", "a", "b", "A", "B", "E0", "E_iv", "E_cv", "alpha", "beta", "c_v",
                      "P_min", "eta_zero", "eta_min", "c_min_fraction"});
      if (fresh)
        required = {"rho0", "a", "b", "A", "B", "E0", "E_iv", "E_cv", "alpha", "beta", "c_v"};
      break;
    case EosKind::table:
      allowed.insert({"table", "rho0"});
      required = {"table"};
      break;
  }
  for (const auto& [k, v] : keys)
    if (!allowed.contains(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(where, "unknown key '" + k + "' for this material (allowed: " + list + ")");
    }
  for (const auto& k : required)
    if (!keys.contains(k)) throw InputError(where, "missing key '" + k + "'");

  auto set = [&](const char* key, double& field) {
    if (keys.contains(key)) field = number(keys, key, where);
  };
  switch (m.kind) {
    case EosKind::ideal_gas:
      set("gamma", m.ideal.gamma);
      set("mu", m.ideal.mu);
      break;
    case EosKind::tillotson: {
      TillotsonParams& p = m.tillotson;
      set("rho0", p.rho0);
      set("a", p.a);
      set("b", p.b);
      set("A", p.A);
      set("B", p.B);
      set("E0", p.E0);
      set("E_iv", p.E_iv);
      set("E_cv", p.E_cv);
      set("alpha", p.alpha);
      set("beta", p.beta);
      set("c_v", p.c_v);
      set("P_min", p.P_min);
      set("eta_zero", p.eta_zero);
      set("eta_min", p.eta_min);
      set("c_min_fraction", p.c_min_fraction);
      break;
    }
    case EosKind::table: {
      std::filesystem::path path = text(keys, "table", where);
      if (path.is_relative() && !base_dir.empty()) path = base_dir / path;
      m.table = std::make_shared<const SesameTable>(read_sesame_table(path.string()));
      m.rho_ref = 0;
      set("rho0", m.rho_ref);
      m.source = path.string();
      break;
    }
  }
  bool solid_given = false;
  for (const auto& [key, field] : solid_keys(m.solid))
    if (keys.contains(key)) {
      *field = number(keys, key, where);
      solid_given = true;
    }
  if (solid_given)
    m.solid_source += (m.solid_source.empty() ? "" : "; ") + std::string("overridden by ") + where;
  if (keys.contains("name")) m.name = text(keys, "name", where);
  if (keys.contains("source"))
    m.source = text(keys, "source", where);
  else if (!keys.empty())
    m.source += (m.source.empty() ? "" : "; ") + std::string("overridden by ") + where;
  m.finalize(where);
  return m;
}

}  // namespace sph::eos
