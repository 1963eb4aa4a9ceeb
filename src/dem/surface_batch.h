#pragma once
// Ball-surface contacts batched for the law's lanes (law_lanes.h), as the pair stage batches the
// ball-ball ones: a boundary adds each contact's geometry, then flush() runs the law over the
// batch and scatters, in the order the contacts were added. A batch is small enough for a
// thread's stack.
#include <cmath>
#include <cstdint>

#include "dem/impact_sink.h"
#include "dem/law_lanes.h"
#include "dem/particles.h"
#include "dem/wall_contact.h"
#include "dem/wall_geometry.h"

namespace millopt::dem {

struct SurfaceBatch {
  static constexpr std::size_t capacity = batch_capacity;

  LawLanes law;
  alignas(64) Lanes<std::uint32_t> ball;
  alignas(64) Lanes<std::size_t> slot;
  alignas(64) Lanes<ContactKind> kind;
  alignas(64) Lanes<double> px, py, pz;           // the contact point [m]
  alignas(64) Lanes<double> normal_speed, speed2;  // for a collision's onset [m/s], [m^2/s^2]

  bool has_room(std::size_t contacts) const { return law.size + contacts <= capacity; }

  // Ball i against the surface contact `c`, whose material point moves with `surface_velocity`;
  // the tangential spring comes from history slot `s`. Needs has_room(1).
  void add(std::size_t i, const SurfaceContact& c, const Particles& p, const Vec3& surface_velocity,
           const WallHistory& h, std::size_t s, ContactKind k) {
    const double r = p.radius[i];
    const Vec3 v_rel = p.velocity(i) - r * p.angular_velocity(i).cross(c.normal) - surface_velocity;
    const std::size_t lane = law.size++;
    // paper Eq. 4: ball-wall K_n uses sqrt(r_i); the wall is infinitely massive, so m* = m.
    law.set_input(lane, Plain3(c.normal), c.overlap, Plain3(v_rel), p.mass[i], r,
                  Plain3(h.spring[3 * s], h.spring[3 * s + 1], h.spring[3 * s + 2]));
    ball[lane] = static_cast<std::uint32_t>(i);
    slot[lane] = s;
    kind[lane] = k;
    px[lane] = c.point.x(); py[lane] = c.point.y(); pz[lane] = c.point.z();
    normal_speed[lane] = v_rel.dot(c.normal);
    speed2[lane] = v_rel.squaredNorm();
  }

  // The law over the batch; then, contact by contact: the spring back to the history, an onset to
  // the sink, force and torque onto the ball's arrays, and each(force, point, losses, normal
  // losses) for the caller's tallies. Leaves the batch empty.
  template <class Law, class Sink, class Each>
  void flush(const ContactParams& params, double dt, Particles& p, WallHistory& h, int thread, Sink& sink,
             Each&& each) {
    law.template run<Law>(params, dt);
    for (std::size_t lane = 0; lane < law.size; ++lane) {
      const std::size_t i = ball[lane], s = slot[lane];
      h.spring[3 * s] = law.sx[lane]; h.spring[3 * s + 1] = law.sy[lane]; h.spring[3 * s + 2] = law.sz[lane];
      if (!h.touching[s]) {
        h.touch(i, s);
        sink.on_impact(thread, kind[lane], law.m_eff[lane], normal_speed[lane], std::sqrt(speed2[lane]),
                       steps_apart(h.parted[s], h.now));
      }
      const Vec3 n(law.nx[lane], law.ny[lane], law.nz[lane]), f(law.fx[lane], law.fy[lane], law.fz[lane]);
      const Vec3 torque = -p.radius[i] * n.cross(Vec3(law.tx[lane], law.ty[lane], law.tz[lane]));
      p.fx[i] += f.x(); p.fy[i] += f.y(); p.fz[i] += f.z();
      p.tx[i] += torque.x(); p.ty[i] += torque.y(); p.tz[i] += torque.z();
      each(f, Vec3(px[lane], py[lane], pz[lane]), law.dissipated[lane], law.dissipated_normal[lane]);
    }
    law.size = 0;
  }
};

}  // namespace millopt::dem
