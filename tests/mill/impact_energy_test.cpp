// The specific impact energy of paper Eq. 10, E_W = (sum of the impact energies) / (W t): a ball
// dropped in a resting pot against its free fall, and a mill run against its own sums.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/engine.h"
#include "dem/plane_walls.h"
#include "dem/restitution.h"
#include "mill/impact_ledger.h"
#include "mill/mill_run.h"
#include "mill/pot_walls.h"
#include "scenes.h"

namespace millopt::mill {
namespace {

// One 10 mm Table 1 ball released at rest at (x, y) in the resting 12 cm pot (axis at the origin,
// gravity along -y), run until just after it first meets the shell. The ledger's totals.
ImpactTotals drop(double x, double y, double dt) {
  const PotGeometry pot{0.12, 0.05, {}};
  dem::Particles p;
  p.add_sphere(Vec3(x, y, 0), 0.005, 3452);
  const dem::ContactParams c = dem::make_contact_params({3.5e8, 0.23}, {3.5e8, 0.23}, 0.8, 1.0);
  PotWalls<false, false> walls(pot, PotMotion(0.0, Rocking{}, INFINITY), c, p.size(), 1, screen_reach_radii * 0.005);
  ImpactLedger ledger(1, ImpactSpeed::normal);
  dem::EngineSettings s;
  s.time_step = dt;
  s.gravity = Vec3(0, -standard_gravity, 0);
  dem::Engine<dem::LinearVoigt, PotWalls<false, false>, ImpactLedger> engine(s, c, p, walls, ledger);
  // Fall time from y to the shell below, then 5 ms for the contact (tens of microseconds) and a
  // rebound far too small to come back within them (critical damping: e = exp(-2) or so).
  const double y_contact = -std::sqrt(0.055 * 0.055 - x * x);
  engine.run(std::lround((std::sqrt(2 * (y - y_contact) / standard_gravity) + 0.005) / dt));
  return ledger.take();
}

TEST(ImpactEnergy, BallDroppedInARestingPotHitsWithItsFreeFallEnergy) {
  const double m = M_PI / 6 * std::pow(0.010, 3) * 3452, g = standard_gravity;
  for (double dt : {1e-6, 2e-6}) {
    // Straight down from 20 mm above the axis onto the bottom of the shell (R - r = 55 mm below
    // the axis): the impact energy is 1/2 m v^2 = m g h with h = 75 mm, all of it normal. The
    // onset is seen at the first step with an overlap, with the half-step velocity: within g dt
    // of the speed at the touch.
    const double h = 0.020 + 0.055, v = std::sqrt(2 * g * h);
    const ImpactTotals t = drop(0.0, 0.020, dt);
    const int wall = static_cast<int>(dem::ContactKind::ball_wall);
    EXPECT_EQ(t.total_collisions(), 1) << "dt " << dt;
    EXPECT_EQ(t.collisions[wall], 1);
    EXPECT_NEAR(t.energy_normal[wall] / (m * g * h), 1.0, 2.5 * g * dt / v) << "dt " << dt;
    EXPECT_NEAR(t.energy_full[wall] / t.energy_normal[wall], 1.0, 1e-9) << "no tangential speed";
    EXPECT_EQ(t.spectrum_counts[SpectrumBins::bin_of(m * g * h)], 1);
    // Off-centre, 30 mm from the axis: it meets the shell where the normal makes an angle alpha
    // with the vertical, cos alpha = |y_c| / (R - r); the normal energy is cos^2 alpha of the full.
    const double x = 0.030, y_c = -std::sqrt(0.055 * 0.055 - x * x), v2 = std::sqrt(2 * g * (0.0 - y_c));
    const double cos_alpha = -y_c / 0.055;
    const ImpactTotals o = drop(x, 0.0, dt);
    EXPECT_EQ(o.total_collisions(), 1);
    const double tol = 2.5 * (g * dt / v2 + v2 * dt / -y_c);  // and the normal seen up to v dt past the touch
    EXPECT_NEAR(o.energy_full[wall] / (0.5 * m * v2 * v2), 1.0, tol) << "dt " << dt;
    EXPECT_NEAR(o.energy_normal[wall] / (0.5 * m * v2 * v2 * cos_alpha * cos_alpha), 1.0, tol) << "dt " << dt;
  }
}

// E_W per kilogram of powder and per second sampled: the powder mass does not enter the
// dynamics, so doubling it leaves the run as it is and halves E_W.
TEST(ImpactEnergy, SpecificImpactEnergyIsTheImpactEnergyPerPowderMassAndTime) {
  MillScene s = testing::lab_scene(40, 0.8, true);
  s.run.settle_time = 0.1;
  s.run.warmup_revolutions = 0.25;
  s.run.sample_revolutions = 2;
  s.run.batch_revolutions = 0.5;
  const MillResult a = run_mill(s);
  ASSERT_GT(a.totals.total_collisions(), 0);
  ASSERT_GT(a.impact_energy, 0.0);
  EXPECT_NEAR(a.sampled_time, 2 * 0.5 * s.revolution_period(), 2 * s.run.time_step);
  EXPECT_NEAR(a.specific_impact_energy.mean / (a.impact_energy / (s.powder_mass * a.sampled_time)), 1.0, 1e-12);
  double by_kind = 0;
  for (double e : a.totals.energy(ImpactSpeed::full_once)) by_kind += e;
  EXPECT_NEAR(a.impact_energy / by_kind, 1.0, 1e-12) << "the full speed once a collision by default";
  s.powder_mass *= 2;
  const MillResult b = run_mill(s);
  EXPECT_EQ(b.totals.total_collisions(), a.totals.total_collisions()) << "the same run";
  EXPECT_EQ(b.impact_energy, a.impact_energy);
  EXPECT_NEAR(b.specific_impact_energy.mean / a.specific_impact_energy.mean, 0.5, 1e-12);
  EXPECT_NEAR(b.specific_impact_energy.stderr_ / a.specific_impact_energy.stderr_, 0.5, 1e-12);
}

// --- "full_once": the full speed at onset, each collision counted once -------------------------

constexpr double radius = 0.0075, density = 3452;  // 15 mm Table 1 balls

double ball_mass() { return 4.0 / 3 * M_PI * std::pow(radius, 3) * density; }

// A 15 mm Table 1 ball (critical damping, no friction: it slides without spinning) that meets the
// floor y = 0 ten steps after the start at normal speed vn and tangential speed vt, under gravity,
// for `seconds`; or with `pair`, two such balls meeting head-on or obliquely at relative speed
// (vt, -vn), without gravity. The ledger's totals, with `rule`.
ImpactTotals collide(double vn, double vt, double seconds, double dt, CollisionRule rule, bool pair = false) {
  const dem::ContactParams c = dem::make_contact_params({3.5e8, 0.23}, {3.5e8, 0.23}, 0.0, 1.0);
  dem::Particles p;
  std::vector<dem::PlaneWall> floor;
  const double gap = 10 * dt * vn;
  if (pair) {
    // Offset along x so that they are in line when they touch (a grazing pair would miss).
    const double slide = 10 * dt * vt;
    p.add_sphere(Vec3(-slide / 2, radius + gap / 2, 0), radius, density);
    p.add_sphere(Vec3(slide / 2, -radius - gap / 2, 0), radius, density);
    p.set_velocity(0, Vec3(vt / 2, -vn / 2, 0));
    p.set_velocity(1, Vec3(-vt / 2, vn / 2, 0));
  } else {
    p.add_sphere(Vec3(0, radius + gap, 0), radius, density);
    p.set_velocity(0, Vec3(vt, -vn, 0));
    floor.push_back({Vec3(0, 1, 0), 0.0, Vec3::Zero()});
  }
  dem::PlaneWalls walls(floor, c, p.size());
  ImpactLedger ledger(1, ImpactSpeed::full_once, rule);
  dem::EngineSettings s;
  s.time_step = dt;
  s.gravity = pair ? Vec3::Zero() : Vec3(0, -standard_gravity, 0);
  dem::Engine<dem::LinearVoigt, dem::PlaneWalls, ImpactLedger> engine(s, c, p, walls, ledger);
  engine.run(std::lround(seconds / dt));
  return ledger.take();
}

// The rule docs/physics.md derives, for the ball against the floor: the hold is the contact
// duration (critical damping: 2 / w, w = sqrt(K / m), K = 4/3 E* sqrt(r)), the threshold g times it.
CollisionRule derived_rule(double dt) {
  const double e_star = 3.5e8 / (2 * (1 - 0.23 * 0.23)), k = 4.0 / 3 * e_star * std::sqrt(radius);
  const double t_c = dem::linear_contact_duration(1.0) / std::sqrt(k / ball_mass());
  return {std::lround(t_c / dt), standard_gravity * t_c};
}

TEST(FullOnce, BouncingBallCountsItsFirstImpactAtFullSpeedAndNotTheChatterOfItsRest) {
  const double m = ball_mass(), dt = 1e-6, vn = 0.5, vt = 1.0, e = std::exp(-2.0);
  const CollisionRule rule = derived_rule(dt);
  ASSERT_NEAR(rule.min_normal_speed, 3.3e-4, 0.1e-4) << "t_c = 34 us";
  ASSERT_EQ(rule.hold_steps, 34);
  const int floor = static_cast<int>(dem::ContactKind::ball_wall);
  // The first impact alone: its full speed, as "full" counts it. The onset sees the speed gained
  // in the 10 steps of fall before it, and one more.
  const ImpactTotals first = collide(vn, vt, 1e-3, dt, rule);
  ASSERT_EQ(first.collisions[floor], 1);
  EXPECT_EQ(first.collisions_once[floor], 1);
  EXPECT_EQ(first.energy_once[floor], first.energy_full[floor]);
  EXPECT_NEAR(first.energy_once[floor] / (0.5 * m * (vn * vn + vt * vt)), 1.0, 2 * 12 * standard_gravity * dt * vn / (vn * vn + vt * vt));

  // Until it rests, sliding at vt: the bounces approach at vn e^k (e = exp(-2), critical damping),
  // 0.5, 0.068, 0.0092, 0.0012 m/s, each after a flight of 2 vn e^k / g (13.8 ms down to 0.25 ms,
  // far beyond the 34 us hold): four collisions in both definitions. The fourth's rebound does
  // not leave the floor: alone on a plane a ball comes to rest without chatter.
  const dem::ContactParams c = dem::make_contact_params({3.5e8, 0.23}, {3.5e8, 0.23}, 0.0, 1.0);
  dem::Particles p;
  p.add_sphere(Vec3(0, radius + 10 * dt * vn, 0), radius, density);
  p.set_velocity(0, Vec3(vt, -vn, 0));
  dem::PlaneWalls walls({{Vec3(0, 1, 0), 0.0, Vec3::Zero()}}, c, p.size());
  ImpactLedger ledger(1, ImpactSpeed::full_once, rule);
  dem::EngineSettings s;
  s.time_step = dt;
  s.gravity = Vec3(0, -standard_gravity, 0);
  dem::Engine<dem::LinearVoigt, dem::PlaneWalls, ImpactLedger> engine(s, c, p, walls, ledger);
  engine.run(std::lround(0.05 / dt));
  const ImpactTotals bounces = ledger.take();
  EXPECT_EQ(bounces.collisions[floor], 4);
  EXPECT_EQ(bounces.collisions_once[floor], 4);
  double want = 0;
  for (int k = 0; k < 4; ++k) want += 0.5 * m * (std::pow(vn * std::pow(e, k), 2) + vt * vt);
  EXPECT_NEAR(bounces.energy_once[floor] / want, 1.0, 1e-3);

  // The chatter of a resting ball in a mill comes from its neighbours' pushes; here the ball,
  // still sliding at vt, is lifted off the floor and let fall back as such a push would leave it,
  // too gently to bounce off again: five grazes at 1e-4 m/s and three re-contacts at 5e-4 m/s,
  // each 10 us after its parting (within the 34 us hold; gravity adds 1e-4 m/s). "full" counts
  // each at the sliding speed, "full_once" none.
  for (auto [lift, speed, times] : {std::tuple{1e-9, 1e-4, 5}, std::tuple{5e-9, 5e-4, 3}})
    for (int k = 0; k < times; ++k) {
      p.y[0] = radius + lift;
      p.vy[0] = -speed;
      engine.run(std::lround(0.02 / dt));
    }
  const ImpactTotals chatter = ledger.take();
  EXPECT_EQ(chatter.collisions[floor], 8);
  EXPECT_EQ(chatter.collisions_once[floor], 0);
  EXPECT_EQ(chatter.energy_once[floor], 0.0);
  EXPECT_NEAR(chatter.energy_full[floor] / (8 * 0.5 * m * vt * vt), 1.0, 1e-3) << "the sliding speed, eight times";
}

TEST(FullOnce, GrazingOnsetIsNoCollision) {
  // Two balls meet at a normal approach of 1e-4 m/s, below the threshold, sliding past each other
  // at 1 m/s: "full" counts 1/2 m (1 m/s)^2, "full_once" nothing; at 1e-3 m/s it counts the same.
  const double dt = 1e-7, m = ball_mass();
  const int pair = static_cast<int>(dem::ContactKind::ball_ball);
  const ImpactTotals graze = collide(1e-4, 1.0, 2e-4, dt, derived_rule(dt), true);
  ASSERT_EQ(graze.collisions[pair], 1);
  EXPECT_NEAR(graze.energy_full[pair] / (0.5 * m), 1.0, 1e-6);
  EXPECT_EQ(graze.collisions_once[pair], 0);
  EXPECT_EQ(graze.energy_once[pair], 0.0);
  const ImpactTotals touch = collide(1e-3, 1.0, 2e-4, dt, derived_rule(dt), true);
  EXPECT_EQ(touch.collisions_once[pair], 1);
  EXPECT_EQ(touch.energy_once[pair], touch.energy_full[pair]);
}

TEST(FullOnce, ReContactAfterTheHoldCountsAgain) {
  // Straight down at 0.5 m/s: the rebound at e vn = 0.068 m/s comes back after 2 e vn / g =
  // 13.8 ms, the next after 1.9 ms. A hold of 0.8 of the first flight counts the second bounce
  // (and not the third, 1.9 ms after its parting); 1.2 of it counts neither.
  const double dt = 1e-6, vn = 0.5, flight = 2 * std::exp(-2.0) * vn / standard_gravity;
  const int floor = static_cast<int>(dem::ContactKind::ball_wall);
  const ImpactTotals shorter = collide(vn, 0.0, 0.02, dt, {std::lround(0.8 * flight / dt), 0.0});
  const ImpactTotals longer = collide(vn, 0.0, 0.02, dt, {std::lround(1.2 * flight / dt), 0.0});
  ASSERT_GE(shorter.collisions[floor], 3);
  EXPECT_EQ(shorter.collisions_once[floor], 2);
  EXPECT_EQ(longer.collisions_once[floor], 1);
  EXPECT_EQ(shorter.energy_normal[floor], longer.energy_normal[floor]) << "the rule changes no other definition";
}

// Two balls collide head-on at 0.1 m/s and part; their velocities are then reversed, `wait`
// steps after the parting, so that they meet again that many steps later: the counts of both
// onsets ("full", "full_once").
std::pair<long, long> pair_recontact(long wait) {
  const double dt = 1e-7, v = 0.1;
  const dem::ContactParams c = dem::make_contact_params({3.5e8, 0.23}, {3.5e8, 0.23}, 0.0, 1.0);
  dem::Particles p;
  p.add_sphere(Vec3(0, radius + 5 * dt * v, 0), radius, density);
  p.add_sphere(Vec3(0, -radius - 5 * dt * v, 0), radius, density);
  p.set_velocity(0, Vec3(0, -v / 2, 0));
  p.set_velocity(1, Vec3(0, v / 2, 0));
  dem::PlaneWalls none({}, c, p.size());
  ImpactLedger ledger(1, ImpactSpeed::full_once, derived_rule(dt));
  dem::EngineSettings s;
  s.time_step = dt;
  s.gravity = Vec3::Zero();
  dem::Engine<dem::LinearVoigt, dem::PlaneWalls, ImpactLedger> engine(s, c, p, none, ledger);
  bool touched = false;
  while (!touched || engine.touching_pairs() > 0) {
    engine.run(1);
    touched = touched || engine.touching_pairs() > 0;
  }
  engine.run(wait);
  for (std::size_t i = 0; i < 2; ++i) p.set_velocity(i, -p.velocity(i));
  engine.run(wait + 1000);
  const ImpactTotals t = ledger.take();
  return {t.total_collisions(), t.total_collisions_once()};
}

TEST(FullOnce, PairMeetingAgainWithinTheHoldIsOneCollision) {
  // The hold is 340 steps of 0.1 us (34 us): back 2 x 10 steps after parting is the same
  // collision, 2 x 400 steps after it a new one.
  EXPECT_EQ(pair_recontact(10), (std::pair<long, long>{2, 1}));
  EXPECT_EQ(pair_recontact(400), (std::pair<long, long>{2, 2}));
}

TEST(FullOnce, HeadOnBinaryCollisionGivesOneHalfMVSquaredInEveryDefinition) {
  // Equal balls at relative speed v: 1/2 (2 m*) v^2 = 1/2 m v^2 (paper Eq. 10's m), all of it normal.
  const double v = 1.0, dt = 1e-7;
  const ImpactTotals t = collide(v, 0.0, 2e-4, dt, derived_rule(dt), true);
  const int pair = static_cast<int>(dem::ContactKind::ball_ball);
  ASSERT_EQ(t.collisions[pair], 1);
  EXPECT_EQ(t.collisions_once[pair], 1);
  const double want = 0.5 * ball_mass() * v * v;
  for (double got : {t.energy_normal[pair], t.energy_full[pair], t.energy_once[pair]}) EXPECT_NEAR(got / want, 1.0, 1e-12);
}

TEST(FullOnce, ObliqueImpactCountsTheFullSpeedAtOnset) {
  // Relative velocity (0.7, -0.5) m/s: "full_once" is "full", 1/2 m (0.49 + 0.25); "normal" 1/2 m 0.25.
  const double dt = 1e-7, m = ball_mass();
  const ImpactTotals t = collide(0.5, 0.7, 2e-4, dt, derived_rule(dt), true);
  const int pair = static_cast<int>(dem::ContactKind::ball_ball);
  ASSERT_EQ(t.collisions[pair], 1);
  EXPECT_EQ(t.energy_once[pair], t.energy_full[pair]);
  EXPECT_NEAR(t.energy_full[pair] / (0.5 * m * 0.74), 1.0, 1e-12);
  // In line at the onset within a step's sliding (0.07 um): the normal tilts by up to 5e-6 rad.
  EXPECT_NEAR(t.energy_normal[pair] / (0.5 * m * 0.25), 1.0, 3e-5);
}

}  // namespace
}  // namespace millopt::mill
