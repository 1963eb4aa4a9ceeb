// The OpenMP code of a mill run at 3 threads (a thread with neighbours on both sides) on small
// scenes: the engine's step (its parallel region, barrier and master), the neighbour list's
// parallel builds (for, sections, single, critical), the pot's per-thread screens and power
// tallies and the impact ledger's per-thread totals; once with fins and rocking, once in a
// smooth periodic slice. CI builds this test alone with ThreadSanitizer (.ci/run, preset "tsan"),
// where a data race fails it. In every build it checks that a run at a fixed thread count is one
// run, bit for bit, which a race would seldom leave alone.
#include <gtest/gtest.h>

#include "mill/mill_run.h"
#include "scenes.h"

namespace millopt::mill {
namespace {

// About 3000 steps in all: settling, spin-up, short batches (short enough for ThreadSanitizer).
MillScene short_run(MillScene s) {
  s.run.threads = 3;
  s.run.impact_speed = ImpactSpeed::full;
  s.run.settle_time = 0.005;
  s.run.warmup_revolutions = 0.01;
  s.run.sample_revolutions = 2;
  s.run.batch_revolutions = 0.01;
  return s;
}

void expect_same_run(const MillScene& s) {
  const MillResult a = run_mill(s), b = run_mill(s);
  EXPECT_EQ(a.specific_impact_energy.mean, b.specific_impact_energy.mean);
  EXPECT_EQ(a.power.mean, b.power.mean);
  EXPECT_EQ(a.totals.collisions, b.totals.collisions);
  EXPECT_GT(a.totals.total_collisions(), 0);
}

TEST(RaceCheck, RockingFinPotAtThreeThreads) {
  MillScene s = short_run(testing::lab_scene(60, 0.8, true));
  s.rocking = Rocking{0.3, 2.0};
  expect_same_run(s);
}

TEST(RaceCheck, SmoothPeriodicSliceAtThreeThreads) {
  MillScene s = testing::lab_scene(80, 0.8, false);
  s.pot.length = 0.1;
  s = short_run(s);
  s.run.periodic_slice = 0.07;  // 7 ball diameters
  expect_same_run(s);
}

}  // namespace
}  // namespace millopt::mill
