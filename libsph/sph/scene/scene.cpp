#include "sph/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml.hpp>
#include <type_traits>

#include "sph/core/error.hpp"
#include "sph/io/streams.hpp"

namespace sph::scene {
namespace {

// Collects the names a section's declare_keys declares (the schema).
struct KeyNames {
  std::vector<std::string> names;
  template <class... A>
  void add(const std::string& key, A&&...) {
    names.push_back(key);
  }
  template <class T>
  void number(const std::string& k, T&) {
    add(k);
  }
  template <class T>
  void positive(const std::string& k, T&) {
    add(k);
  }
  template <class T>
  void required_positive(const std::string& k, T&, const char*) {
    add(k);
  }
  template <class T>
  void integer(const std::string& k, T&, long, long, const char*) {
    add(k);
  }
  void boolean(const std::string& k, bool&) { add(k); }
  void path(const std::string& k, std::string&) { add(k); }
  void word(const std::string& k, std::string&, std::initializer_list<const char*>) { add(k); }
  template <class T, class P>
  void parsed(const std::string& k, T&, const std::string&, P&&) {
    add(k);
  }
  void length_or_word(const std::string& k, double&, const char*, bool&) { add(k); }
  void lengths(const std::string& k, std::array<double, 3>&) { add(k); }
};

template <class Config>
std::vector<std::string> keys_of() {
  KeyNames k;
  Config c;
  declare_keys(k, c);
  return k.names;
}

// The schema: every section and its keys. A key not listed is an error, so that a misspelt
// key never silently falls back to a default.
const std::map<std::string, std::vector<std::string>>& schema() {
  static const std::map<std::string, std::vector<std::string>> s{
      {"run", keys_of<RunConfig>()},
      {"box", keys_of<BoxConfig>()},
      {"hydro", keys_of<HydroConfig>()},
      {"artificial_viscosity", keys_of<ArtificialViscosityConfig>()},
      {"artificial_conductivity", keys_of<ArtificialConductivityConfig>()},
      {"self_gravity", keys_of<GravityConfig>()},
      {"damping", keys_of<DampingConfig>()},
      {"strength", keys_of<StrengthConfig>()},
      {"fracture", keys_of<FractureConfig>()},
      {"materials", {}},  // [materials.ID] tables, checked by the EOS registry
  };
  return s;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// The shortest text that reads back as the same double, written as a TOML float. toml11's
// stream output keeps 6 significant digits (5/3 became "1.66667"), so the /Parameters record
// and, until material overrides were typed, the overrides themselves lost precision.
std::string float_text(double x) {
  char b[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, x);
    if (std::strtod(b, nullptr) == x) break;
  }
  std::string t = b;
  if (std::isfinite(x) && t.find_first_of(".eE") == std::string::npos) t += ".0";
  return t;
}

std::string to_text(const toml::value& v) {
  if (v.is_string()) return v.as_string().str;
  if (v.is_floating()) return float_text(v.as_floating());
  if (v.is_array()) {  // element by element: toml11's stream would round floats to 6 digits
    std::string t = "[";
    for (const auto& e : v.as_array()) {
      if (t.size() > 1) t += ", ";
      t += e.is_string() ? "\"" + e.as_string().str + "\"" : to_text(e);
    }
    return t + "]";
  }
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

std::string resolve(const std::string& path, const std::string& directory) {
  if (path.empty() || path == "-" || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(directory) / path).lexically_normal().string();
}

// Reads a section by its declare_keys: each key, if present, replaces the default in place.
class KeyReader {
 public:
  KeyReader(Reader& r, const std::string& directory) : r_(r), directory_(directory) {}

  void number(const std::string& k, double& x) { x = r_.number(k, x); }
  void positive(const std::string& k, double& x) { x = r_.number(k, x, true); }
  void required_positive(const std::string& k, double& x, const char* unit) {
    if (!r_.has(k)) r_.fail(k, std::string("is required") + (*unit ? " " : "") + unit);
    x = r_.number(k, x, true);
  }
  template <class T>
  void integer(const std::string& k, T& x, long lo, long hi, const char* allowed) {
    const long v = r_.integer(k, static_cast<long>(x));
    if (v < lo || v > hi)
      r_.fail(k, std::string("must be ") + allowed + " (got " + std::to_string(v) + ")");
    x = static_cast<T>(v);
  }
  void boolean(const std::string& k, bool& x) { x = r_.boolean(k, x); }
  void path(const std::string& k, std::string& x) { x = resolve(r_.string(k, x), directory_); }
  void word(const std::string& k, std::string& x, std::initializer_list<const char*> words) {
    x = r_.string(k, x);
    std::string expected;
    std::size_t i = 0;
    for (const char* w : words) {
      if (x == w) return;
      if (i > 0) expected += i + 1 == words.size() ? " or " : ", ";
      expected += std::string("\"") + w + "\"";
      ++i;
    }
    r_.fail(k, "must be " + expected + " (got \"" + x + "\")");
  }
  template <class T, class Parse>
  void parsed(const std::string& k, T& x, const std::string& expected, Parse&& parse) {
    if (!r_.has(k)) return;
    const toml::value& v = r_.raw(k);
    const auto value = v.is_string() ? parse(v.as_string().str) : decltype(parse(""))();
    if (!value)
      r_.fail(k, "must be " + expected + " (got " +
                     (v.is_string() ? "\"" + to_text(v) + "\"" : to_text(v)) + ")");
    x = *value;
  }
  void length_or_word(const std::string& k, double& length, const char* word, bool& is_word) {
    if (!r_.has(k)) return;
    const toml::value& v = r_.raw(k);
    if (v.is_string()) {
      if (v.as_string().str != word)
        r_.fail(k,
                std::string("must be \"") + word + "\" or a length in m (got " + to_text(v) + ")");
      is_word = true;
      return;
    }
    is_word = false;
    length = r_.number(k, 0, true);
  }
  void lengths(const std::string& k, std::array<double, 3>& x) {
    if (!r_.has(k)) return;
    const toml::value& v = r_.raw(k);
    if (!v.is_array() || v.as_array().size() != 3)
      r_.fail(k, "must be an array of three box lengths (got " + to_text(v) + ")");
    for (std::size_t c = 0; c < 3; ++c) {
      const toml::value& e = v.as_array()[c];
      const double d = e.is_floating()  ? e.as_floating()
                       : e.is_integer() ? static_cast<double>(e.as_integer())
                                        : -1.0;
      if (!(d >= 0) || !std::isfinite(d))
        r_.fail(k, "entries must be non-negative lengths (got " + to_text(v) + ")");
      x[c] = d;
    }
  }

 private:
  Reader& r_;
  const std::string& directory_;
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
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
    throw UsageError("--set " + spec + ": expected section.key=value");
  const std::string section = spec.substr(0, dot);
  const std::string key = spec.substr(dot + 1, eq - dot - 1);
  const std::string value = spec.substr(eq + 1);
  // A misspelt --set is a command-line error (exit 2), naming the known sections or keys.
  if (!schema().count(section))
    throw UsageError("--set " + spec + ": unknown section [" + section + "] (known: " + join([] {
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

}  // namespace

std::vector<std::string> recorded_overrides(
    const std::vector<std::pair<std::string, std::string>>& parameters) {
  std::vector<std::string> out;
  for (const auto& [key, value] : parameters) {
    const auto colon = key.find(':');
    if (colon == std::string::npos) continue;
    const std::string section = key.substr(0, colon), name = key.substr(colon + 1);
    if (section.rfind("materials.", 0) == 0) {
      out.push_back(section + "." + name + "=" + value);
      continue;
    }
    if (!schema().count(section) || section == "materials") continue;
    const auto& keys = schema().at(section);
    if (std::find(keys.begin(), keys.end(), name) == keys.end()) continue;
    if (section == "run" && (name == "ic" || name == "output_dir")) continue;
    out.push_back(section + "." + name + "=" + value);
  }
  return out;
}

std::vector<std::string> Scene::effects() const {
  std::vector<std::string> e;
  if (hydro) e.push_back("hydro");
  if (artificial_viscosity) e.push_back("artificial_viscosity");
  if (artificial_conductivity) e.push_back("artificial_conductivity");
  if (self_gravity) e.push_back("self_gravity");
  if (strength) e.push_back("strength");
  if (fracture) e.push_back("fracture");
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
          throw InputError(
              name, "[materials." + id_text + "]: a material is named by its SWIFT ID (0-999)");
        if (!mat.is_table()) throw InputError(name, "[materials." + id_text + "] must be a table");
        eos::MaterialKeys& entries = s.materials[id];
        for (const auto& [k, v] : mat.as_table()) {
          // Numbers as numbers, everything else as its text (the registry names what it
          // expected).
          if (v.is_floating())
            entries[k] = v.as_floating();
          else if (v.is_integer())
            entries[k] = static_cast<double>(v.as_integer());
          else
            entries[k] = v.is_string() ? v.as_string().str : to_text(v);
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
  // Each present section read by its declaration; an absent one stays std::nullopt (the
  // effect off), except [run], which is required.
  auto read = [&](const std::string& sec, auto& config) {
    static const toml::table empty;
    const toml::table* t = section(sec);
    Reader r(t ? *t : empty, name);
    r.named(sec);
    KeyReader k(r, directory);
    declare_keys(k, config);
  };
  auto optional = [&](const std::string& sec, auto& slot) {
    if (!section(sec)) return;
    typename std::remove_reference_t<decltype(slot)>::value_type config;
    read(sec, config);
    slot = config;
  };
  if (!section("run")) throw InputError(name, "[run] t_end is required");
  read("run", s.run);
  optional("box", s.box);
  optional("hydro", s.hydro);
  optional("artificial_viscosity", s.artificial_viscosity);
  optional("artificial_conductivity", s.artificial_conductivity);
  optional("self_gravity", s.self_gravity);
  optional("damping", s.damping);
  optional("strength", s.strength);
  optional("fracture", s.fracture);
  if (s.strength && !s.hydro) throw InputError(name, "[strength] needs [hydro]");
  if (s.fracture && !s.strength)
    throw InputError(name, "[fracture] needs [strength] (damage acts on the solids' stress)");
  if (s.artificial_viscosity && !s.hydro)
    throw InputError(name, "[artificial_viscosity] needs [hydro]");
  if (s.artificial_conductivity && !s.hydro)
    throw InputError(name, "[artificial_conductivity] needs [hydro]");
  // eta = 10 is ~25 000 neighbours in 3D; above it a typo (1e308 ran into a NaN density at
  // step 0 instead of an error naming the key).
  if (s.hydro && s.hydro->eta > 10)
    throw InputError(name, "[hydro] eta must be at most 10 (got " + float_text(s.hydro->eta) +
                               "; 1.2-1.6 is usual: h = eta (m/rho)^(1/d))");
  if (s.hydro && s.hydro->h_min > s.hydro->h_max)
    throw InputError(name, "[hydro] h_min (" + float_text(s.hydro->h_min) + " m) is above h_max (" +
                               float_text(s.hydro->h_max) + " m)");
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
  // "-": the scene from standard input (PRODUCT.md); its relative paths are then the current
  // folder's, as a file's are its folder's.
  if (io::is_stream(path)) return parse_scene(io::read_standard_input(), "-", ".", overrides);
  const std::string text = io::read_file(path);
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  return parse_scene(text, path, dir, overrides);
}

}  // namespace sph::scene
