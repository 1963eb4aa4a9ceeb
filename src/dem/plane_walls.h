#pragma once
// A boundary made of flat walls, each moving with a constant velocity: boxes, floors and inclines
// for tests and benchmarks. The mill has its own boundary (src/mill/pot_walls.h).
#include <string>
#include <vector>

#include "dem/ball_travel.h"
#include "dem/particles.h"
#include "dem/surface_batch.h"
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

  void begin_force_evaluation(double /*time*/, const BallTravel& travel) { history_.now = travel.step; }  // tests every ball
  void permute(const std::vector<std::uint32_t>& order) { history_.permute(order); }
  const char* escape_cause() const { return "ball passed through a wall"; }

  // Adds the walls' forces and torques on balls [lo, hi) to their force arrays; `escaped` gets the
  // first ball that has passed through a wall, unless it holds one already.
  template <class Law, class Sink>
  void add_forces(std::size_t lo, std::size_t hi, Particles& p, double dt, int thread, Sink& sink, std::size_t& escaped) {
    SurfaceBatch batch;  // on this thread's stack
    const std::size_t slots = walls_.size();
    for (std::size_t i = lo; i < hi; ++i) {
      if (!batch.has_room(slots)) flush<Law>(batch, p, dt, thread, sink);
      const Vec3 c = p.position(i);
      const double r = p.radius[i];
      for (std::size_t w = 0; w < slots; ++w) {
        const std::size_t slot = i * slots + w;
        SurfaceContact sc;
        if (!plane_contact(c, r, walls_[w].normal, walls_[w].offset, sc)) {
          history_.release(i, slot);
          continue;
        }
        if (sc.overlap > 2.0 * r && escaped == no_particle) escaped = i;
        batch.add(i, sc, p, walls_[w].velocity, history_, slot, ContactKind::ball_wall);
      }
    }
    flush<Law>(batch, p, dt, thread, sink);
  }

  // Energy the wall contacts dissipated since the last call [J]; then cleared.
  double take_dissipation() {
    double d = 0;
    for (auto& t : dissipated_) { d += t.value; t.value = 0.0; }
    return d;
  }
  // Its normal part (normal dashpot and clamp) since the last call [J]; then cleared.
  double take_normal_dissipation() {
    double d = 0;
    for (auto& t : dissipated_) { d += t.normal; t.normal = 0.0; }
    return d;
  }

 private:
  template <class Law, class Sink>
  void flush(SurfaceBatch& batch, Particles& p, double dt, int thread, Sink& sink) {
    batch.flush<Law>(params_, dt, p, history_, thread, sink,
                     [&](const Vec3&, const Vec3&, double loss, double normal) {
                       dissipated_[thread].value += loss;
                       dissipated_[thread].normal += normal;
                     });
  }

  std::vector<PlaneWall> walls_;
  ContactParams params_;
  WallHistory history_;
  struct alignas(64) Tally { double value = 0.0, normal = 0.0; };
  std::vector<Tally> dissipated_ = std::vector<Tally>(256);  // per thread (at most 256, as scenes allow)
};

}  // namespace millopt::dem
