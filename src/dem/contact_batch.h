#pragma once
// The pair stage runs in three passes over a small batch of touching pairs, so that the contact
// law runs vectorised across contacts (law_lanes.h):
//   1. filter  (scalar, without branches): the list's pairs that overlap; only their list index
//              is kept (one store a pair: the filter sees every pair, most of them apart);
//   2. forces  (SIMD, this file): each pair's separation again, its normal, overlap, relative
//              velocity, m* and R* into the law's lanes, then the law;
//   3. scatter (scalar): springs back to the list, onsets to the sink, forces to the accumulators.
// The engine flushes the batch (passes 2 and 3) whenever it is full, so it stays in cache.
#include <cmath>
#include <cstdint>

#include "dem/law_lanes.h"
#include "dem/neighbor_list.h"
#include "dem/particles.h"

namespace millopt::dem {

// i's centre minus j's for list pair k, with the pair's image shift along z when periodic. The
// filter and the force pass both take it from here, so they see the same separation.
template <bool Periodic>
[[gnu::always_inline]] inline Plain3 pair_separation(const double* x, const double* y, const double* z,
                                                     const double* shift_z, std::uint32_t i, std::uint32_t j,
                                                     std::uint32_t k) {
  double dz = z[i] - z[j];
  if constexpr (Periodic) dz += shift_z[k];
  return {x[i] - x[j], y[i] - y[j], dz};
}

struct ContactBatch {
  static constexpr std::size_t capacity = batch_capacity;

  std::size_t size = 0;
  // From the filter: the pair's list index.
  alignas(64) Lanes<std::uint32_t> pair;
  // From the force pass: the pair's balls, the impact mass 2 m* and the relative speed's normal
  // component and square at the contact point (for a collision's onset), and the law's lanes
  // (on ball i).
  alignas(64) Lanes<std::uint32_t> ball_i, ball_j;
  alignas(64) Lanes<double> impact_mass, normal_speed, speed2;
  LawLanes law;

  // Pass 1 for one list pair: always written, kept when `touching` (no branch to mispredict).
  [[gnu::always_inline]] void offer(std::uint32_t k, bool touching) {
    pair[size] = k;
    size += touching;
  }
  bool full() const { return size == capacity; }

  // Pass 2: the pairs' kinematics into the law's lanes (ball-ball: m* and R* of the pair), then the
  // law. Periodic: the pair's image shift along z is added, as in the filter.
  template <class Law, bool Periodic>
  void compute_forces(const Particles& p, const NeighborList& list, const ContactParams& params, double dt) {
    const double *__restrict x = p.x.data(), *__restrict y = p.y.data(), *__restrict z = p.z.data();
    const std::uint32_t *__restrict owner = list.owner.data(), *__restrict partner = list.partner.data();
    const double* __restrict shift_z = list.shift_z.data();
    const double *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data(), *__restrict vz = p.vz.data();
    const double *__restrict wx = p.wx.data(), *__restrict wy = p.wy.data(), *__restrict wz = p.wz.data();
    const double *__restrict radius = p.radius.data(), *__restrict mass = p.mass.data();
    const double *__restrict spx = list.spring_x.data(), *__restrict spy = list.spring_y.data(),
                 *__restrict spz = list.spring_z.data();
    // Plain pointers: gcc does not vectorise through the arrays of `this`.
    const std::uint32_t* __restrict in_k = pair.data();
    std::uint32_t *__restrict out_i = ball_i.data(), *__restrict out_j = ball_j.data();
    double *__restrict out_mass = impact_mass.data(), *__restrict out_vn = normal_speed.data(),
           *__restrict out_v2 = speed2.data();
    double *__restrict nx = law.nx.data(), *__restrict ny = law.ny.data(), *__restrict nz = law.nz.data();
    double *__restrict lvx = law.vx.data(), *__restrict lvy = law.vy.data(), *__restrict lvz = law.vz.data();
    double *__restrict overlap = law.overlap.data(), *__restrict m_eff = law.m_eff.data(), *__restrict r_eff = law.r_eff.data();
    double *__restrict sx = law.sx.data(), *__restrict sy = law.sy.data(), *__restrict sz = law.sz.data();
    const std::size_t n_pairs = size;
#pragma GCC ivdep
    for (std::size_t h = 0; h < n_pairs; ++h) {
      const std::uint32_t k = in_k[h], i = owner[k], j = partner[k];
      out_i[h] = i; out_j[h] = j;
      const Plain3 d = pair_separation<Periodic>(x, y, z, shift_z, i, j, k);
      const double dist = std::sqrt(dot(d, d)), inv_dist = 1.0 / dist;
      const Plain3 n = inv_dist * d;  // from j towards i
      const double ri = radius[i], rj = radius[j], rsum = ri + rj;
      const Plain3 w_sum(ri * wx[i] + rj * wx[j], ri * wy[i] + rj * wy[j], ri * wz[i] + rj * wz[j]);
      const Plain3 v_rel = Plain3(vx[i] - vx[j], vy[i] - vy[j], vz[i] - vz[j]) - cross(w_sum, n);
      const double mi = mass[i], mj = mass[j], m = mi * mj / (mi + mj);
      nx[h] = n.x; ny[h] = n.y; nz[h] = n.z; overlap[h] = rsum - dist;
      lvx[h] = v_rel.x; lvy[h] = v_rel.y; lvz[h] = v_rel.z;
      m_eff[h] = m; r_eff[h] = ri * rj / rsum;
      sx[h] = spx[k]; sy[h] = spy[k]; sz[h] = spz[k];
      out_mass[h] = 2.0 * m;  // the ball mass m of paper Eq. 10 for equal balls
      out_vn[h] = dot(v_rel, n);
      out_v2[h] = dot(v_rel, v_rel);
    }
    law.size = n_pairs;
    law.template run<Law>(params, dt);
  }
};

}  // namespace millopt::dem
