// The contacts' own tally of the energy they dissipate (dashpots, slider, no-tension clamp),
// which the mill's energy balance uses, against the kinetic energy the balls actually lose in
// isolated impacts: head-on and oblique with friction, ball-ball and ball-wall, both laws. Its
// normal part (the dissipation EDEM and Rocky report) against the restitution the law gives.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/restitution.h"
#include "scenes.h"

namespace millopt::dem {
namespace {
using testing::ball_radius;
using testing::table1_density;
using testing::table1_material;

double kinetic_energy(const Particles& p) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * p.velocity(i).squaredNorm() + 0.5 * p.angular_velocity(i).squaredNorm() / p.inv_inertia[i];
  return e;
}

struct Loss {
  double kinetic = 0;  // kinetic energy lost, measured from the velocities [J]
  double tallied = 0;  // the contacts' dissipation tally [J]
  double normal = 0;   // its normal part [J]
};

// One impact at 1 m/s, at angle `angle` from the normal, run until the balls have separated.
template <class Law>
Loss impact_loss(const ContactParams& c, double dt, bool wall, double angle) {
  Particles p;
  const Vec3 dir(-std::cos(angle), std::sin(angle), 0.0);  // velocity of ball 0 (towards -x)
  std::vector<PlaneWall> walls;
  const double gap = 10 * dt;  // 10 steps at 1 m/s before touching
  if (wall) {
    p.add_sphere(Vec3(ball_radius + gap, 0, 0), ball_radius, table1_density);
    p.set_velocity(0, dir);
    walls.push_back({Vec3(1, 0, 0), 0.0, Vec3::Zero()});
  } else {
    p.add_sphere(Vec3(ball_radius + gap / 2, 0, 0), ball_radius, table1_density);
    p.add_sphere(Vec3(-ball_radius - gap / 2, 0, 0), ball_radius, table1_density);
    p.set_velocity(0, 0.5 * dir);
    p.set_velocity(1, -0.5 * dir);
  }
  PlaneWalls boundary(walls, c, p.size());
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = dt;
  s.gravity = Vec3::Zero();
  Engine<Law, PlaneWalls, NullImpactSink> engine(s, c, p, boundary, sink);
  const double before = kinetic_energy(p);
  engine.run(static_cast<long>(4 * gap / dt) + static_cast<long>(2e-3 / dt));  // the contact lasts < 0.2 ms
  return {before - kinetic_energy(p), engine.take_dissipation() + boundary.take_dissipation(),
          engine.take_normal_dissipation() + boundary.take_normal_dissipation()};
}

struct DissipationCase {
  bool hertz;
  bool wall;
  double angle;  // [rad] from the normal
  bool single = false;  // the law in single precision
};

class Dissipation : public ::testing::TestWithParam<DissipationCase> {};

TEST_P(Dissipation, TallyMatchesTheKineticEnergyLost) {
  const DissipationCase k = GetParam();
  const double zeta = 0.5;
  const ContactParams c = make_contact_params(table1_material(), table1_material(), 0.4, zeta);
  // Contact time scale: the linear law's undamped half period, ~45 us for 15 mm balls.
  for (double dt : {4e-6, 1e-6, 2.5e-7}) {
    const Loss l = k.single ? (k.hertz ? impact_loss<SinglePrecision<HertzMindlin>>(c, dt, k.wall, k.angle)
                                       : impact_loss<SinglePrecision<LinearVoigt>>(c, dt, k.wall, k.angle))
                            : (k.hertz ? impact_loss<HertzMindlin>(c, dt, k.wall, k.angle)
                                       : impact_loss<LinearVoigt>(c, dt, k.wall, k.angle));
    ASSERT_GT(l.kinetic, 0.05 * 0.25 * 4.0 / 3 * M_PI * std::pow(ball_radius, 3) * table1_density) << "an impact happened";
    // Measured: within 1.5 % at 4 us, 0.1 % at 1 us, 6e-5 at 0.25 us (second order).
    const double tolerance = dt > 2e-6 ? 0.02 : dt > 5e-7 ? 2e-3 : 2e-4;
    EXPECT_NEAR(l.tallied / l.kinetic, 1.0, tolerance) << "dt " << dt;
  }
}

// One collision's normal losses are (1 - e^2) 1/2 m* v_n^2, e the restitution the law gives
// (restitution.h), m* the reduced mass (the ball's against a wall), v_n the normal approach speed:
// friction and the tangential spring take their share on top and leave the normal part alone.
TEST_P(Dissipation, NormalPartIsWhatTheRestitutionTakes) {
  const DissipationCase k = GetParam();
  if (k.single) GTEST_SKIP() << "the double law's figures; single precision is compared to them above";
  const double zeta = 0.5;
  const ContactParams c = make_contact_params(table1_material(), table1_material(), 0.4, zeta);
  const double e = k.hertz ? hertz_restitution(zeta) : linear_restitution(zeta);
  const double m = 4.0 / 3 * M_PI * std::pow(ball_radius, 3) * table1_density, m_eff = k.wall ? m : 0.5 * m;
  const double vn = std::cos(k.angle);  // of the 1 m/s impact
  const double want = (1 - e * e) * 0.5 * m_eff * vn * vn;
  for (double dt : {1e-6, 1e-7}) {
    const Loss l = k.hertz ? impact_loss<HertzMindlin>(c, dt, k.wall, k.angle) : impact_loss<LinearVoigt>(c, dt, k.wall, k.angle);
    // The onset's phase within a step is a first-order error: about dt / t_c of the loss.
    const double tolerance = dt > 5e-7 ? 0.02 : 2e-3;
    EXPECT_NEAR(l.normal / want, 1.0, tolerance) << "dt " << dt;
    if (k.angle > 0) EXPECT_GT(l.tallied - l.normal, 0.01 * l.tallied) << "friction's share is not the normal part";
  }
}

INSTANTIATE_TEST_SUITE_P(Impacts, Dissipation,
                         ::testing::Values(DissipationCase{false, false, 0.0}, DissipationCase{false, true, 0.0}, DissipationCase{false, false, 0.8},
                                           DissipationCase{false, true, 0.8}, DissipationCase{true, false, 0.0}, DissipationCase{true, true, 0.8},
                                           DissipationCase{false, false, 0.8, true}, DissipationCase{true, true, 0.8, true}),
                         [](const ::testing::TestParamInfo<DissipationCase>& i) {
                           return std::string(i.param.hertz ? "hertz_" : "voigt_") + (i.param.wall ? "wall_" : "pair_") +
                                  (i.param.angle > 0 ? "oblique" : "head_on") + (i.param.single ? "_single" : "");
                         });

}  // namespace
}  // namespace millopt::dem
