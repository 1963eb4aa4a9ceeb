// Whole mill runs on small scenes, against statics and simple mechanics.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mill/mill_run.h"
#include "same_result.h"
#include "scenes.h"

namespace millopt::mill {
namespace {

// World position of a snapshot ball: the pot has turned by Omega t since spin-up.
dem::Vec3 to_world(const MillScene& s, const Snapshot& snap, std::size_t i) {
  const double phi = rpm_to_rad_per_s(s.speed_rpm) * snap.time;
  const dem::Vec3& p = snap.position[i];
  return {std::cos(phi) * p.x() - std::sin(phi) * p.y(), std::sin(phi) * p.x() + std::cos(phi) * p.y(), p.z()};
}

// Two runs' estimates agree when their means differ by at most 3 combined standard errors.
::testing::AssertionResult agree(const char* what, const Estimate& a, const Estimate& b) {
  if (std::abs(a.mean - b.mean) <= 3.0 * std::hypot(a.stderr_, b.stderr_)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": " << a.mean << " +- " << a.stderr_ << " against " << b.mean << " +- "
                                       << b.stderr_;
}

std::vector<double> snapshot_times(const MillScene& s, int count) {
  std::vector<double> t;
  const double from = s.run.warmup_revolutions * s.revolution_period();
  const double to = from + s.run.sample_revolutions * s.revolution_period();
  for (int k = 0; k < count; ++k) t.push_back(from + (to - from) * (k + 0.5) / count);
  return t;
}

TEST(MillRun, SingleBallTurnsWithThePotWithoutCollisions) {
  // One ball on the shell of a slowly turning smooth pot. Without rolling resistance it rolls
  // without slipping and, kicked by the spin-up, swings about the bottom as a rolling pendulum
  // (omega^2 = 5 g / (7 (R - r))) with no dissipation: it never leaves the wall.
  MillScene s = testing::lab_scene(1, 0.2, false);
  s.snapshot_times = snapshot_times(s, 16);
  std::vector<Snapshot> snaps;
  const MillResult r = run_mill(s, [&](const Snapshot& x) { snaps.push_back(x); });
  // The one contact with the shell never ends: no onsets, so E_W is exactly zero.
  EXPECT_EQ(r.totals.total_collisions(), 0);
  EXPECT_EQ(r.specific_impact_energy.mean, 0.0);
  // Rolling without slip dissipates nothing: the mean drive power vanishes.
  EXPECT_LT(std::abs(r.power.mean), 1e-5);
  ASSERT_EQ(snaps.size(), 16u);
  const double wall_speed = rpm_to_rad_per_s(s.speed_rpm) * s.pot.radius();
  const double pendulum = std::sqrt(5 * standard_gravity / (7 * (s.pot.radius() - 0.005)));
  double mean_angle = 0;
  for (const auto& snap : snaps) {
    const dem::Vec3 w = to_world(s, snap, 0);
    EXPECT_NEAR(std::hypot(w.x(), w.y()), s.pot.radius() - 0.5 * s.balls.diameter, 1e-4) << "on the wall";
    // The swing is bounded by the kick: amplitude <= wall speed / ((R - r) omega).
    EXPECT_LT(std::abs(std::atan2(w.x(), -w.y())), 1.2 * wall_speed / ((s.pot.radius() - 0.005) * pendulum));
    EXPECT_LT(snap.speed[0], 1.2 * wall_speed);
    mean_angle += std::atan2(w.x(), -w.y()) / 16;
  }
  EXPECT_LT(std::abs(mean_angle), 0.05) << "it swings about the bottom";
  // Seen from the pot, it travels round the wall at -Omega (up to the swing).
  double travelled = 0;
  for (std::size_t k = 1; k < snaps.size(); ++k) {
    const auto& p0 = snaps[k - 1].position[0];
    const auto& p1 = snaps[k].position[0];
    travelled += std::remainder(std::atan2(p1.y(), p1.x()) - std::atan2(p0.y(), p0.x()), 2 * M_PI);
  }
  const double expected = -rpm_to_rad_per_s(s.speed_rpm) * (snaps.back().time - snaps.front().time);
  EXPECT_NEAR(travelled, expected, 0.3);
}

TEST(MillRun, DrivePowerBalancesTheGravityTorqueOfTheLiftedBed) {
  // Steady state: the wall torque on the charge equals M g x_cm (x_cm the horizontal offset of
  // its centre of mass), so P = M g x_cm Omega. The bed is dragged up the +x side for Omega > 0.
  MillScene s = testing::lab_scene(150, 0.5, false);
  s.snapshot_times = snapshot_times(s, 40);
  double x_cm = 0;
  const MillResult r = run_mill(s, [&](const Snapshot& snap) {
    double x = 0;
    for (std::size_t i = 0; i < snap.ball.size(); ++i) x += to_world(s, snap, i).x();
    x_cm += x / static_cast<double>(snap.ball.size()) / 40.0;
  });
  const double M = s.balls.count * M_PI / 6 * std::pow(s.balls.diameter, 3) * s.balls.density;
  const double expected = M * standard_gravity * x_cm * rpm_to_rad_per_s(s.speed_rpm);
  EXPECT_GT(x_cm, 0.1 * s.pot.radius()) << "the bed is lifted on the rising side";
  EXPECT_GT(r.power.mean, 0.0);
  EXPECT_NEAR(r.power.mean / expected, 1.0, 0.1);
  EXPECT_GT(r.power.stderr_, 0.0);
  EXPECT_LT(r.power.stderr_, 0.1 * r.power.mean);
}

double fraction_above_axis(bool fins) {
  MillScene s = testing::lab_scene(120, 0.8, fins);
  s.balls.friction = 0.0;
  s.wall.friction = 0.0;
  s.snapshot_times = snapshot_times(s, 20);
  double above = 0, total = 0;
  run_mill(s, [&](const Snapshot& snap) {
    for (std::size_t i = 0; i < snap.ball.size(); ++i) {
      above += to_world(s, snap, i).y() > 0 ? 1 : 0;
      total += 1;
    }
  });
  return above / total;
}

TEST(MillRun, FinsLiftBallsThatASmoothFrictionlessWallWouldNot) {
  EXPECT_EQ(fraction_above_axis(false), 0.0);
  EXPECT_GT(fraction_above_axis(true), 0.01);
}

// Two runs of one scene on one thread count: the same numbers to the last bit.
void expect_identical(const MillResult& a, const MillResult& b) {
  EXPECT_EQ(a.specific_impact_energy.mean, b.specific_impact_energy.mean);
  EXPECT_EQ(a.power.mean, b.power.mean);
  EXPECT_EQ(a.totals.total_collisions(), b.totals.total_collisions());
  EXPECT_GT(a.totals.collisions[static_cast<int>(dem::ContactKind::ball_fin)], 0);
}

TEST(MillRun, SameSeedAndThreadsGiveIdenticalResults) {
  MillScene s = testing::lab_scene(100, 0.8, true);
  s.run.threads = 2;
  s.run.settle_time = 0.1;
  s.run.warmup_revolutions = 0.2;
  const MillResult a = run_mill(s), b = run_mill(s);
  expect_identical(a, b);
  s.run.seed = 2;
  EXPECT_NE(run_mill(s).totals.total_collisions(), a.totals.total_collisions()) << "the seed changes the packing";
}

// Snapshots end engine calls where a run without them would not: they must change no number.
// The same scene with and without snapshots (in the warm-up and the sampled window, off the
// chunk boundaries), tumbling and rocking: every field of the result but the wall times, bit
// for bit (same_result.h).
TEST(MillRun, SnapshotsChangeNoResult) {
  MillScene s = testing::lab_scene(40, 0.8, true);
  s.run.settle_time = 0.1;
  s.run.warmup_revolutions = 0.1;
  MillScene rocking = testing::lab_scene(20, 0.8, true);
  rocking.rocking = Rocking{30.0 * std::numbers::pi / 180, 2.0};  // 3 swings of 0.5 s
  rocking.run.settle_time = 0.05;
  rocking.run.warmup_revolutions = 0.05;
  for (MillScene scene : {s, rocking}) {
    const MillResult plain = run_mill(scene);
    const double warmup = scene.run.warmup_revolutions * scene.revolution_period();
    scene.snapshot_times = {0.37 * warmup, warmup + 0.0123, warmup + 0.4567};
    int taken = 0;
    const MillResult snapped = run_mill(scene, [&](const Snapshot&) { ++taken; });
    ASSERT_EQ(taken, 3);
    testing::expect_same(plain, snapped, scene.rocking ? "rocking, with snapshots" : "tumbling, with snapshots");
  }
}

// run.batches_per_revolution cuts the same sampled window into k times as many batches of 1/k
// the length (to one step). The trajectory is the whole-batch run's, but the batches' rounding
// to whole steps moves the window's ends by a few steps, and the batch means differ from those
// of whole batches: E_W and the normal dissipation agree within 3 combined standard errors.
TEST(MillRun, BatchesPerRevolutionCutTheSameSampledWindow) {
  MillScene s = testing::lab_scene(60, 0.8, true);
  s.run.settle_time = 0.1;
  s.run.warmup_revolutions = 0.1;
  s.run.sample_revolutions = 4;
  const MillResult whole = run_mill(s);
  s.run.batches_per_revolution = 4;
  const MillResult cut = run_mill(s);
  ASSERT_EQ(whole.batches.size(), 4u);
  ASSERT_EQ(cut.batches.size(), 16u);
  const double dt = s.run.time_step;
  for (const auto& b : cut.batches) EXPECT_NEAR(b.duration, whole.batches[0].duration / 4, dt);
  EXPECT_NEAR(cut.sampled_time, whole.sampled_time, 8 * dt);
  EXPECT_TRUE(agree("E_W", whole.specific_impact_energy, cut.specific_impact_energy));
  EXPECT_TRUE(agree("normal dissipation", whole.specific_dissipation_normal, cut.specific_dissipation_normal));
  // A rocking mill's batches are swing periods (at least 2), cut the same way.
  MillScene rocking = testing::lab_scene(20, 0.8, true);
  rocking.rocking = Rocking{30.0 * std::numbers::pi / 180, 1.0};  // ceil(2 x 0.61 s / 1 s) = 2 swings
  rocking.run.settle_time = 0.05;
  rocking.run.warmup_revolutions = 0.05;
  rocking.run.batches_per_revolution = 2;
  const MillResult swung = run_mill(rocking);
  ASSERT_EQ(swung.batches.size(), 4u);
  EXPECT_NEAR(swung.batches[0].duration, 0.5, dt);
}

// A different thread count may sum the forces in another order, so the trajectory may differ;
// the statistics must not: E_W and power agree within their combined standard errors (3 sigma).
TEST(MillRun, OneAndTwoThreadsGiveTheSameStatistics) {
  MillScene s = testing::lab_scene(100, 0.8, true);
  s.run.settle_time = 0.1;
  s.run.warmup_revolutions = 0.25;
  s.run.sample_revolutions = 4;
  s.run.threads = 1;
  const MillResult one = run_mill(s);
  s.run.threads = 2;
  const MillResult two = run_mill(s);
  EXPECT_TRUE(agree("E_W", one.specific_impact_energy, two.specific_impact_energy));
  EXPECT_TRUE(agree("power", one.power, two.power));
}

// Three threads (a thread with neighbours on both sides, whose halo it receives and passes on)
// with E_W taken from the full relative speed: the same thread count repeats a run bit for bit,
// and against one thread the statistics (E_W, power, collision rate) agree within 3 combined
// standard errors of their batch means. E_W is the full-speed one and never below its normal part.
TEST(MillRun, ThreeThreadsWithTheFullImpactSpeedAgreeWithOneThread) {
  MillScene s = testing::lab_scene(60, 0.8, true);
  s.run.impact_speed = ImpactSpeed::full;
  s.run.threads = 3;
  s.run.settle_time = 0.1;
  s.run.warmup_revolutions = 0.1;
  s.run.batch_revolutions = 0.25;
  MillScene quick = s;
  quick.run.sample_revolutions = 2;
  expect_identical(run_mill(quick), run_mill(quick));

  s.run.sample_revolutions = 12;  // 3 revolutions in batches of a quarter
  const MillResult three = run_mill(s);
  EXPECT_EQ(three.specific_impact_energy.mean, three.specific_impact_energy_full.mean) << "E_W with the full speed";
  for (const auto& b : three.batches) EXPECT_GE(b.specific_impact_energy_full, b.specific_impact_energy_normal);
  s.run.threads = 1;
  const MillResult one = run_mill(s);
  EXPECT_TRUE(agree("E_W", one.specific_impact_energy, three.specific_impact_energy));
  EXPECT_TRUE(agree("power", one.power, three.power));
  const auto collision_rate = [](const MillResult& r) {  // mean and standard error over the batches [1/s]
    Estimate e;
    const double n = static_cast<double>(r.batches.size());
    for (const auto& b : r.batches) e.mean += static_cast<double>(b.collisions) / b.duration / n;
    double ss = 0;
    for (const auto& b : r.batches) ss += std::pow(static_cast<double>(b.collisions) / b.duration - e.mean, 2);
    e.stderr_ = std::sqrt(ss / (n - 1) / n);
    return e;
  };
  EXPECT_TRUE(agree("collisions per second", collision_rate(one), collision_rate(three)));
}

}  // namespace
}  // namespace millopt::mill
