// Fuzzing the two readers of outside input (issue 25): mutated snapshot files through the
// snapshot reader and mutated scenes through the scene parser. Each input must be either
// accepted or refused with an InputError (a message naming the file); any other exception,
// a crash or a hang (ctest's timeout) fails. The mutations are drawn from a fixed seed, so a
// failure reproduces; SPH_FUZZ_INPUTS sets how many (scripts/fuzz.sh runs many more, under
// AddressSanitizer and UndefinedBehaviorSanitizer).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/eos/material_ids.hpp"
#include "sph/eos/materials.hpp"
#include "sph/icgen/test_problems.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"
#include "support/temp_dir.hpp"

#ifndef SPH_SOURCE_DIR
#error "SPH_SOURCE_DIR must name the source tree (tests/CMakeLists.txt)"
#endif

namespace {

std::size_t inputs(std::size_t fallback) {
  const char* e = std::getenv("SPH_FUZZ_INPUTS");
  return e ? static_cast<std::size_t>(std::strtoull(e, nullptr, 10)) : fallback;
}

// SPH_FUZZ_FIRST=K: inputs before K are drawn (the stream stays the same) but not read, so
// that scripts/fuzz.sh can spread a long run over processes. HDF5 1.10 does not recover all
// of its state from damaged files read one after another in one process: a stack smash in
// its H5T__bit_get_d, at a point that varies from run to run (seen after 64 files, inputs
// 7700-7763, and after ~10^4); any one of those files alone is refused cleanly, as a program
// reads it.
std::size_t first_input(std::size_t fallback = 0) {
  const char* e = std::getenv("SPH_FUZZ_FIRST");
  return e ? static_cast<std::size_t>(std::strtoull(e, nullptr, 10)) : fallback;
}

// SPH_FUZZ_DUMP=K writes input K to `file` in the working folder, to reproduce a failure.
void dump_if_asked(std::size_t t, const std::string& input, const char* file) {
  const char* e = std::getenv("SPH_FUZZ_DUMP");
  if (e && std::strtoull(e, nullptr, 10) == t) std::ofstream(file, std::ios::binary) << input;
}

// The lines of a scene that give a key nan or inf (outside comments).
std::vector<std::string> non_finite_lines(const std::string& text) {
  std::vector<std::string> found;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    const auto eq = l.find('=');
    if (eq == std::string::npos || l.find('#') < eq) continue;
    const std::string v = l.substr(eq + 1);
    for (const char* bad : {" nan", " inf", " -inf", " +inf"})
      if (v.rfind(bad, 0) == 0) found.push_back(l);
  }
  return found;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One mutation of a byte string: overwrite, flip bits, truncate, duplicate or delete a
// stretch. Half the positions fall in the first 4 kB, where HDF5 keeps its superblock and
// the first object headers.
std::string mutate_bytes(std::string b, std::mt19937_64& rng) {
  if (b.empty()) return b;
  auto position = [&] {
    const std::size_t head = std::min<std::size_t>(b.size(), 4096);
    return (rng() & 1) ? rng() % head : rng() % b.size();
  };
  const int kinds = 1 + static_cast<int>(rng() % 3);
  for (int k = 0; k < kinds; ++k) {
    switch (rng() % 5) {
      case 0:  // overwrite 1-8 bytes
        for (std::size_t i = position(), n = 1 + rng() % 8; n-- && i < b.size(); ++i)
          b[i] = static_cast<char>(rng());
        break;
      case 1:  // flip one bit
        b[position()] ^= static_cast<char>(1u << (rng() % 8));
        break;
      case 2:  // truncate
        b.resize(position());
        if (b.empty()) return b;
        break;
      case 3: {  // duplicate a stretch in place
        const std::size_t i = position(), n = std::min<std::size_t>(1 + rng() % 64, b.size() - i);
        b.insert(i, b.substr(i, n));
        break;
      }
      default: {  // delete a stretch
        const std::size_t i = position(), n = std::min<std::size_t>(1 + rng() % 64, b.size() - i);
        b.erase(i, n);
        if (b.empty()) return b;
      }
    }
  }
  return b;
}

TEST(FuzzReaders, MutatedSnapshotsAreReadOrRefusedWithTheFileNamed) {
  sph::icgen::SodSpec sod;
  sod.resolution = 40;
  const std::vector<std::string> seeds = {sph::io::snapshot_to_bytes(sph::icgen::make_sod(sod))};
  sph::io::ReadOptions ro;
  ro.check = sph::eos::check_material_ids;
  // HDF5's own error stack would print for every refused file (the programs switch it off,
  // app/program.cpp).
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  // Through a file, as sphrun and analyze read one. (The in-memory image that standard input
  // goes through gives the same answers; after a few hundred refused images in one process
  // HDF5 1.10 reports "infinite loop closing library" at exit, its own leak in
  // H5LTopen_file_image, harmless to a program that reads one.)
  // A new name for each input: after a damaged file whose close fails, HDF5 1.10 keeps it open
  // and answers the next open of the same name from that stale state.
  const sph::test::TempDir dir;
  std::mt19937_64 rng(20261224);
  std::size_t accepted = 0, refused = 0;
  // Inputs 3000-3999 by default (1000 files, a range over which HDF5's state never failed
  // here, above): input 3882 hung the reader before open_group (a loop over a garbage
  // attribute count).
  const std::size_t first = first_input(3000);
  const std::size_t n = inputs(4000);
  for (std::size_t t = 0; t < n; ++t) {
    const std::string input = mutate_bytes(seeds[t % seeds.size()], rng);
    dump_if_asked(t, input, "fuzz_input.h5");
    if (t < first) continue;
    const std::string file = dir.file("fuzz_" + std::to_string(t) + ".h5");
    try {
      {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out << input;
      }
      sph::io::read_snapshot(file, ro);
      ++accepted;
    } catch (const sph::InputError& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind(file, 0), 0u) << "input " << t << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "input " << t << " (" << input.size()
                    << " bytes): not an InputError: " << e.what();
    }
    std::filesystem::remove(file);
  }
  std::printf("mutated snapshots %zu to %zu: %zu read, %zu refused\n", first, n - 1, accepted,
              refused);
  EXPECT_GT(refused, 0u);
}

