#pragma once
// Small scenes shared by the DEM tests: two-ball and ball-wall impacts, and a random bed.
#include <cmath>
#include <algorithm>
#include <random>
#include <stdexcept>

#include "dem/contact_params.h"
#include "dem/engine.h"
#include "dem/plane_walls.h"

namespace millopt::dem::testing {

inline ElasticMaterial table1_material() { return {3.5e8, 0.23}; }  // paper Table 1
inline constexpr double table1_density = 3452.0;                      // kg/m^3
inline constexpr double ball_radius = 0.0075;                         // 15 mm balls

struct ImpactResult {
  double restitution = 0;    // separation / approach speed, normal
  double contact_time = 0;   // [s], steps in contact x dt
  double max_overlap = 0;    // [m]
  double tangential_speed_after = 0;
  int collisions = 0;
};

struct CountingSink {
  int count = 0;
  double last_normal_speed = 0, last_speed = 0, last_mass = 0;
  void on_impact(int, ContactKind, double m, double vn, double v, std::uint32_t) {
    ++count;
    last_mass = m;
    last_normal_speed = vn;
    last_speed = v;
  }
};

// Head-on impact at `speed` [m/s]: ball against ball (equal balls, opposite velocities) or ball
// against the floor y = 0. No gravity.
// The contact begins at a fraction `phase` of a step; averaging over phases removes that noise.
template <class Law>
ImpactResult impact(const ContactParams& params, double speed, double dt, bool against_wall, double phase = 0.0) {
  Particles p;
  // Start 20 + phase steps before touching: `phase` sets where in a step the contact begins.
  const double gap = speed * (20.0 + phase) * dt;
  std::vector<PlaneWall> walls;
  if (against_wall) {
    p.add_sphere(Vec3(0, ball_radius + gap, 0), ball_radius, table1_density);
    p.set_velocity(0, Vec3(0, -speed, 0));
    walls.push_back({Vec3(0, 1, 0), 0.0, Vec3::Zero()});
  } else {
    p.add_sphere(Vec3(-ball_radius - gap / 2, 0, 0), ball_radius, table1_density);
    p.add_sphere(Vec3(ball_radius + gap / 2, 0, 0), ball_radius, table1_density);
    p.set_velocity(0, Vec3(speed / 2, 0, 0));
    p.set_velocity(1, Vec3(-speed / 2, 0, 0));
  }
  PlaneWalls boundary(walls, params, p.size());
  CountingSink sink;
  EngineSettings s;
  s.time_step = dt;
  s.gravity = Vec3::Zero();
  Engine<Law, PlaneWalls, CountingSink> engine(s, params, p, boundary, sink);
  ImpactResult r;
  bool started = false;
  long in_contact = 0;
  for (long step = 0; step < 10000000; ++step) {
    engine.run(1);
    double overlap;
    if (against_wall) {
      const std::size_t i = 0;
      overlap = ball_radius - p.y[i];  // NOLINT
    } else {
      overlap = 2 * ball_radius - std::abs(p.x[1] - p.x[0]);
    }
    if (overlap > 0) {
      started = true;
      ++in_contact;
      r.max_overlap = std::max(r.max_overlap, overlap);
    } else if (started) {
      break;
    }
  }
  r.contact_time = static_cast<double>(in_contact) * dt;
  if (against_wall) {
    r.restitution = p.vy[0] / speed;
  } else {
    r.restitution = (p.vx[1] - p.vx[0]) / speed;
  }
  r.collisions = sink.count;
  return r;
}

// Balls on randomly chosen, jittered sites of a cubic lattice in the box [0, L]^3 (never overlapping).
inline Particles random_bed(int count, double box, std::uint32_t seed, double radius = ball_radius) {
  std::mt19937 rng(seed);
  const double spacing = 2.1 * radius;
  std::uniform_real_distribution<double> jitter(-0.04 * radius, 0.04 * radius);
  std::vector<Vec3> sites;
  for (double x = 1.1 * radius; x < box - 1.1 * radius; x += spacing)
    for (double y = 1.1 * radius; y < box - 1.1 * radius; y += spacing)
      for (double z = 1.1 * radius; z < box - 1.1 * radius; z += spacing) sites.emplace_back(x, y, z);
  if (static_cast<int>(sites.size()) < count) throw std::invalid_argument("random_bed: box too small");
  std::shuffle(sites.begin(), sites.end(), rng);
  Particles p;
  for (int k = 0; k < count; ++k)
    p.add_sphere(sites[k] + Vec3(jitter(rng), jitter(rng), jitter(rng)), radius, table1_density);
  return p;
}

inline std::vector<PlaneWall> box_walls(double box) {
  return {{Vec3(1, 0, 0), 0.0, Vec3::Zero()},  {Vec3(-1, 0, 0), -box, Vec3::Zero()},
          {Vec3(0, 1, 0), 0.0, Vec3::Zero()},  {Vec3(0, -1, 0), -box, Vec3::Zero()},
          {Vec3(0, 0, 1), 0.0, Vec3::Zero()},  {Vec3(0, 0, -1), -box, Vec3::Zero()}};
}

}  // namespace millopt::dem::testing
