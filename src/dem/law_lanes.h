#pragma once
// The contact law over a batch of contacts laid out in lanes (structure of arrays), the one SIMD
// loop through which every ball-ball and ball-pot contact passes. One contact at a time, the law
// is a chain of square roots and divisions that the core waits on; across a batch they overlap.
// The callers gather each contact's inputs into the lanes and scatter the outputs back.
#include <array>
#include <cstdint>

#include "dem/contact_law.h"

namespace millopt::dem {

// The contacts of one batch: few enough that a batch's arrays stay in the L1/L2 cache.
inline constexpr std::size_t batch_capacity = 128;
template <class T>
using Lanes = std::array<T, batch_capacity>;

struct LawLanes {
  static constexpr std::size_t capacity = batch_capacity;

  std::size_t size = 0;
  // In: the unit normal towards this ball, the overlap [m], the relative velocity at the contact
  // point [m/s], m* [kg] and R* [m] (see contact_force); in and out: the tangential spring [m].
  alignas(64) Lanes<double> nx, ny, nz, overlap, vx, vy, vz, m_eff, r_eff, sx, sy, sz;
  // Out: the force on this ball [N], its tangential part [N], the losses and their normal part
  // [J], the clamp.
  alignas(64) Lanes<double> fx, fy, fz, tx, ty, tz, dissipated, dissipated_normal;
  alignas(64) Lanes<std::uint8_t> clamped;

  // Lane h's inputs, for callers that fill the lanes one contact at a time.
  void set_input(std::size_t h, const Plain3& n, double depth, const Plain3& v_rel, double m, double r,
                 const Plain3& spring) {
    nx[h] = n.x; ny[h] = n.y; nz[h] = n.z; overlap[h] = depth;
    vx[h] = v_rel.x; vy[h] = v_rel.y; vz[h] = v_rel.z; m_eff[h] = m; r_eff[h] = r;
    sx[h] = spring.x; sy[h] = spring.y; sz[h] = spring.z;
  }

  // The law in its own arithmetic (Law::real); the lanes stay double.
  template <class Law>
  void run(const ContactParams& params, double dt) {
    using R = typename Law::real;
    const ContactParams law = params;  // a local copy: its fields stay in registers
    // Plain pointers: gcc does not vectorise through the arrays of `this`.
    const double *__restrict in_nx = nx.data(), *__restrict in_ny = ny.data(), *__restrict in_nz = nz.data();
    const double *__restrict in_overlap = overlap.data(), *__restrict in_m = m_eff.data(), *__restrict in_r = r_eff.data();
    const double *__restrict in_vx = vx.data(), *__restrict in_vy = vy.data(), *__restrict in_vz = vz.data();
    double *__restrict io_sx = sx.data(), *__restrict io_sy = sy.data(), *__restrict io_sz = sz.data();
    double *__restrict out_fx = fx.data(), *__restrict out_fy = fy.data(), *__restrict out_fz = fz.data();
    double *__restrict out_tx = tx.data(), *__restrict out_ty = ty.data(), *__restrict out_tz = tz.data();
    double *__restrict out_loss = dissipated.data(), *__restrict out_loss_n = dissipated_normal.data();
    std::uint8_t* __restrict out_clamped = clamped.data();
    const std::size_t n_lanes = size;
    // ivdep, not omp simd: the latter gives `spring` per-lane storage that gcc then cannot vectorise.
#pragma GCC ivdep
    for (std::size_t h = 0; h < n_lanes; ++h) {
      // Braces: with parentheses and these casts clang reads a function declaration.
      Bare3<R> spring{static_cast<R>(io_sx[h]), static_cast<R>(io_sy[h]), static_cast<R>(io_sz[h])};
      const ContactForce<R> f = contact_force<Law, R>(law, Bare3<R>(R(in_nx[h]), R(in_ny[h]), R(in_nz[h])), R(in_overlap[h]),
                                                      Bare3<R>(R(in_vx[h]), R(in_vy[h]), R(in_vz[h])), R(in_m[h]), R(in_r[h]),
                                                      R(dt), spring);
      io_sx[h] = spring.x; io_sy[h] = spring.y; io_sz[h] = spring.z;
      out_fx[h] = f.force.x; out_fy[h] = f.force.y; out_fz[h] = f.force.z;
      out_tx[h] = f.tangential.x; out_ty[h] = f.tangential.y; out_tz[h] = f.tangential.z;
      out_loss[h] = f.dissipated;
      out_loss_n[h] = f.dissipated_normal;
      out_clamped[h] = f.clamped;
    }
  }
};

}  // namespace millopt::dem