// Values a scene should never take silently, and tokens that break the TOML.
const std::vector<std::string> kTokens = {"nan",
                                          "inf",
                                          "-inf",
                                          "-1",
                                          "0",
                                          "1e308",
                                          "-1e308",
                                          "1e-320",
                                          "\"\"",
                                          "\"x\"",
                                          "[]",
                                          "[1,",
                                          "{}",
                                          "true",
                                          "false",
                                          "[1, 2, 3, 4]",
                                          "9223372036854775808",
                                          "-0.0",
                                          "0x7fff",
                                          "1_0",
                                          "\"nan\"",
                                          "'''",
                                          "[[a]]",
                                          "= 1",
                                          "2026-12-24"};

std::string mutate_scene(const std::string& text, std::mt19937_64& rng) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  if (lines.empty()) lines.push_back("");
  const int kinds = 1 + static_cast<int>(rng() % 2);
  for (int k = 0; k < kinds; ++k) {
    const std::size_t i = rng() % lines.size();
    std::string& l = lines[i];
    switch (rng() % 6) {
      case 0:
      case 1: {  // a value replaced by a hostile token
        const auto eq = l.find('=');
        if (eq != std::string::npos)
          l = l.substr(0, eq + 1) + " " + kTokens[rng() % kTokens.size()];
        break;
      }
      case 2:  // a line deleted
        lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
        if (lines.empty()) lines.push_back("");
        break;
      case 3:  // a line repeated (duplicate key or table)
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), l);
        break;
      case 4: {  // a section the scene lacks, or an unknown one
        static const char* sections[] = {"[strength]", "[fracture]",      "[self_gravity]",
                                         "[box]",      "[damping]",       "[artificial_viscosity]",
                                         "[bogus]",    "[materials.900]", "[materials.x]"};
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), sections[rng() % 9]);
        break;
      }
      default:  // a byte changed
        if (!l.empty()) l[rng() % l.size()] = static_cast<char>(rng() % 128);
    }
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(FuzzReaders, MutatedScenesAreParsedOrRefusedWithTheFileNamed) {
  const std::string root = SPH_SOURCE_DIR;
  std::vector<std::string> seeds;
  for (const char* s :
       {"samples/sod/scene.toml", "samples/sod/scene3d.toml", "samples/sedov/scene.toml",
        "samples/giant-impact/scene.toml", "samples/planetesimal-disruption/scene.toml",
        "samples/comet-on-ice/scene.toml"}) {
    seeds.push_back(read_text(root + "/" + s));
    ASSERT_FALSE(seeds.back().empty()) << s;
  }
  std::mt19937_64 rng(20261225);
  std::size_t accepted = 0, refused = 0;
  const std::size_t n = inputs(5000);
  for (std::size_t t = 0; t < n; ++t) {
    const std::string input = mutate_scene(seeds[t % seeds.size()], rng);
    dump_if_asked(t, input, "fuzz_input.toml");
    if (t < first_input()) continue;
    try {
      const sph::scene::Scene scene =
          sph::scene::parse_scene(input, "fuzz.toml", root + "/samples/sod");
      // The materials as a run configures them (step_recipe.cpp): their keys are checked there.
      sph::eos::Materials materials = sph::eos::Materials::with_builtins();
      for (const auto& [id, keys] : scene.materials)
        materials.configure(id, keys, "fuzz.toml [materials." + std::to_string(id) + "]",
                            scene.directory);
      ++accepted;
      // A key given a non-finite number is never taken (comments aside).
      for (const std::string& l : non_finite_lines(input))
        ADD_FAILURE() << "input " << t << ": accepted " << l;
    } catch (const sph::InputError& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind("fuzz.toml", 0), 0u)
          << "input " << t << ": " << e.what() << "\n"
          << input;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "input " << t << ": not an InputError: " << e.what() << "\n" << input;
    }
  }
  std::printf("%zu mutated scenes: %zu parsed, %zu refused\n", n, accepted, refused);
  EXPECT_GT(refused, 0u);
}

}  // namespace
