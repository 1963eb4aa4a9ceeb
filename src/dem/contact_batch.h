#pragma once
// The pair stage runs in three passes over a small batch of touching pairs, so that the contact
// law runs vectorised across contacts (law_lanes.h):
//   1. filter  (scalar, without branches): the list's pairs that overlap; only their list index
//              is kept (one store a pair: the filter sees every pair, most of them apart);
//   2. forces  (this file): each pair's separation again, its velocities, radii and masses into
//              lanes (scalar loads), then, vectorised, its normal, overlap, relative velocity, m*
//              and R*, and the law;
//   3. scatter (scalar): springs back to the list, onsets to the sink, forces to the force arrays
//              (or the thread's halo).
// The engine flushes the batch (passes 2 and 3) whenever it is full, so it stays in cache.
#include <algorithm>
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

// One radius and one mass for all balls (a monosized charge): the pair stage then takes them from
// here and loads neither per pair. Converts to false for a mixed charge.
struct UniformBalls {
  double radius = 0.0, mass = 0.0;  // [m], [kg]; 0 when the balls differ
  explicit operator bool() const { return radius > 0.0; }
  static UniformBalls of(const Particles& p) {
    const double r = p.radius.empty() ? 0.0 : p.radius[0], m = p.mass.empty() ? 0.0 : p.mass[0];
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.radius[i] != r || p.mass[i] != m) return {};
    return {r, m};
  }
};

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
  // Uniform: every ball has `uniform`'s radius and mass.
  template <class Law, bool Periodic, bool Uniform>
  void compute_forces(const Particles& p, const NeighborList& list, const ContactParams& params, double dt,
                      const UniformBalls& uniform) {
    gather<Periodic, Uniform>(p, list, uniform.radius);
    const double r_all = uniform.radius, m_all = uniform.mass;
    // Plain pointers: gcc does not vectorise through the arrays of `this`.
    double *__restrict nx = law.nx.data(), *__restrict ny = law.ny.data(), *__restrict nz = law.nz.data();
    double *__restrict lvx = law.vx.data(), *__restrict lvy = law.vy.data(), *__restrict lvz = law.vz.data();
    double *__restrict overlap = law.overlap.data(), *__restrict m_eff = law.m_eff.data(), *__restrict r_eff = law.r_eff.data();
    const double *__restrict wsx = w_sum_x.data(), *__restrict wsy = w_sum_y.data(), *__restrict wsz = w_sum_z.data();
    const double *__restrict in_rj = radius_j.data(), *__restrict in_mj = mass_j.data();
    double *__restrict out_mass = impact_mass.data(), *__restrict out_vn = normal_speed.data(),
           *__restrict out_v2 = speed2.data();
    const std::size_t n_pairs = size;
#pragma GCC ivdep
    for (std::size_t h = 0; h < n_pairs; ++h) {
      // In: the separation in n, the velocity difference in v, r_i and m_i in R* and m*.
      const Plain3 d(nx[h], ny[h], nz[h]);
      const double dist = std::sqrt(dot(d, d)), inv_dist = 1.0 / dist;
      const Plain3 n = inv_dist * d;  // from j towards i
      const double ri = Uniform ? r_all : r_eff[h], rj = Uniform ? r_all : in_rj[h], rsum = ri + rj;
      const Plain3 v_rel = Plain3(lvx[h], lvy[h], lvz[h]) - cross(Plain3(wsx[h], wsy[h], wsz[h]), n);
      const double mi = Uniform ? m_all : m_eff[h], mj = Uniform ? m_all : in_mj[h], m = mi * mj / (mi + mj);
      // The filter found dist^2 < rsum^2; should its rounding differ from this square root's, a
      // grazing pair gets 0, not -1 ulp (Hertz takes its square root). A NaN passes through.
      nx[h] = n.x; ny[h] = n.y; nz[h] = n.z; overlap[h] = std::max(rsum - dist, 0.0);
      lvx[h] = v_rel.x; lvy[h] = v_rel.y; lvz[h] = v_rel.z;
      m_eff[h] = m; r_eff[h] = ri * rj / rsum;
      out_mass[h] = 2.0 * m;  // the ball mass m of paper Eq. 10 for equal balls
      out_vn[h] = dot(v_rel, n);
      out_v2[h] = dot(v_rel, v_rel);
    }
    law.size = n_pairs;
    law.template run<Law>(params, dt);
  }

 private:
  // Lanes that only the force pass uses: the sum r_i w_i + r_j w_j, r_j and m_j.
  alignas(64) Lanes<double> w_sum_x, w_sum_y, w_sum_z, radius_j, mass_j;

  // The pairs' balls into the lanes, in scalar loads: on some cores (AMD Zen 4) gather
  // instructions cost more than the arithmetic they feed, so the force pass reads only lanes.
  template <bool Periodic, bool Uniform>
  [[gnu::optimize("no-tree-vectorize")]] void gather(const Particles& p, const NeighborList& list, double r_all) {
    const double *__restrict x = p.x.data(), *__restrict y = p.y.data(), *__restrict z = p.z.data();
    const std::uint32_t *__restrict owner = list.owner.data(), *__restrict partner = list.partner.data();
    const double* __restrict shift_z = list.shift_z.data();
    const double *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data(), *__restrict vz = p.vz.data();
    const double *__restrict wx = p.wx.data(), *__restrict wy = p.wy.data(), *__restrict wz = p.wz.data();
    const double *__restrict radius = p.radius.data(), *__restrict mass = p.mass.data();
    const double *__restrict spx = list.spring_x.data(), *__restrict spy = list.spring_y.data(),
                 *__restrict spz = list.spring_z.data();
    for (std::size_t h = 0; h < size; ++h) {
      const std::uint32_t k = pair[h], i = owner[k], j = partner[k];
      ball_i[h] = i; ball_j[h] = j;
      const Plain3 d = pair_separation<Periodic>(x, y, z, shift_z, i, j, k);
      const double ri = Uniform ? r_all : radius[i], rj = Uniform ? r_all : radius[j];
      law.nx[h] = d.x; law.ny[h] = d.y; law.nz[h] = d.z;
      law.vx[h] = vx[i] - vx[j]; law.vy[h] = vy[i] - vy[j]; law.vz[h] = vz[i] - vz[j];
      w_sum_x[h] = ri * wx[i] + rj * wx[j]; w_sum_y[h] = ri * wy[i] + rj * wy[j]; w_sum_z[h] = ri * wz[i] + rj * wz[j];
      if constexpr (!Uniform) {
        law.r_eff[h] = ri; radius_j[h] = rj;
        law.m_eff[h] = mass[i]; mass_j[h] = mass[j];
      }
      law.sx[h] = spx[k]; law.sy[h] = spy[k]; law.sz[h] = spz[k];
    }
  }
};

}  // namespace millopt::dem
