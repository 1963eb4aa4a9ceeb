// The stiff and extreme suite: every case ends in a finite, physically sensible result with its
// stability figures inside the limits, or in a refusal before the run. Runs are short (a few
// seconds at most): a small fin pot, few balls, batches of a fraction of a revolution.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/contact_params.h"
#include "mill/filling.h"
#include "mill/mill_run.h"
#include "mill/stability.h"
#include "scenes.h"

namespace millopt::mill {
namespace {

// A lab pot, D 120 mm, L 60 mm, three 8 x 6 mm fins, 30 Table 1 balls of 10 mm, 0.8 Nc.
MillScene small_pot() {
  MillScene s = testing::table1_fin_pot(0.06, 30);
  s.run.settle_time = 0.1;
  s.run.warmup_revolutions = 0.25;
  s.run.sample_revolutions = 2;
  s.run.batch_revolutions = 0.25;
  return s;
}

// "auto" time step, as the scene reader applies it.
MillScene with_auto_step(MillScene s) {
  s.run.time_step = 1e-6;
  s.run.time_step = analyse_stability(s).auto_time_step;
  return s;
}

// Runs the scene at its auto step and checks what every case must satisfy, with bounds tighter
// than run_mill's own stops (any run that returns meets those): the overlap within what the
// stability analysis expects before the run (the undamped overlap at the largest impact speed),
// the travel per step and the energy balance of the sampled window within the warning limits.
// (Batch by batch the balance can pass the warning limit: a nearly elastic charge, e = 0.99, in
// its second quarter revolution after spin-up reached 0.07-0.16 over four seeds, its window
// 0.03-0.06.)
MillResult run_sane(MillScene s, const char* name) {
  s = with_auto_step(s);
  const StabilityReport st = analyse_stability(s);
  EXPECT_FALSE(st.beyond_limit()) << name;
  EXPECT_GE(st.steps_per_contact, warn_steps_per_contact) << name;
  const MillResult r = run_mill(s);
  EXPECT_TRUE(std::isfinite(r.specific_impact_energy.mean) && std::isfinite(r.specific_impact_energy.stderr_)) << name;
  EXPECT_TRUE(std::isfinite(r.power.mean) && std::isfinite(r.power.stderr_)) << name;
  EXPECT_GE(r.specific_impact_energy.mean, 0.0) << name;
  EXPECT_LE(r.max_overlap_ratio, st.expected_overlap_ratio) << name;
  EXPECT_LT(r.max_step_travel, warn_step_travel) << name;
  EXPECT_LT(r.energy_balance.relative_error(), warn_energy_error) << name;
  return r;
}

TEST(Extreme, SteelBallsAtAutoRunAndTenMicrosecondsIsRefused) {
  MillScene s = small_pot();
  s.balls.count = 10;
  s.balls.material = s.wall.material = {2.1e11, 0.3};
  s.balls.density = 7850;
  s.run.settle_time = 0.05;
  s.run.warmup_revolutions = 0.1;
  s.run.batch_revolutions = 0.1;
  s.run.time_step = 1e-5;
  EXPECT_TRUE(analyse_stability(s).beyond_limit()) << "dt = 10 us must be refused for steel";
  const MillResult r = run_sane(s, "steel");
  EXPECT_LT(r.max_overlap_ratio, 0.01) << "steel barely deforms";
}

TEST(Extreme, VerySoftBallsAreWarnedOrRefusedByTheOverlapBound) {
  // E = 1e6 Pa: expected overlap 7 % of the radius in this pot (warned); 1e5 Pa: 22 % (refused).
  MillScene s = small_pot();
  s.balls.material = s.wall.material = {1e6, 0.23};
  s.run.time_step = 1e-6;
  const StabilityReport st = analyse_stability(s);
  EXPECT_GT(st.expected_overlap_ratio, warn_overlap_ratio);
  EXPECT_FALSE(st.too_soft());
  EXPECT_FALSE(st.warnings.empty());
  const MillResult r = run_sane(s, "E 1e6");
  EXPECT_GT(r.max_overlap_ratio, 0.01) << "soft balls overlap visibly";
  MillScene softer = s;
  softer.balls.material = softer.wall.material = {1e5, 0.23};
  EXPECT_TRUE(analyse_stability(softer).too_soft());
  // Forced through anyway (as --allow-unstable would): a finite result or a diagnosis, never a NaN.
  softer.run.time_step = analyse_stability(softer).auto_time_step;
  try {
    const MillResult f = run_mill(softer);
    EXPECT_TRUE(std::isfinite(f.specific_impact_energy.mean));
  } catch (const dem::NumericalFailure& e) {
    EXPECT_EQ(e.report().quantity, "overlap");
  }
}

TEST(Extreme, SpeedsFromCreepToCentrifuging) {
  MillScene creep = small_pot();
  creep.speed_rpm = 0.05 * creep.critical_speed();
  creep.run.warmup_revolutions = 0.02;
  creep.run.batch_revolutions = 0.02;
  const MillResult slow = run_sane(creep, "0.05 Nc");
  double e_at_1 = 0;
  for (double f : {1.0, 1.5, 3.0}) {
    MillScene s = small_pot();
    s.speed_rpm = f * s.critical_speed();
    s.run.warmup_revolutions = 2;  // time to reach the centrifuged state
    s.run.batch_revolutions = 0.5;
    const MillResult r = run_sane(s, "fast");
    if (f == 1.0) e_at_1 = r.specific_impact_energy.mean;
    if (f == 3.0) {
      // Centrifuged: the charge rides with the shell, impacts and power fall towards zero.
      EXPECT_LT(r.specific_impact_energy.mean, 0.1 * e_at_1);
      EXPECT_LT(std::abs(r.power.mean), 0.2 * slow.power.mean + 0.05);
    }
  }
  EXPECT_GT(slow.power.mean, 0.0) << "a creeping pot still lifts its charge";
}

TEST(Extreme, FillingFromAFewBallsToMoreThanHalf) {
  MillScene sparse = small_pot();
  sparse.balls.count = 1;
  const MillResult one = run_sane(sparse, "one ball");
  EXPECT_EQ(one.totals.collisions[static_cast<int>(dem::ContactKind::ball_ball)], 0);
  MillScene few = small_pot();
  few.balls.count = ball_count_for_fill(few.pot, few.balls.diameter, 0.02, few.balls.bed_porosity);
  EXPECT_GE(few.balls.count, 5);
  const MillResult sparse_fill = run_sane(few, "J = 0.02");
  MillScene full = small_pot();
  full.balls.count = ball_count_for_fill(full.pot, full.balls.diameter, 0.55, full.balls.bed_porosity);
  EXPECT_GT(full.balls.count, 350);
  const MillResult r = run_sane(full, "J = 0.55");
  // 60x the balls: collisions per ball differ between a few balls rattling along the shell and a
  // dense bed (measured 19-21x; the exact figure moves with the last bit of a force), so the
  // bound is 10x: a list that missed contacts in the dense bed would still fall far below it.
  EXPECT_GT(r.totals.total_collisions(), 10 * sparse_fill.totals.total_collisions()) << "60x the balls";
}

TEST(Extreme, BallsOfThreeAndSixtyMillimetresInThe60LPot) {
  MillScene big;
  big.pot = {0.344, 0.690, {3, 0.020, 0.010}};
  big.speed_rpm = 0.8 * critical_speed_rpm(0.344);
  big.balls.diameter = 0.060;
  big.balls.count = 20;
  big.powder_mass = 10.2;
  big.run.settle_time = 0.2;
  big.run.warmup_revolutions = 0.25;
  big.run.sample_revolutions = 2;
  big.run.batch_revolutions = 0.25;
  const MillResult large = run_sane(big, "60 mm");
  EXPECT_GT(large.specific_impact_energy.mean, 0.0);
  MillScene small = big;
  small.balls.diameter = 0.003;
  small.balls.count = 150;
  small.run.settle_time = 0.05;
  small.run.warmup_revolutions = 0.02;
  small.run.batch_revolutions = 0.03;
  run_sane(small, "3 mm");
}

TEST(Extreme, FinsAbsentTallAndWide) {
  MillScene smooth = small_pot();
  smooth.pot.fins = {};
  run_sane(smooth, "no fins");
  MillScene tall = small_pot();
  tall.pot.fins = {3, 0.03, 0.006};  // D/4; the fin tips leave 60 mm between them
  run_sane(tall, "fins D/4");
  MillScene wide = small_pot();
  wide.pot.fins = {3, 0.006, 0.015};  // wider than high
  run_sane(wide, "fins wider than high");
}

TEST(Extreme, FrictionAndRestitutionAtTheirBounds) {
  MillScene slippery = small_pot();
  slippery.pot.fins = {};
  slippery.balls.friction = slippery.wall.friction = 0.0;
  const MillResult zero = run_sane(slippery, "mu 0");
  MillScene grippy = slippery;
  grippy.balls.friction = grippy.wall.friction = 0.8;
  const MillResult usual = run_sane(grippy, "mu 0.8");
  // A frictionless charge in a smooth pot is not lifted: it slides at the bottom.
  EXPECT_LT(std::abs(zero.power.mean), 0.1 * usual.power.mean);
  MillScene sticky = small_pot();
  sticky.balls.friction = sticky.wall.friction = 1.5;
  run_sane(sticky, "mu 1.5");
  for (double e : {0.01, 0.99}) {
    MillScene s = small_pot();
    s.damping_ratio = dem::damping_ratio_for_restitution(dem::ContactLaw::linear_voigt, e);
    run_sane(s, e < 0.5 ? "e 0.01" : "e 0.99");
  }
}

// Amplitude 0 takes the tumbling step (run_mill picks it), so the swing arithmetic is checked with
// a tiny amplitude instead: 1e-4 rad, with swings as long as a revolution so that both runs
// sample the same windows. The swing drive then does work of order A 2 pi f / Omega of the
// tumbling drive's (1e-4 here), and E_W and the power agree with the tumbling run's within their
// combined standard errors (3 sigma): a chaotic charge does not repeat a trajectory.
TEST(Extreme, RockingAtATinyAmplitudeIsTumblingAndSixtyDegreesRuns) {
  MillScene tumbling = small_pot();
  tumbling.run.sample_revolutions = 8;
  MillScene tiny = tumbling;
  tiny.rocking = Rocking{1e-4, (1 - 1e-6) * tumbling.speed_rpm / 60.0};  // ceil(8 x period / swing) = 8
  const MillResult a = run_sane(tumbling, "tumbling");
  const MillResult b = run_sane(tiny, "amplitude 1e-4 rad");
  ASSERT_EQ(b.batches.size(), a.batches.size());
  EXPECT_NE(b.swing_power.stderr_, 0.0) << "the swing drive ran";
  EXPECT_LT(std::abs(b.swing_power.mean), 1e-3 * a.power.mean) << "and did almost no work";
  const auto agree = [](const Estimate& x, const Estimate& y) {
    return std::abs(x.mean - y.mean) <= 3.0 * std::hypot(x.stderr_, y.stderr_);
  };
  EXPECT_TRUE(agree(a.specific_impact_energy, b.specific_impact_energy))
      << a.specific_impact_energy.mean << " +- " << a.specific_impact_energy.stderr_ << " against "
      << b.specific_impact_energy.mean << " +- " << b.specific_impact_energy.stderr_;
  EXPECT_TRUE(agree(a.power, b.power)) << a.power.mean << " +- " << a.power.stderr_ << " against " << b.power.mean << " +- "
                                       << b.power.stderr_;
  // 60 degrees at 60 swings per minute (shorter swings than the paper's 12 per minute, so that a
  // whole swing is sampled in a second), in two batches of half a swing: the swing drive feeds
  // the charge in each half, and its work is a large part of the pot's (about 40 %, measured),
  // far beyond the energy balance's residual: the balance closes only with the swing drive's work
  // counted, and with the right sign.
  MillScene steep = tumbling;
  steep.rocking = Rocking{60.0 * M_PI / 180.0, 1.0};
  steep.run.sample_revolutions = 2;  // ceil(2 revolutions / swing period) = 2 batches
  steep.run.batch_revolutions = 0.5;  // of a swing period
  const MillResult r = run_sane(steep, "amplitude 60 deg");
  ASSERT_EQ(r.batches.size(), 2u);
  for (const auto& batch : r.batches) EXPECT_GT(batch.swing_power, 0.0) << "the swing drive does work";
  const double swing_work = r.swing_power.mean * r.sampled_time;
  EXPECT_GT(swing_work, 0.2 * r.energy_balance.pot_work);
  EXPECT_GT(swing_work, 3.0 * std::abs(r.energy_balance.residual())) << "the balance needs the swing drive's work";
}

}  // namespace
}  // namespace millopt::mill
