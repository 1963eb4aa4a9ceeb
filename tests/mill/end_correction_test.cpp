// The end correction counts a pot as one capped slice (both end plates) plus periodic slices:
// the arithmetic against hand-made parts, and a smooth lab pot whose end plates a plain periodic
// slice misses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mill/filling.h"
#include "mill/mill_run.h"
#include "mill/pot_slice.h"
#include "scenes.h"

namespace millopt::mill {
namespace {

MillResult part(double scale, std::initializer_list<double> e_w, std::initializer_list<double> power) {
  MillResult r;
  r.slice_scale = scale;
  r.simulated_balls = 100;
  auto p = power.begin();
  for (double e : e_w) r.batches.push_back({1.0, e, e, e, e, e, *p++, 0.0, 10, {}, 1.0});
  r.specific_impact_energy = batch_mean(r.batches, &BatchRecord::specific_impact_energy);
  r.power = batch_mean(r.batches, &BatchRecord::power);
  r.steps = 1000;
  r.stepping_wall_time = 2.0;
  return r;
}

TEST(EndCorrection, WholePotIsTheCappedSlicePlusPeriodicOnes) {
  // f = 1/4: the pot is one capped slice and three periodic ones.
  const MillResult periodic = part(4.0, {6.0, 7.0, 8.0}, {100.0, 110.0, 120.0});
  const MillResult capped = part(4.0, {10.0, 10.0, 13.0}, {140.0, 140.0, 152.0});
  const MillResult w = whole_pot_from_slices(periodic, capped);
  ASSERT_EQ(w.batches.size(), 3u);
  EXPECT_DOUBLE_EQ(w.batches[0].specific_impact_energy, 0.75 * 6.0 + 0.25 * 10.0);
  EXPECT_DOUBLE_EQ(w.batches[2].power, 0.75 * 120.0 + 0.25 * 152.0);
  EXPECT_DOUBLE_EQ(w.specific_impact_energy.mean, 0.75 * 7.0 + 0.25 * 11.0);
  EXPECT_DOUBLE_EQ(w.power.mean, 0.75 * 110.0 + 0.25 * 144.0);
  // Batch values 7.0, 7.75, 9.25: their standard error of the mean.
  const double se = std::sqrt((1.0 + 0.0625 + 1.5625) / 2.0 / 3.0);  // deviations -1, -0.25, 1.25 from 8
  EXPECT_NEAR(w.specific_impact_energy.stderr_, se, 1e-12);
  EXPECT_EQ(w.simulated_balls, 200);
  EXPECT_EQ(w.steps, 2000);
  EXPECT_DOUBLE_EQ(w.particle_steps_per_second, 2 * 1000.0 * 100 / 4.0);  // two slices of 100 balls, 2 s each
  ASSERT_TRUE(w.capped_slice && w.periodic_slice);
  EXPECT_DOUBLE_EQ(w.capped_slice->specific_impact_energy.mean, 11.0);
  EXPECT_DOUBLE_EQ(w.periodic_slice->power.mean, 110.0);
  EXPECT_THROW(whole_pot_from_slices(periodic, part(4.0, {1.0, 2.0}, {1.0, 2.0})), std::logic_error);
}

TEST(EndCorrection, CappedSliceKeepsTheSliceButAddsTheEndPlates) {
  MillScene s = testing::lab_scene(0, 0.75, false);
  s.pot.length = 0.24;
  s.balls.count = 900;
  s.run.periodic_slice = 0.08;
  const MillScene p = periodic_slice_of(s), c = capped_slice_of(s);
  EXPECT_TRUE(p.pot.periodic);
  EXPECT_FALSE(c.pot.periodic);
  EXPECT_EQ(c.balls.count, 300);
  EXPECT_DOUBLE_EQ(c.pot.length, 0.08);
  EXPECT_DOUBLE_EQ(c.powder_mass, p.powder_mass);
  EXPECT_FALSE(c.run.end_correction);
}

// A smooth 12 cm pot, 24 ball diameters long: its end plates drag the charge, which a periodic
// slice leaves out; the corrected slice puts most of it back in E_W (it may overshoot: the
// plates' zones in an 8-diameter capped slice are not quite apart). The power is far less
// sensitive to the plates here, within about 2 % either way.
TEST(EndCorrection, SmoothPotSliceWithEndPlatesComesCloserToTheWholePot) {
  MillScene full = testing::lab_scene(0, 0.6, false);
  full.pot.length = 0.24;
  full.balls.count = ball_count_for_fill(full.pot, full.balls.diameter, 0.3, full.balls.bed_porosity);
  full.powder_mass = 0.6;
  full.balls.friction = full.wall.friction = 0.3;
  full.run.threads = 2;
  // The normal E_W, for which the end plates' share was measured. With full_once (the default) the
  // sliding on this smooth shell dominates E_W (16.8 against 1.0 J/(kg s)): the periodic slice was
  // then -0.3 % from the whole pot and the corrected one +2.9 % (one run, 2026-12-18), so neither
  // test below would hold, nor is there an end effect to correct.
  full.run.impact_speed = ImpactSpeed::normal;
  const MillResult whole = run_mill(full);
  MillScene sliced = full;
  sliced.run.periodic_slice = 0.08;
  sliced.run.end_correction = true;
  const MillResult corrected = run_mill(sliced);
  ASSERT_TRUE(corrected.periodic_slice && corrected.capped_slice);
  const auto rel = [&](const SliceFigures& r) {
    return (r.specific_impact_energy.mean - whole.specific_impact_energy.mean) / whole.specific_impact_energy.mean;
  };
  const auto rel_power = [&](const SliceFigures& r) { return (r.power.mean - whole.power.mean) / whole.power.mean; };
  const SliceFigures both{corrected.specific_impact_energy, corrected.power};
  std::printf("whole E_W %.4f +- %.4f, %.4f +- %.4f W; periodic slice %+.4f (%+.4f W), corrected %+.4f (%+.4f W), "
              "capped slice %.4f +- %.4f\n",
              whole.specific_impact_energy.mean, whole.specific_impact_energy.stderr_, whole.power.mean,
              whole.power.stderr_, rel(*corrected.periodic_slice), rel_power(*corrected.periodic_slice), rel(both),
              rel_power(both), corrected.capped_slice->specific_impact_energy.mean,
              corrected.capped_slice->specific_impact_energy.stderr_);
  // Measured (seed 1, 2 threads) by two builds whose rounding differs (so two realisations):
  // whole E_W 1.040 +- 0.014 and 1.005 +- 0.022 J/(kg s), 2.22 W; the periodic slice -7.5 % and
  // -13.7 % in E_W, -4.0 % and -1.8 % in power; corrected +4.1 % and +1.4 % in E_W, -0.1 % and
  // +1.8 % in power.
  EXPECT_LT(rel(*corrected.periodic_slice), -0.04);
  EXPECT_LT(std::abs(rel(both)), 0.7 * std::abs(rel(*corrected.periodic_slice)));
  EXPECT_LT(rel_power(*corrected.periodic_slice), -0.01);
  EXPECT_LT(std::abs(rel_power(both)), 0.025);
}

}  // namespace
}  // namespace millopt::mill
