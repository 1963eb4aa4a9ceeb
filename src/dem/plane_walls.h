#pragma once
// A boundary made of flat walls, each moving with a constant velocity: boxes, floors and inclines
// for tests and benchmarks. The mill has its own boundary (src/mill/pot_walls.h).
#include <string>
#include <vector>

#include "dem/particles.h"
#include "dem/wall_contact.h"

namespace millopt::dem {

struct PlaneWall {
  Vec3 normal;                      // unit, towards the balls
  double offset = 0.0;              // the wall is {x : normal . x = offset} [m]
  Vec3 velocity = Vec3::Zero();     // of the wall's material [m/s]; its position stays fixed
};

class PlaneWalls {
 public:
  PlaneWalls(std::vector<PlaneWall> walls, const ContactParams& ball_wall, std::size_t balls)
      : walls_(std::move(walls)), params_(ball_wall) {
    history_.resize(balls, static_cast<int>(walls_.size()));
  }

  void begin_force_evaluation(double /*time*/) {}
  void permute(const std::vector<std::uint32_t>& order) { history_.permute(order); }
  const char* escape_cause() const { return "ball passed through a wall"; }

  // Adds the walls' forces and torques on balls [lo, hi) to their force arrays; `escaped` gets the
  // first ball that has passed through a wall, unless it holds one already.
  template <class Law, class Sink>
  void add_forces(std::size_t lo, std::size_t hi, Particles& p, double dt, int thread, Sink& sink, std::size_t& escaped) {
    for (std::size_t i = lo; i < hi; ++i) {
      Vec3 force(p.fx[i], p.fy[i], p.fz[i]), torque(p.tx[i], p.ty[i], p.tz[i]);
      if (!add_forces<Law>(i, p, dt, force, torque, thread, sink) && escaped == static_cast<std::size_t>(-1)) escaped = i;
      p.fx[i] = force.x(); p.fy[i] = force.y(); p.fz[i] = force.z();
      p.tx[i] = torque.x(); p.ty[i] = torque.y(); p.tz[i] = torque.z();
    }
  }

  // Energy the wall contacts dissipated since the last call [J]; then cleared.
  double take_dissipation() {
    double d = 0;
    for (auto& t : dissipated_) { d += t.value; t.value = 0.0; }
    return d;
  }

 private:
  template <class Law, class Sink>
  bool add_forces(std::size_t i, const Particles& p, double dt, Vec3& force, Vec3& torque, int thread, Sink& sink) {
    const Vec3 c = p.position(i);
    const double r = p.radius[i];
    bool inside = true;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const std::size_t slot = i * walls_.size() + w;
      SurfaceContact sc;
      if (!plane_contact(c, r, walls_[w].normal, walls_[w].offset, sc)) {
        history_.release(slot);
        continue;
      }
      if (sc.overlap > 2.0 * r) inside = false;
      const WallForce wf = wall_contact_force<Law>(params_, sc, p.velocity(i), p.angular_velocity(i), r, p.mass[i],
                                                   walls_[w].velocity, dt, history_, slot, ContactKind::ball_wall,
                                                   thread, sink);
      force += wf.force;
      torque += wf.torque;
      dissipated_[thread].value += wf.dissipated;
    }
    return inside;
  }

  std::vector<PlaneWall> walls_;
  ContactParams params_;
  WallHistory history_;
  struct alignas(64) Tally { double value = 0.0; };
  std::vector<Tally> dissipated_ = std::vector<Tally>(256);  // per thread (at most 256, as scenes allow)
};

}  // namespace millopt::dem
