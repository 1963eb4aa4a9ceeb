#include "dem/neighbor_list.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace millopt::dem {

NeighborList::NeighborList(double skin, int threads) : skin_(skin), threads_(threads) {
  if (!(skin > 0.0) || !std::isfinite(skin)) throw std::invalid_argument("neighbour skin must be positive, in m");
  if (threads < 1) throw std::invalid_argument("thread count must be at least 1");
  buffers_.resize(static_cast<std::size_t>(threads));
}

void NeighborList::set_periodic_z(double period, double lower) {
  if (!(period > 0.0) || !std::isfinite(period) || !std::isfinite(lower))
    throw std::invalid_argument("periodic length must be positive and finite, in m");
  period_ = period;
  period_lower_ = lower;
}

void NeighborList::sort_into_cells(Particles& p, std::vector<std::uint32_t>& order, const PermuteCallback& on_permute) {
  const std::size_t n = p.size();
  cell_size_ = 2.0 * p.max_radius() + skin_;
  if (periodic()) {
    if (period_ < 3.0 * cell_size_)
      throw std::invalid_argument("periodic length " + std::to_string(period_) + " m holds fewer than 3 neighbour cells of " +
                                  std::to_string(cell_size_) + " m");
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (std::size_t i = 0; i < n; ++i) p.z[i] -= period_ * std::floor((p.z[i] - period_lower_) / period_);
  }
  // The bounding box, cell of each particle and the wrap are each one pass; in parallel.
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  const std::vector<double>* coord[3] = {&p.x, &p.y, &p.z};
#pragma omp parallel num_threads(threads_)
  {
    double tlo[3] = {INFINITY, INFINITY, INFINITY}, thi[3] = {-INFINITY, -INFINITY, -INFINITY};
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        tlo[k] = std::min(tlo[k], (*coord[k])[i]);
        thi[k] = std::max(thi[k], (*coord[k])[i]);
      }
#pragma omp critical(neighbor_list_box)
    for (int k = 0; k < 3; ++k) {  // min and max are exact: the order of the merge does not matter
      lo[k] = std::min(lo[k], tlo[k]);
      hi[k] = std::max(hi[k], thi[k]);
    }
  }
  std::size_t total = 1;
  double inv[3];
  for (int k = 0; k < 3; ++k) {
    origin_[k] = lo[k];
    const double span = hi[k] - lo[k];
    if (!std::isfinite(span)) throw std::runtime_error("non-finite particle position in neighbour search");
    // Cap the grid at 2^21 cells per axis product; a sparse, huge box just gets bigger cells.
    dims_[k] = std::max(1, static_cast<int>(std::min(span / cell_size_, 4096.0)) + 1);
    inv[k] = 1.0 / cell_size_;
    if (k == 2 && periodic()) {  // whole cells of at least cell_size_ around the period
      origin_[k] = period_lower_;
      dims_[k] = static_cast<int>(std::min(period_ / cell_size_, 4096.0));
      inv[k] = dims_[k] / period_;
    }
    total *= static_cast<std::size_t>(dims_[k]);
  }
  if (total > (std::size_t{1} << 24)) throw std::runtime_error("neighbour grid too large: particles spread too far");
  cell_of_.resize(n);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = std::min(dims_[k] - 1, static_cast<int>(((*coord[k])[i] - origin_[k]) * inv[k]));
    cell_of_[i] = static_cast<std::uint32_t>((c[2] * dims_[1] + c[1]) * dims_[0] + c[0]);
  }
  // Counting sort by cell: stable, so the order is a pure function of the positions.
  cell_start_.assign(total + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
  order.resize(n);
  std::vector<std::uint32_t>& fill = scratch_;
  fill.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  std::vector<std::uint32_t>& sorted_cell = sorted_cell_;
  sorted_cell.resize(n);
  // The particles on one thread, the caller's per-particle data (a boundary's contact history,
  // about as large) on another.
#pragma omp parallel sections num_threads(std::min(threads_, 2))
  {
#pragma omp section
    {
      p.permute(order);
      for (std::size_t k = 0; k < n; ++k) sorted_cell[k] = cell_of_[order[k]];
    }
#pragma omp section
    if (on_permute) on_permute(order);
  }
  cell_of_.swap(sorted_cell);
}

