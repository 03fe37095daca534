#pragma once
// A run's particles over the ranks, step by step: the decomposition (key tree, domains by
// cost, migration), the SPH halos and their refresh between the stages of a step. After
// decompose() a rank holds its domain's particles in the global (key, ID) order; after
// exchange_halos() also the halos, merged into that order, with owned() telling them apart;
// refresh_halos() sends the owners' new values of chosen fields to every rank holding them as
// halos (the densities and pressures the force loop reads of its neighbours). One rank: no
// halos, and decompose() is the serial sort.
#include <cstdint>
#include <span>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/core/sfc.hpp"
#include "sph/parallel/domains.hpp"
#include "sph/parallel/halos.hpp"

namespace sph::parallel {

struct DomainOptions {
  std::int64_t bucket_size = 64;  ///< most particles per leaf of the key tree
  double reach = 1.1;             ///< halo reach over H (the density loop's search margin)
  RebalancePolicy policy;         ///< when to move the domains' boundaries
  Period period{};                ///< periodic box sides (0: open axis)
};

class Domain {
 public:
  explicit Domain(Communicator comm, DomainOptions options = {});

  /// Keys from the global box, the key tree, domains moved if the policy says so (always on
  /// the first call), particles migrated; drops halos first. Cost per particle: its
  /// neighbour count when `p` has one, else 1. Collective.
  void decompose(Particles& p);
  /// Halos for the owned particles' support radii `support` (one each; the halo search
  /// reaches `reach` times them). Collective.
  void exchange_halos(Particles& p, std::span<const double> support);
  /// Send this rank's current `fields` of the particles others hold as halos. Collective.
  void refresh_halos(Particles& p, std::span<const Field> fields) const;
  /// The same for an array of values beside the particles held, `width` per particle
  /// (owners' entries to the halos' places). Collective.
  void refresh_values(std::span<double> values, std::size_t width = 1) const;
  /// The other way: each halo's entry goes back to its owner, which keeps the smallest of its
  /// own and every halo copy's (an exact minimum). Collective.
  void reduce_min_to_owners(std::span<std::int8_t> values) const;
  /// Keep only this rank's own particles (in order).
  void drop_halos(Particles& p);

  /// 1 for this rank's own particles, 0 for halos (one entry per particle held; all 1
  /// without halos).
  std::span<const std::uint8_t> owned() const { return owned_; }
  bool has_halos() const { return halo_count_ > 0; }
  std::size_t halo_count() const { return halo_count_; }
  /// Each held particle's key (global box), ascending.
  const std::vector<std::uint64_t>& keys() const { return keys_; }
  const BoundingBox& box() const { return box_; }
  const Domains& domains() const { return domains_; }
  const Communicator& comm() const { return comm_; }
  /// The support radius of each owned particle when the halos were found (in the owned
  /// particles' order; reach applies to these): one whose support has since grown past
  /// reach x this needs new halos.
  std::span<const double> halo_support() const { return halo_support_; }
  double reach() const { return options_.reach; }

 private:
  Communicator comm_;
  DomainOptions options_;
  BoundingBox box_;
  KeyTree tree_;
  Domains domains_;
  bool have_domains_ = false;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint8_t> owned_;
  std::vector<double> halo_support_;
  std::size_t halo_count_ = 0;
  // The refresh's lists: positions (in the held order) of what goes to each rank, and where
  // what comes from each rank lands.
  std::vector<std::vector<std::size_t>> send_to_, receive_at_;
};

}  // namespace sph::parallel
