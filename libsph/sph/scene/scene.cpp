#include "sph/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml.hpp>

#include "sph/core/error.hpp"
#include "sph/io/streams.hpp"

namespace sph::scene {
namespace {

// The schema: every section and its keys. A key not listed here is an error, so that a
// misspelt key never silently falls back to a default.
const std::map<std::string, std::vector<std::string>>& schema() {
  static const std::map<std::string, std::vector<std::string>> s{
      {"run",
       {"ic", "t_end", "output_dir", "snapshot_every", "checkpoint_every", "dimension", "dt_max",
        "dt_min", "max_steps", "track_peak_pressure"}},
      {"box", {"periodic"}},
      {"hydro",
       {"kernel", "eta", "cfl", "accel_factor", "u_change", "fixed_h", "h_tolerance", "h_min",
        "h_max", "density_estimate"}},
      {"artificial_viscosity", {"alpha", "beta", "balsara"}},
      {"artificial_conductivity", {"alpha_u"}},
      {"self_gravity",
       {"mode", "opening_angle", "relative_criterion", "softening", "gravitational_constant",
        "write_potential", "time_step_factor"}},
      {"damping", {"timescale", "hold_internal_energy"}},
      {"materials", {}},  // [materials.ID] tables, checked by the EOS registry
  };
  return s;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string to_text(const toml::value& v) {
  if (v.is_string()) return v.as_string().str;
  std::ostringstream s;
  s << v;
  std::string t = s.str();
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  return t;
}

class Reader {
 public:
  Reader(const toml::table& section, std::string where) : t_(section), where_(std::move(where)) {}

  bool has(const std::string& key) const { return t_.count(key) != 0; }

  double number(const std::string& key, double fallback, bool positive = false) const {
    if (!has(key)) return fallback;
    const toml::value& v = t_.at(key);
    double x = 0;
    if (v.is_floating())
      x = v.as_floating();
    else if (v.is_integer())
      x = static_cast<double>(v.as_integer());
    else
      fail(key, "must be a number (got " + to_text(v) + ")");
    if (!std::isfinite(x)) fail(key, "must be finite (got " + to_text(v) + ")");
    if (positive && !(x > 0)) fail(key, "must be positive (got " + to_text(v) + ")");
    if (x < 0) fail(key, "must not be negative (got " + to_text(v) + ")");
    return x;
  }

  long integer(const std::string& key, long fallback) const {
    if (!has(key)) return fallback;
    const toml::value& v = t_.at(key);
    if (!v.is_integer()) fail(key, "must be an integer (got " + to_text(v) + ")");
    return static_cast<long>(v.as_integer());
  }

  bool boolean(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    const toml::value& v = t_.at(key);
    if (!v.is_boolean()) fail(key, "must be true or false (got " + to_text(v) + ")");
    return v.as_boolean();
  }

  std::string string(const std::string& key, const std::string& fallback) const {
    if (!has(key)) return fallback;
    const toml::value& v = t_.at(key);
    if (!v.is_string()) fail(key, "must be a string (got " + to_text(v) + ")");
    return v.as_string().str;
  }

  const toml::value& raw(const std::string& key) const { return t_.at(key); }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(where_, "[" + section_name_ + "] " + key + " " + what);
  }
  Reader& named(std::string section) {
    section_name_ = std::move(section);
    return *this;
  }

 private:
  const toml::table& t_;
  std::string where_;
  std::string section_name_;
};

toml::value parse_value_text(const std::string& text) {
  // A --set value is TOML when it parses as TOML (numbers, booleans, arrays, quoted
  // strings), otherwise a bare string: `--set hydro.kernel=cubic_spline` works unquoted.
  try {
    std::istringstream in("v = " + text);
    toml::value doc = toml::parse(in, "--set");
    return doc.as_table().at("v");
  } catch (const std::exception&) {
    return toml::value(text);
  }
}

void apply_override(toml::value& doc, const std::string& spec) {
  const auto eq = spec.find('=');
  const auto dot = spec.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
      dot + 1 == eq)
    throw UsageError("--set " + spec + ": expected section.key=value");
  const std::string section = spec.substr(0, dot);
  const std::string key = spec.substr(dot + 1, eq - dot - 1);
  const std::string value = spec.substr(eq + 1);
  // A misspelt --set is a command-line error (exit 2), naming the known sections or keys.
  if (!schema().count(section))
    throw UsageError("--set " + spec + ": unknown section [" + section + "] (known: " +
                               join([] {
                                 std::vector<std::string> k;
                                 for (const auto& [s, _] : schema()) k.push_back(s);
                                 return k;
                               }()) +
                               ")");
  const auto& keys = schema().at(section);
  if (section != "materials" && std::find(keys.begin(), keys.end(), key) == keys.end())
    throw UsageError("--set " + spec + ": [" + section + "] has no key '" + key +
                     "' (known: " + join(keys) + ")");
  toml::table& top = doc.as_table();
  if (!top.count(section)) top[section] = toml::table{};
  toml::value& sec = top[section];
  if (section == "materials") {
    // materials.ID.key=value
    const auto dot2 = key.find('.');
    if (dot2 == std::string::npos)
      throw UsageError("--set " + spec + ": expected materials.ID.key=value");
    const std::string id = key.substr(0, dot2);
    if (!sec.as_table().count(id)) sec.as_table()[id] = toml::table{};
    sec.as_table()[id].as_table()[key.substr(dot2 + 1)] = parse_value_text(value);
    return;
  }
  sec.as_table()[key] = parse_value_text(value);
}

std::string resolve(const std::string& path, const std::string& directory) {
  if (path.empty() || path == "-" || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(directory) / path).lexically_normal().string();
}

}  // namespace