// Lists the pairs of particles [lo, hi) into `b`, and each one's end offset (within b) into
// offsets_. The cells of one grid row are contiguous, and so are their particles: the inner loop
// runs over a plain index range, writes every candidate j and keeps it by advancing the count
// (no branch on the distance test, which is about as often true as false).
template <bool Wrap>
void NeighborList::list_range(const Particles& p, std::size_t lo, std::size_t hi, PairBuffer& b) {
  const double *__restrict x = p.x.data(), *__restrict y = p.y.data(), *__restrict z = p.z.data();
  const double* __restrict radius = p.radius.data();
  const std::uint32_t *__restrict cell_of = cell_of_.data(), *__restrict cell_start = cell_start_.data();
  std::uint32_t* __restrict offsets = offsets_.data();
  const int nx = dims_[0], ny = dims_[1], nz = dims_[2];
  const double skin = skin_, period = period_, half_period = 0.5 * period_;
  b.partner.resize(b.partner.capacity());  // room as large as the last build's, kept between builds
  if (Wrap) b.shift.resize(b.partner.size());
  std::size_t count = 0;
  for (std::size_t i = lo; i < hi; ++i) {
    const std::uint32_t c = cell_of[i];
    const int cx = static_cast<int>(c % nx), cy = static_cast<int>((c / nx) % ny), cz = static_cast<int>(c / (nx * ny));
    // Periodic: the three layers cz-1, cz, cz+1 modulo nz (distinct: nz >= 3).
    const int z_first = Wrap ? cz - 1 : std::max(0, cz - 1), z_last = Wrap ? cz + 1 : std::min(nz - 1, cz + 1);
    const double xi = x[i], yi = y[i], zi = z[i], ri = radius[i];
    for (int zl = z_first; zl <= z_last; ++zl)
      for (int row_y = std::max(0, cy - 1); row_y <= std::min(ny - 1, cy + 1); ++row_y) {
        const int cell_z = Wrap ? (zl + nz) % nz : zl;
        const std::size_t row = (static_cast<std::size_t>(cell_z) * ny + row_y) * nx;
        const std::size_t first = row + std::max(0, cx - 1), last = row + std::min(nx - 1, cx + 1);
        const std::uint32_t j_begin = std::max<std::uint32_t>(cell_start[first], static_cast<std::uint32_t>(i + 1));
        const std::uint32_t j_end = cell_start[last + 1];
        if (j_begin >= j_end) continue;
        if (b.partner.size() < count + (j_end - j_begin)) {
          b.partner.resize(2 * (count + (j_end - j_begin)));
          if (Wrap) b.shift.resize(b.partner.size());
        }
        std::uint32_t* __restrict out = b.partner.data();
        double* __restrict out_shift = b.shift.data();
        for (std::uint32_t j = j_begin; j < j_end; ++j) {
          const double dx = xi - x[j], dy = yi - y[j], dz_raw = zi - z[j];
          const double shift = !Wrap ? 0.0 : dz_raw > half_period ? -period : dz_raw < -half_period ? period : 0.0;
          const double dz = dz_raw + shift, cut = ri + radius[j] + skin;
          out[count] = j;
          if (Wrap) out_shift[count] = shift;
          count += dx * dx + dy * dy + dz * dz < cut * cut;
        }
      }
    offsets[i + 1] = static_cast<std::uint32_t>(count);  // within the range, for now
  }
  b.partner.resize(count);
  if (Wrap) b.shift.resize(count);
}

void NeighborList::list_pairs(const Particles& p) {
  const std::size_t n = p.size();
  const bool wrap = periodic();
  // One pass: each thread lists the pairs of a contiguous range of particles into its own buffer,
  // and the buffers, in range order, are the list (the same for any thread count).
  offsets_.assign(n + 1, 0);
#pragma omp parallel num_threads(threads_)
  {
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num()), T = static_cast<std::size_t>(omp_get_num_threads());
    const auto start = [n, T](std::size_t s) { return n * s / T; };  // of thread s's range
    const std::size_t lo = start(t), hi = start(t + 1);
    PairBuffer& b = buffers_[t];
    if (wrap) list_range<true>(p, lo, hi, b);
    else list_range<false>(p, lo, hi, b);
#pragma omp barrier
#pragma omp single
    {
      std::uint32_t base = 0;
      for (std::size_t s = 0; s < T; ++s) {
        for (std::size_t i = start(s); i < start(s + 1); ++i) offsets_[i + 1] += base;
        base += static_cast<std::uint32_t>(buffers_[s].partner.size());
      }
      partner.resize(base);
      owner.resize(base);
      shift_z.assign(wrap ? base : 0, 0.0);
    }
    std::copy(b.partner.begin(), b.partner.end(), partner.begin() + offsets_[lo]);
    if (wrap) std::copy(b.shift.begin(), b.shift.end(), shift_z.begin() + offsets_[lo]);
    for (std::size_t i = lo; i < hi; ++i)
      std::fill(owner.begin() + offsets_[i], owner.begin() + offsets_[i + 1], static_cast<std::uint32_t>(i));
  }
}

void NeighborList::split_ranges(std::size_t n) {
  range_.assign(threads_ + 1, n);
  touch_end_.assign(threads_, 0);
  range_[0] = 0;
  // Equal shares of the work, counted as pairs plus one per particle (the wall loop).
  const double total = static_cast<double>(offsets_[n]) + static_cast<double>(n);
  std::size_t i = 0;
  for (int t = 1; t < threads_; ++t) {
    const double target = total * t / threads_;  // NOLINT
    while (i < n && static_cast<double>(offsets_[i] + i) < target) ++i;
    range_[t] = i;
  }
#pragma omp parallel for schedule(static, 1) num_threads(threads_)
  for (int t = 0; t < threads_; ++t) {
    std::size_t hi = range_[t + 1];
    for (std::size_t k = offsets_[range_[t]]; k < offsets_[range_[t + 1]]; ++k)
      hi = std::max<std::size_t>(hi, partner[k] + 1);
    touch_end_[t] = hi;
  }
}

