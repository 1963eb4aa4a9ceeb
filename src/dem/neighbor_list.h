#pragma once
// Verlet neighbour list with a skin, built from a uniform cell grid in O(N).
//
// Each build sorts the particles into cell order (neighbours become neighbours in memory),
// then lists, for every particle i, the particles j > i within r_i + r_j + skin. The list is
// rebuilt when some particle has moved more than skin/2 since the last build: two particles then
// approach by at most `skin`, so no pair that comes into contact can be missing from the list.
//
// The tangential spring of each pair lives in flat arrays aligned with the list (LAMMPS' layout),
// with a `touching` flag whose 0 -> 1 transition is the onset of a collision, and the stamp of the
// step at which the pair last came apart (impact_sink.h), so that a re-contact can be told from a
// new collision. A rebuild carries the springs of touching pairs and the stamps of parted ones
// over to the new list and order.
//
// Optionally the z axis is periodic (a slice of a long tumbling pot): each build wraps the
// positions into [z0, z0 + period), the grid wraps along z, and each pair stores the image shift
// that brings j next to i (z_i - z_j + shift_z is the minimum-image separation until the next
// build: positions are wrapped only at builds, so the shift stays valid between them).
#include <cstdint>
#include <functional>
#include <vector>

#include "dem/particles.h"

namespace millopt::dem {

class NeighborList {
 public:
  // skin [m] > 0. threads >= 1: the pair loop is split into that many contiguous ranges of
  // roughly equal pair count.
  NeighborList(double skin, int threads);

  // Makes z periodic with this period [m] and lower bound; the period must hold at least three
  // cells (2 x largest radius + skin each), checked at the next build.
  void set_periodic_z(double period, double lower);
  bool periodic() const { return period_ > 0.0; }

  double skin() const { return skin_; }
  int threads() const { return threads_; }

  // The positions at the last build [m]: a rebuild is due when some particle has moved more
  // than skin/2 from them.
  const double* reference_x() const { return ref_x_.data(); }
  const double* reference_y() const { return ref_y_.data(); }
  const double* reference_z() const { return ref_z_.data(); }

  // Sorts `p` into cell order, calls `on_permute(order)` so that per-particle data outside
  // Particles follows (new index k holds old particle order[k]), and rebuilds the list.
  using PermuteCallback = std::function<void(const std::vector<std::uint32_t>&)>;
  // Runs beside the particles' own permutation, on another thread. `now` is the step's stamp
  // (impact_sink.h): partings more than `parting_memory` steps before it are not carried over
  // (nobody asks for them: impact_ledger.h's hold), which keeps the carry-over to the pairs that
  // touch or have just come apart.
  void build(Particles& p, const PermuteCallback& on_permute, std::uint32_t now = 0,
             std::uint32_t parting_memory = UINT32_MAX);

  // The pairs of particle i: indices [begin(i), end(i)) into partner/spring/touching.
  std::uint32_t begin(std::size_t i) const { return offsets_[i]; }
  std::uint32_t end(std::size_t i) const { return offsets_[i + 1]; }
  std::size_t pair_count() const { return partner.size(); }

  // Particle range [range_begin(t), range_end(t)) handled by thread t, and the highest
  // partner index + 1 its pairs touch (the end of its halo, see engine.h).
  std::size_t range_begin(int t) const { return range_[t]; }
  std::size_t range_end(int t) const { return range_[t + 1]; }
  std::size_t touch_end(int t) const { return touch_end_[t]; }

  long builds() const { return builds_; }

  // The list as the last build left it (pairs, springs, offsets, reference positions, thread
  // ranges), for a checkpoint: a loaded list goes on as this one would. The cell grid is not
  // kept: each build makes its own. load() refuses another skin, thread count or period.
  void save(StateWriter& w) const;
  void load(StateReader& r);

  std::vector<std::uint32_t> owner, partner;     // i and j of each pair (i < j)
  std::vector<double> spring_x, spring_y, spring_z;  // tangential displacement [m]
  std::vector<std::uint8_t> touching;            // 1 while the pair is in contact
  // Stamp of the step at which the pair last came apart (0: not since it was listed). A separate
  // array, not a countdown in `touching`: the pair loop then writes it only when a contact ends,
  // and reads it only when one starts.
  std::vector<std::uint32_t> parted;
  std::vector<double> shift_z;                   // periodic z only: image shift of each pair [m]

 private:
  void sort_into_cells(Particles& p, std::vector<std::uint32_t>& order, const PermuteCallback& on_permute);
  void list_pairs(const Particles& p);
  struct PairBuffer;
  template <bool Wrap>
  void list_range(const Particles& p, std::size_t lo, std::size_t hi, PairBuffer& b);
  void split_ranges(std::size_t n);

  double skin_;
  int threads_;
  double period_ = 0.0, period_lower_ = 0.0;
  long builds_ = 0;
  std::vector<std::uint32_t> offsets_;
  std::vector<double> ref_x_, ref_y_, ref_z_;
  std::vector<std::size_t> range_, touch_end_;
  // Cell grid of the last build.
  double cell_size_ = 0.0;
  double origin_[3] = {0, 0, 0};
  int dims_[3] = {0, 0, 0};
  std::vector<std::uint32_t> cell_start_, cell_of_;
  // Per thread, the pairs it listed at the last build (kept to reuse their storage).
  struct PairBuffer {
    std::vector<std::uint32_t> partner;
    std::vector<double> shift;
  };
  std::vector<PairBuffer> buffers_;
  // Kept between builds so that a rebuild allocates nothing once the sizes settle: the touching
  // pairs and recent partings of the list before (old indices, spring, stamp), the cell order and
  // scratch indices.
  struct Carried {
    std::uint32_t a, b, parted;
    std::uint8_t touching;
    double x, y, z;
  };
  std::vector<Carried> carried_;
  std::vector<std::uint32_t> order_, sorted_cell_, scratch_;
};

}  // namespace millopt::dem