DensityEstimate parse_density_estimate(const std::string& text, const std::string& where) {
  if (text == "standard") return DensityEstimate::standard;
  if (text == "interface") return DensityEstimate::interface;
  throw InputError(where,
                   "density_estimate must be \"standard\" or \"interface\" (got \"" + text + "\")");
}

const char* density_estimate_name(DensityEstimate e) {
  return e == DensityEstimate::interface ? "interface" : "standard";
}

std::vector<std::string> Scene::effects() const {
  std::vector<std::string> e;
  if (hydro) e.push_back("hydro");
  if (artificial_viscosity) e.push_back("artificial_viscosity");
  if (artificial_conductivity) e.push_back("artificial_conductivity");
  if (self_gravity) e.push_back("self_gravity");
  if (damping) e.push_back("damping");
  return e;
}

Scene parse_scene(const std::string& text, const std::string& name, const std::string& directory,
                  const std::vector<std::string>& overrides) {
  toml::value doc;
  try {
    std::istringstream in(text);
    doc = toml::parse(in, name);
  } catch (const toml::syntax_error& e) {
    // toml11's message carries the line and a caret; keep its first lines.
    // toml11's message spans several lines (location and caret); the error contract is one
    // line, so the lines are joined.
    std::string what = e.what(), line;
    std::istringstream lines(what);
    std::string joined;
    while (std::getline(lines, line)) {
      const auto first = line.find_first_not_of(" |~^");
      if (first == std::string::npos) continue;
      joined += (joined.empty() ? "" : " ") + line.substr(first);
    }
    throw InputError(name, "not valid TOML: " + joined);
  }
  for (const auto& o : overrides) apply_override(doc, o);

  Scene s;
  s.path = name;
  s.directory = directory;
  const toml::table& top = doc.as_table();
  std::vector<std::string> known_sections;
  for (const auto& [sec, _] : schema()) known_sections.push_back(sec);
  for (const auto& [sec, value] : top) {
    if (!schema().count(sec))
      throw InputError(name, "unknown section [" + sec + "] (known: " + join(known_sections) + ")");
    if (!value.is_table()) throw InputError(name, "[" + sec + "] must be a table");
    const auto& keys = schema().at(sec);
    if (sec == "materials") {
      for (const auto& [id_text, mat] : value.as_table()) {
        int id = -1;
        try {
          std::size_t used = 0;
          id = std::stoi(id_text, &used);
          if (used != id_text.size()) id = -1;
        } catch (const std::exception&) {
        }
        if (id < 0 || id > 999)
          throw InputError(name, "[materials." + id_text +
                                     "]: a material is named by its SWIFT ID (0-999)");
        if (!mat.is_table()) throw InputError(name, "[materials." + id_text + "] must be a table");
        auto& entries = s.materials[id];
        for (const auto& [k, v] : mat.as_table()) {
          entries.emplace_back(k, to_text(v));
          s.parameters.emplace_back("materials." + id_text + ":" + k, to_text(v));
        }
      }
      continue;
    }
    for (const auto& [k, v] : value.as_table()) {
      if (std::find(keys.begin(), keys.end(), k) == keys.end())
        throw InputError(name, "[" + sec + "] unknown key '" + k + "' (known: " + join(keys) + ")");
      s.parameters.emplace_back(sec + ":" + k, to_text(v));
    }
  }
  std::sort(s.parameters.begin(), s.parameters.end());

  auto section = [&](const std::string& sec) -> const toml::table* {
    return top.count(sec) ? &top.at(sec).as_table() : nullptr;
  };
  static const toml::table empty;

  {
    const toml::table* t = section("run");
    Reader r(t ? *t : empty, name);
    r.named("run");
    if (!t || !r.has("t_end")) throw InputError(name, "[run] t_end is required");
    s.run.ic = resolve(r.string("ic", ""), directory);
    s.run.t_end = r.number("t_end", 0, true);
    s.run.output_dir = resolve(r.string("output_dir", "out"), directory);
    s.run.snapshot_every = r.number("snapshot_every", 0);
    s.run.checkpoint_every = r.number("checkpoint_every", 600);
    s.run.dimension = static_cast<int>(r.integer("dimension", 3));
    if (s.run.dimension < 1 || s.run.dimension > 3)
      r.fail("dimension", "must be 1, 2 or 3 (got " + std::to_string(s.run.dimension) + ")");
    s.run.dt_max = r.number("dt_max", s.run.dt_max, true);
    s.run.dt_min = r.number("dt_min", 0);
    s.run.max_steps = r.integer("max_steps", 0);
    s.run.track_peak_pressure = r.boolean("track_peak_pressure", false);
  }
  if (const toml::table* t = section("box")) {
    Reader r(*t, name);
    r.named("box");
    BoxConfig b;
    if (r.has("periodic")) {
      const toml::value& v = r.raw("periodic");
      if (!v.is_array() || v.as_array().size() != 3)
        r.fail("periodic", "must be an array of three box lengths (got " + to_text(v) + ")");
      for (int c = 0; c < 3; ++c) {
        const toml::value& e = v.as_array()[static_cast<std::size_t>(c)];
        const double x = e.is_floating()  ? e.as_floating()
                         : e.is_integer() ? static_cast<double>(e.as_integer())
                                          : -1.0;
        if (!(x >= 0) || !std::isfinite(x))
          r.fail("periodic", "entries must be non-negative lengths (got " + to_text(v) + ")");
        b.periodic[static_cast<std::size_t>(c)] = x;
      }
    }
    s.box = b;
  }
  if (const toml::table* t = section("hydro")) {
    Reader r(*t, name);
    r.named("hydro");
    HydroConfig h;
    if (r.has("kernel")) {
      try {
        h.kernel = kernels::parse_kernel_type(r.string("kernel", ""));
      } catch (const InputError& e) {
        r.fail("kernel", e.what());
      }
    }
    h.eta = r.number("eta", h.eta, true);
    h.cfl = r.number("cfl", h.cfl, true);
    h.accel_factor = r.number("accel_factor", h.accel_factor, true);
    h.u_change = r.number("u_change", h.u_change, true);
    h.fixed_h = r.boolean("fixed_h", h.fixed_h);
    h.h_tolerance = r.number("h_tolerance", h.h_tolerance, true);
    h.h_min = r.number("h_min", h.h_min);
    h.h_max = r.number("h_max", h.h_max, true);
    if (r.has("density_estimate")) {
      try {
        h.density_estimate = parse_density_estimate(r.string("density_estimate", ""), name);
      } catch (const InputError&) {
        const toml::value& v = r.raw("density_estimate");
        r.fail("density_estimate", "must be \"standard\" or \"interface\" (got " +
                                       (v.is_string() ? "\"" + to_text(v) + "\"" : to_text(v)) +
                                       ")");
      }
    }
    s.hydro = h;
  }
  if (const toml::table* t = section("artificial_viscosity")) {
    Reader r(*t, name);
    r.named("artificial_viscosity");
    ArtificialViscosityConfig a;
    a.alpha = r.number("alpha", a.alpha);
    a.beta = r.number("beta", a.beta);
    a.balsara = r.boolean("balsara", a.balsara);
    s.artificial_viscosity = a;
  }
  if (const toml::table* t = section("artificial_conductivity")) {
    Reader r(*t, name);
    r.named("artificial_conductivity");
    ArtificialConductivityConfig a;
    a.alpha_u = r.number("alpha_u", a.alpha_u);
    s.artificial_conductivity = a;
  }
  if (const toml::table* t = section("self_gravity")) {
    Reader r(*t, name);
    r.named("self_gravity");
    GravityConfig g;
    g.mode = r.string("mode", g.mode);
    if (g.mode != "tree" && g.mode != "direct")
      r.fail("mode", "must be \"tree\" or \"direct\" (got \"" + g.mode + "\")");
    g.opening_angle = r.number("opening_angle", g.opening_angle, true);
    g.relative_criterion = r.number("relative_criterion", g.relative_criterion);
    if (r.has("softening")) {
      const toml::value& v = r.raw("softening");
      if (v.is_string()) {
        if (v.as_string().str != "kernel")
          r.fail("softening", "must be \"kernel\" or a length in m (got " + to_text(v) + ")");
      } else {
        g.kernel_softening = false;
        g.fixed_softening = r.number("softening", 0, true);
      }
    }
    g.gravitational_constant = r.number("gravitational_constant", g.gravitational_constant, true);
    g.write_potential = r.boolean("write_potential", g.write_potential);
    g.time_step_factor = r.number("time_step_factor", g.time_step_factor, true);
    s.self_gravity = g;
  }
  if (const toml::table* t = section("damping")) {
    Reader r(*t, name);
    r.named("damping");
    DampingConfig d;
    d.timescale = r.number("timescale", 0, true);
    d.hold_internal_energy = r.boolean("hold_internal_energy", false);
    if (!r.has("timescale")) r.fail("timescale", "is required (s)");
    s.damping = d;
  }
  if (s.artificial_viscosity && !s.hydro)
    throw InputError(name, "[artificial_viscosity] needs [hydro]");
  if (s.artificial_conductivity && !s.hydro)
    throw InputError(name, "[artificial_conductivity] needs [hydro]");
  if (s.run.track_peak_pressure && !s.hydro)
    throw InputError(name, "[run] track_peak_pressure needs [hydro] (pressures come from the EOS)");
  // Gravity (gravity/gravity.hpp) sums over the particles as they are, with open boundaries:
  // no periodic images, no Ewald sum. In a periodic box particles near a face would feel
  // their hydro neighbours across it but their gravity from the far side of the box.
  if (s.self_gravity && s.box &&
      std::any_of(s.box->periodic.begin(), s.box->periodic.end(), [](double L) { return L > 0; }))
    throw InputError(name,
                     "[box] periodic with [self_gravity]: self-gravity has open "
                     "boundaries only (no periodic images); drop [self_gravity] or "
                     "the periodic lengths");
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string text = io::read_file(path);
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  return parse_scene(text, path, dir, overrides);
}

}  // namespace sph::scene
