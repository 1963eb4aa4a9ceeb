// The cost model's price of an evaluation: its predicted work, times the work the settling adds
// (from a probe, then from the finished evaluations of the size), over the rate.
#include <gtest/gtest.h>

#include "mill/stability.h"
#include "runner/cost_model.h"

namespace millopt::runner {
namespace {

mill::MillScene small_pot(double settle_time) {
  mill::MillScene s;
  s.pot.diameter = 0.08;
  s.pot.length = 0.04;
  s.balls.diameter = 0.008;
  s.balls.count = 40;
  s.balls.material.youngs_modulus = 5e6;
  s.wall.material.youngs_modulus = 5e6;
  s.speed_rpm = 0.7 * s.critical_speed();
  s.run.settle_time = settle_time;
  s.run.warmup_revolutions = 0.2;
  s.run.sample_revolutions = 1;
  mill::resolve_auto_time_step(s);
  return s;
}

study::Record finished(double ball_diameter, double predicted, int balls, long steps, double wall) {
  study::Record r;
  r.design.ball_diameter = ball_diameter;
  r.balls = balls;
  r.proposal.predicted_work = predicted;
  r.wall_time = wall;
  study::Measurement m;
  m.simulated_balls = balls;
  m.steps = steps;
  r.measured = m;
  return r;
}

// Finished evaluations set both the rate (work done over wall time) and the work factor (work
// done over work predicted); a size with none takes the nearest size's.
TEST(CostModel, FinishedEvaluationsSetTheRateAndTheWorkFactor) {
  CostModel c;
  c.set_probe(0.01, {1e6, 1.5});
  EXPECT_DOUBLE_EQ(c.work_factor(0.01), 1.5);
  c.observe(finished(0.01, 1e6, 100, 12000, 2.0));  // done 1.2e6 particle-steps in 2 s
  c.observe(finished(0.01, 1e6, 100, 14000, 2.0));  // 1.4e6
  EXPECT_DOUBLE_EQ(c.rate(0.01), 2.6e6 / 4.0);
  EXPECT_DOUBLE_EQ(c.work_factor(0.01), 1.3);  // replaces the probe's
  EXPECT_DOUBLE_EQ(c.work_factor(0.012), 1.3);  // the nearest size
  mill::MillScene s = small_pot(0.3);
  s.balls.diameter = 0.01;
  EXPECT_NEAR(c.predicted_seconds(s), predicted_work(s) * 1.3 / (2.6e6 / 4.0), 1e-9 * c.predicted_seconds(s));
  // A record without a predicted work (an old journal's confirmation) prices the rate only.
  CostModel old;
  old.observe(finished(0.01, 0, 100, 12000, 2.0));
  EXPECT_DOUBLE_EQ(old.work_factor(0.01), 1.0);
  EXPECT_DOUBLE_EQ(old.rate(0.01), 6e5);
}

// The runner's schedule, worked by hand: in order on the first free worker, evaluation k not
// before 0 .. k - lag have finished, the confirmations after the exploration.
TEST(CostModel, MakespanFollowsTheRunnersSchedule) {
  EXPECT_DOUBLE_EQ(makespan({4, 1, 1, 1}, {}, 2, 4), 4.0);   // a sweep: 1 + 1 + 1 beside the 4
  EXPECT_DOUBLE_EQ(makespan({4, 1, 1, 1}, {}, 2, 1), 7.0);   // each waits for the one before
  // Batches of 2 on 2 workers: #2 waits for #0 (t = 4), #3 for #1 (t = 1): 4 + 1 and 1 + 1.
  EXPECT_DOUBLE_EQ(makespan({4, 1, 1, 1}, {}, 2, 2), 5.0);
  EXPECT_DOUBLE_EQ(makespan({1, 1}, {3, 3, 3}, 2, 2), 7.0);  // 1, then 3 + 3 on one worker
  EXPECT_DOUBLE_EQ(makespan({2, 2, 2}, {}, 1, 3), 6.0);
}

// The probe settles the real charge: a settling time too short for the balls to come to rest is
// extended by the run (mill_run.cpp: until the rms speed is below 1 cm/s), and the probe's work
// factor is the work of the evaluation with the settling it needed over the work foreseen; a
// settling long enough adds nothing.
TEST(CostModel, TheProbesWorkFactorIsTheSettlingItNeeded) {
  const mill::MillScene s = small_pot(0.02);
  const Probe short_settle = CostModel::probe(s);
  EXPECT_GT(short_settle.rate, 0);
  // 0.02 s cannot settle balls dropped into the pot: at least one extension of half of it.
  const double foreseen = s.run.settle_time + 1.2 * s.revolution_period();
  EXPECT_GE(short_settle.work_factor, 1 + 0.01 / foreseen - 1e-9);
  EXPECT_LE(short_settle.work_factor, 1 + 0.06 / foreseen + 1e-9) << "at most 6 extensions";
  const Probe long_settle = CostModel::probe(small_pot(1.5));
  EXPECT_NEAR(long_settle.work_factor, 1.0, 1e-9);
}

}  // namespace
}  // namespace millopt::runner