void NeighborList::build(Particles& p, const PermuteCallback& on_permute, std::uint32_t now, std::uint32_t parting_memory) {
  const std::size_t n = p.size();
  // Of the old list only the touching pairs' springs and the recent partings outlive it. They are
  // gathered first, and the new list is then written into the old one's arrays: a rebuild holds
  // one list and those pairs, not two lists, and once the sizes settle it allocates nothing.
  // Building a new list beside the old one and then freeing that made the resident set of a real
  // run 1.15 kB a ball, half of it holes in the heap (bench/README.md, "Resident memory").
  carried_.clear();
  if (offsets_.size() == n + 1)
    for (std::size_t a = 0; a < n; ++a)
      for (std::uint32_t q = offsets_[a]; q < offsets_[a + 1]; ++q) {
        const bool recent = parted[q] != 0 && now - parted[q] <= parting_memory;
        if (touching[q] || recent)
          carried_.push_back({static_cast<std::uint32_t>(a), partner[q], recent ? parted[q] : 0u, touching[q],
                              spring_x[q], spring_y[q], spring_z[q]});
      }
  sort_into_cells(p, order_, on_permute);
  list_pairs(p);
  const std::size_t pairs = partner.size();
  spring_x.assign(pairs, 0.0);
  spring_y.assign(pairs, 0.0);
  spring_z.assign(pairs, 0.0);
  touching.assign(pairs, 0);
  parted.assign(pairs, 0);
  if (!carried_.empty()) {
    std::vector<std::uint32_t>& new_index = scratch_;
    new_index.resize(n);
    const std::vector<std::uint32_t>& order = order_;
    const std::size_t count = carried_.size();
#pragma omp parallel num_threads(threads_)
    {
#pragma omp for schedule(static)
      for (std::size_t k = 0; k < n; ++k) new_index[order[k]] = static_cast<std::uint32_t>(k);
      // Each old pair maps to its own new pair: the writes never meet.
#pragma omp for schedule(static)
      for (std::size_t c = 0; c < count; ++c) {
        const Carried& old = carried_[c];
        std::uint32_t a = new_index[old.a], b = new_index[old.b];
        const double sign = a < b ? 1.0 : -1.0;  // the spring belongs to the lower index's side
        if (a > b) std::swap(a, b);
        std::uint32_t k = offsets_[a];
        while (k < offsets_[a + 1] && partner[k] != b) ++k;
        // Not listed: the pair moved apart by more than the skin since it last touched, so the
        // contact has ended and its spring is forgotten, exactly as the pair loop would have done;
        // its parting too (a fraction of a millimetre within a hold time is far beyond any
        // re-contact's speed: mill/impact_ledger.h).
        if (k == offsets_[a + 1]) continue;
        spring_x[k] = sign * old.x;
        spring_y[k] = sign * old.y;
        spring_z[k] = sign * old.z;
        touching[k] = old.touching;
        parted[k] = old.parted;
      }
    }
  }
  ref_x_.assign(p.x.begin(), p.x.end());
  ref_y_.assign(p.y.begin(), p.y.end());
  ref_z_.assign(p.z.begin(), p.z.end());
  split_ranges(n);
  ++builds_;
}

void NeighborList::save(StateWriter& w) const {
  w.value(skin_);
  w.value(threads_);
  w.value(period_);
  w.value(period_lower_);
  w.value(builds_);
  for (const auto* a : {&owner, &partner, &offsets_}) w.array(*a);
  for (const auto* a : {&spring_x, &spring_y, &spring_z, &shift_z, &ref_x_, &ref_y_, &ref_z_}) w.array(*a);
  w.array(touching);
  w.array(parted);
  w.array(range_);
  w.array(touch_end_);
}

void NeighborList::load(StateReader& r) {
  r.expect(skin_, "neighbour skin");
  r.expect(threads_, "thread count");
  r.expect(period_, "periodic length");
  r.expect(period_lower_, "periodic bound");
  builds_ = r.value<long>();
  for (auto* a : {&owner, &partner, &offsets_}) r.array(*a);
  for (auto* a : {&spring_x, &spring_y, &spring_z, &shift_z, &ref_x_, &ref_y_, &ref_z_}) r.array(*a);
  r.array(touching);
  r.array(parted);
  r.array(range_);
  r.array(touch_end_);
  const std::size_t pairs = partner.size();
  if (owner.size() != pairs || spring_x.size() != pairs || spring_y.size() != pairs || spring_z.size() != pairs ||
      touching.size() != pairs || parted.size() != pairs || (period_ > 0.0 && shift_z.size() != pairs) || offsets_.empty() ||
      offsets_.back() != pairs || ref_x_.size() + 1 != offsets_.size() || range_.size() != static_cast<std::size_t>(threads_) + 1 ||
      touch_end_.size() != static_cast<std::size_t>(threads_))
    throw StateMismatch("saved neighbour list of inconsistent sizes");
}

}  // namespace millopt::dem
