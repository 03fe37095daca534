#include "sph/parallel/snapshot_output.hpp"

#include <optional>
#include <stdexcept>

#include "sph/io/atomic_file.hpp"
#include "sph/io/disk_space.hpp"
#include "sph/io/streams.hpp"
#include "sph/parallel/agreement.hpp"
#include "sph/parallel/migration.hpp"

namespace sph::parallel {
namespace {

// What each rank writes: its rows, its entries of each pool, its datasets' bytes, and which
// fields it holds (the same on every rank, or the collective calls would not match).
struct Layout {
  io::FilePart part;
  std::uint64_t dataset_bytes = 0;
};

Layout layout_of(const Particles& p, const Communicator& comm, const std::vector<Field>& extra,
                 const std::vector<Field>& excluded) {
  // Per rank: rows, bytes, then per field whether it is held and its pool's size.
  std::vector<std::int64_t> mine{static_cast<std::int64_t>(p.size()),
                                 static_cast<std::int64_t>(io::dataset_bytes(p, extra, excluded))};
  for (const auto& fi : all_fields()) {
    const bool held = p.has(fi.field);
    mine.push_back(held ? 1 : 0);
    mine.push_back(held && fi.kind == FieldKind::pool
                       ? static_cast<std::int64_t>(p.pool(fi.field).size())
                       : 0);
  }
  const std::size_t width = mine.size();
  const auto all = comm.gather_all(mine);
  const auto of = [&](int r, std::size_t k) {
    return static_cast<std::uint64_t>(all[static_cast<std::size_t>(r) * width + k]);
  };
  Layout layout;
  io::FilePart& part = layout.part;
  for (int r = 0; r < comm.size(); ++r) {
    if (r == comm.rank()) part.first_row = part.total_rows;
    part.total_rows += of(r, 0);
    part.largest_share = std::max(part.largest_share, of(r, 0));
    layout.dataset_bytes += of(r, 1);
    for (std::size_t f = 0; f < field_count; ++f) {
      if (of(r, 2 + 2 * f) != of(0, 2 + 2 * f))
        throw std::logic_error("parallel::write_snapshot: rank " + std::to_string(r) +
                               " holds other fields than rank 0 (" +
                               std::string(all_fields()[f].name) + ")");
      auto& pool = part.pools[f];
      const std::uint64_t entries = of(r, 3 + 2 * f);
      if (r == comm.rank()) pool.first = pool.total;
      pool.total += entries;
      pool.largest = std::max(pool.largest, entries);
    }
  }
  return layout;
}

}  // namespace

void write_snapshot(const std::string& path, const io::Snapshot& local, const Communicator& comm,
                    const std::vector<Field>& extra, const std::vector<Field>& excluded,
                    std::uint64_t piece_bytes) {
  if (!comm.distributed() && piece_bytes == io::default_piece_bytes) {
    io::write_snapshot(path, local, extra, excluded);
    return;
  }
  if (io::is_stream(path) || (comm.distributed() && !io::collective_writes_available())) {
    io::Snapshot whole;
    whole.header = local.header;
    whole.parameters = local.parameters;
    whole.particles = gather_to_root(local.particles, comm);
    agreed(comm, [&] {
      if (comm.root()) io::write_snapshot(path, whole, extra, excluded);
    });
    return;
  }
  Layout layout = layout_of(local.particles, comm, extra, excluded);
  layout.part.piece_bytes = piece_bytes;
  layout.part.collective = comm.distributed();
  // Rank 0 makes the temporary (it checks the folder) and the space check for the whole file.
  std::optional<io::AtomicOutput> out;
  std::string temporary;
  agreed(comm, [&] {
    if (!comm.root()) return;
    out.emplace(path);
    io::require_space(out->temporary_path(), io::estimated_file_bytes_for(layout.dataset_bytes),
                      path);
    temporary = out->temporary_path();
  });
  temporary = comm.first_message(temporary);
  agreed(comm,
         [&] { io::write_snapshot_part(temporary, path, local, layout.part, extra, excluded); });
  agreed(comm, [&] {
    if (comm.root()) out->commit();
  });
}

}  // namespace sph::parallel
