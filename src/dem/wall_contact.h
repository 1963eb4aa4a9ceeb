#pragma once
// Force between a ball and a moving rigid surface, with the surface's own tangential history.
// Every boundary (plane walls here, the mill pot in src/mill) goes through this one function,
// so ball-wall contacts obey exactly the law that ball-ball contacts do (paper Eq. 1-2, 4).
#include <cstdint>
#include <vector>

#include "dem/contact_law.h"
#include "dem/impact_sink.h"
#include "dem/wall_geometry.h"

namespace millopt::dem {

// Per-(ball, surface) history in flat arrays: slot = ball * slots_per_ball + surface.
struct WallHistory {
  int slots_per_ball = 0;
  std::vector<double> spring;          // 3 per slot [m]
  std::vector<std::uint8_t> touching;  // 1 per slot

  void resize(std::size_t balls, int slots) {
    slots_per_ball = slots;
    spring.assign(balls * slots * 3, 0.0);
    touching.assign(balls * slots, 0);
  }
  // Follows a particle reordering (new ball k is old ball order[k]).
  void permute(const std::vector<std::uint32_t>& order) {
    std::vector<double> s(spring.size());
    std::vector<std::uint8_t> c(touching.size());
    const std::size_t w = static_cast<std::size_t>(slots_per_ball);
    for (std::size_t k = 0; k < order.size(); ++k)
      for (std::size_t q = 0; q < w; ++q) {
        c[k * w + q] = touching[order[k] * w + q];
        for (int d = 0; d < 3; ++d) s[(k * w + q) * 3 + d] = spring[(order[k] * w + q) * 3 + d];
      }
    spring.swap(s);
    touching.swap(c);
  }
  // True when any surface of the ball whose slots start at `base` is in contact.
  bool any_touching(std::size_t base) const {
    std::uint8_t any = 0;
    for (int q = 0; q < slots_per_ball; ++q) any |= touching[base + q];
    return any != 0;
  }
  // Called when the surface is not in contact: forget the spring.
  void release(std::size_t slot) {
    if (touching[slot]) {
      touching[slot] = 0;
      spring[3 * slot] = spring[3 * slot + 1] = spring[3 * slot + 2] = 0.0;
    }
  }
};

struct WallForce {
  Vec3 force;   // on the ball [N]
  Vec3 torque;  // on the ball about its centre [N m]
  double dissipated;  // energy the contact removed in this step [J]
};

// Ball (centre velocity v, angular velocity w, radius r, mass m) against the surface contact `c`,
// whose material point at c.point moves with `surface_velocity`. Reports the onset to `sink`.
template <class Law, class Sink>
[[gnu::always_inline]] inline WallForce wall_contact_force(const ContactParams& p, const SurfaceContact& c, const Vec3& v, const Vec3& w,
                                    double r, double m, const Vec3& surface_velocity, double dt, WallHistory& h,
                                    std::size_t slot, ContactKind kind, int thread, Sink& sink) {
  const Vec3 v_rel = v - r * w.cross(c.normal) - surface_velocity;
  if (!h.touching[slot]) {
    h.touching[slot] = 1;
    sink.on_impact(thread, kind, m, v_rel.dot(c.normal), v_rel.norm());
  }
  double* s = &h.spring[3 * slot];
  Plain3 spring(s[0], s[1], s[2]);
  // paper Eq. 4: ball-wall K_n uses sqrt(r_i); the wall is infinitely massive, so m* = m.
  const ContactForce cf = contact_force<Law>(p, Plain3(c.normal), c.overlap, Plain3(v_rel), m, r, dt, spring);
  s[0] = spring.x; s[1] = spring.y; s[2] = spring.z;
  return {cf.force.vec(), -r * c.normal.cross(cf.tangential.vec()), cf.dissipated};
}

}  // namespace millopt::dem
