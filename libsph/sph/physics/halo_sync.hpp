#pragma once
// What a physics stage needs of the other MPI ranks while it runs (issue 22): a stage whose
// passes read their neighbours' results of an earlier pass (the interface density's sweeps,
// the strength stage's correction matrices and stress) refreshes the halos' copies from their
// owners between the passes. The step builds one from its parallel::Domain; one process
// passes none. Every member is collective.
#include <cstddef>
#include <functional>
#include <span>

#include "sph/core/fields.hpp"

namespace sph::physics {

struct HaloSync {
  /// The owners' entries of an array beside the particles held (`width` values per particle,
  /// particle i's at [i width, (i + 1) width)) to the halos' entries.
  std::function<void(std::span<double> values, std::size_t width)> refresh;
  /// The owners' values of these fields to their halos.
  std::function<void(std::span<const Field> fields)> refresh_fields;
  /// The largest of a value over the ranks.
  std::function<double(double)> max;
};

}  // namespace sph::physics
