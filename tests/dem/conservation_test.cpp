// Energy conserved without damping and friction; momentum conserved in pair collisions.
#include <gtest/gtest.h>

#include <random>

#include "scenes.h"

namespace millopt::dem {
namespace {

template <class Law>
double elastic_energy(double overlap, double K) {
  if (overlap <= 0) return 0;
  if constexpr (Law::kind == ContactLaw::linear_voigt) return 0.5 * K * overlap * overlap;
  else return 0.4 * K * std::pow(overlap, 2.5);
}

template <class Law>
double total_energy(const Particles& p, const ContactParams& c, double box, double g) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    e += 0.5 * p.mass[i] * p.velocity(i).squaredNorm() + 0.5 / p.inv_inertia[i] * p.angular_velocity(i).squaredNorm();
    e += p.mass[i] * g * p.y[i];
    const double kw = c.hertz_coefficient * std::sqrt(r);
    for (double gap : {p.x[i], box - p.x[i], p.y[i], box - p.y[i], p.z[i], box - p.z[i]})
      e += elastic_energy<Law>(r - gap, kw);
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double rr = r * p.radius[j] / (r + p.radius[j]);
      e += elastic_energy<Law>(r + p.radius[j] - (p.position(i) - p.position(j)).norm(), c.hertz_coefficient * std::sqrt(rr));
    }
  }
  return e;
}

template <class Law>
void check_energy(double dt, double tolerance) {
  const double box = 0.12, g = 9.81;
  Particles p = testing::random_bed(150, box, 7);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.5);
  for (std::size_t i = 0; i < p.size(); ++i) p.set_velocity(i, Vec3(n(rng), n(rng), n(rng)));
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.0, 0.0);
  PlaneWalls walls(testing::box_walls(box), c, p.size());
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = dt;
  s.gravity = Vec3(0, -g, 0);
  Engine<Law, PlaneWalls, NullImpactSink> engine(s, c, p, walls, sink);
  const double e0 = total_energy<Law>(p, c, box, g);
  engine.run(static_cast<long>(0.05 / dt));
  // Without damping the normal force is the spring's alone, never tensile: the clamp never acts.
  EXPECT_EQ(engine.tensile_clamps(), 0) << "dt " << dt;
  const double e1 = total_energy<Law>(p, c, box, g);
  EXPECT_NEAR(e1 / e0, 1.0, tolerance) << "dt " << dt;
}

TEST(Conservation, EnergyWithoutDampingOrFriction) {
  // Velocity Verlet: the energy error scales with dt^2 and does not drift.
  check_energy<LinearVoigt>(2e-6, 2e-3);
  check_energy<LinearVoigt>(1e-6, 5e-4);
  check_energy<HertzMindlin>(2e-6, 2e-3);
  check_energy<HertzMindlin>(1e-6, 5e-4);
  // The law in single precision: its rounding adds no drift that these tolerances see.
  check_energy<SinglePrecision<LinearVoigt>>(1e-6, 5e-4);
  check_energy<SinglePrecision<HertzMindlin>>(1e-6, 5e-4);
}

// Two balls in free space (no walls, no gravity), stepped at 1 us; the tensile clamps counted.
template <class Law>
long run_pair(Particles& p, const ContactParams& c, testing::CountingSink& sink, long steps) {
  PlaneWalls none({}, c, p.size());
  EngineSettings s;
  s.time_step = 1e-6;
  s.gravity = Vec3::Zero();
  Engine<Law, PlaneWalls, testing::CountingSink> engine(s, c, p, none, sink);
  engine.run(steps);
  return engine.tensile_clamps();
}

// The clamp's counter, against the undamped case above: a critically damped head-on collision
// ends with the dashpot pulling (the force would turn tensile before the balls part), so the
// clamp acts on some of its steps; without damping it never does.
template <class Law>
long clamps_in_collision(double damping_ratio) {
  Particles p;
  p.add_sphere(Vec3(-0.01, 0, 0), 0.0075, 3452);
  p.add_sphere(Vec3(0.01, 0, 0), 0.0075, 3452);
  p.set_velocity(0, Vec3(0.5, 0, 0));
  p.set_velocity(1, Vec3(-0.5, 0, 0));
  testing::CountingSink sink;
  const long clamps = run_pair<Law>(
      p, make_contact_params(testing::table1_material(), testing::table1_material(), 0.0, damping_ratio), sink, 20000);
  EXPECT_EQ(sink.count, 1) << "one collision";
  EXPECT_GT((p.x[1] - p.x[0]) * (p.vx[1] - p.vx[0]), 0.0) << "the balls have parted";
  return clamps;
}

TEST(Conservation, TensileClampActsOnlyWithDamping) {
  EXPECT_EQ(clamps_in_collision<LinearVoigt>(0.0), 0);
  EXPECT_GT(clamps_in_collision<LinearVoigt>(1.0), 0);
  EXPECT_EQ(clamps_in_collision<HertzMindlin>(0.0), 0);
  EXPECT_GT(clamps_in_collision<HertzMindlin>(1.0), 0);
}

template <class Law>
void check_momentum() {
  Particles p;
  p.add_sphere(Vec3(-0.01, 0.003, 0.001), 0.0075, 3452);
  p.add_sphere(Vec3(0.01, -0.002, 0.0), 0.006, 7800);  // unequal size and density
  p.set_velocity(0, Vec3(1.0, 0.1, 0.0));
  p.set_velocity(1, Vec3(-0.5, 0.2, 0.3));
  p.set_angular_velocity(0, Vec3(10, 0, 50));
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, 0.3);
  testing::CountingSink sink;
  auto momentum = [&] { return Vec3(p.mass[0] * p.velocity(0) + p.mass[1] * p.velocity(1)); };
  auto angular = [&] {
    Vec3 L = Vec3::Zero();
    for (std::size_t i = 0; i < 2; ++i)
      L += p.mass[i] * p.position(i).cross(p.velocity(i)) + p.angular_velocity(i) / p.inv_inertia[i];
    return L;
  };
  const Vec3 P0 = momentum(), L0 = angular();
  double L_scale = 0;  // magnitude of the individual terms, the scale of round-off and residue
  for (std::size_t i = 0; i < 2; ++i)
    L_scale += (p.mass[i] * p.position(i).cross(p.velocity(i))).norm() + p.angular_velocity(i).norm() / p.inv_inertia[i];
  run_pair<Law>(p, c, sink, 40000);
  ASSERT_EQ(sink.count, 1) << "the balls must have collided once";
  EXPECT_LT((momentum() - P0).norm(), 1e-14);
  // Contact torques act at the surface, not the overlap midpoint: an O(overlap/r) residue.
  EXPECT_LT((angular() - L0).norm(), 1e-3 * L_scale);
  EXPECT_GT((p.velocity(0) - Vec3(1.0, 0.1, 0.0)).norm(), 0.1) << "the collision changed the motion";
}

TEST(Conservation, MomentumInPairCollisions) {
  check_momentum<LinearVoigt>();
  check_momentum<HertzMindlin>();
  check_momentum<SinglePrecision<HertzMindlin>>();  // both balls get the same float force
}

}  // namespace
}  // namespace millopt::dem
