// A periodic axial slice stands for the middle of a long tumbling pot: its E_W and its power
// per ball do not depend on the slice length, and they match the whole pot up to the end
// plates' share. Invalid slices are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mill/filling.h"
#include "mill/mill_run.h"
#include "mill/pot_slice.h"
#include "scenes.h"

namespace millopt::mill {
namespace {

MillScene long_pot() {
  MillScene s = testing::lab_scene(0, 0.75, true);
  s.pot.length = 0.16;  // 16 ball diameters
  s.balls.count = ball_count_for_fill(s.pot, s.balls.diameter, 0.3, s.balls.bed_porosity);
  s.powder_mass = 0.4;
  s.run.threads = 2;
  return s;
}

TEST(PeriodicSlice, SliceLengthDoesNotMatterAndTheWholePotAgrees) {
  const MillScene full = long_pot();
  const MillResult whole = run_mill(full);
  std::vector<MillResult> slices;
  for (double length : {0.07, 0.1}) {
    MillScene s = full;
    s.run.periodic_slice = length;
    slices.push_back(run_mill(s));
    const int expected = static_cast<int>(std::lround(full.balls.count * length / full.pot.length));
    EXPECT_EQ(slices.back().simulated_balls, expected);
    EXPECT_NEAR(slices.back().slice_scale, static_cast<double>(full.balls.count) / expected, 1e-12);
    // The seam neither creates nor loses energy: the balance is as good as the whole pot's.
    EXPECT_LT(slices.back().energy_balance.relative_error(), whole.energy_balance.relative_error() + 0.01);
  }
  const auto rel = [](double a, double b) { return std::abs(a - b) / b; };
  for (const auto& s : slices)
    std::printf("slice: E_W %.4f +- %.4f, power %.4f +- %.4f W, balance %.4f; whole: E_W %.4f +- %.4f, power %.4f +- %.4f W, balance %.4f\n",
                s.specific_impact_energy.mean, s.specific_impact_energy.stderr_, s.power.mean, s.power.stderr_,
                s.energy_balance.relative_error(), whole.specific_impact_energy.mean, whole.specific_impact_energy.stderr_,
                whole.power.mean, whole.power.stderr_, whole.energy_balance.relative_error());
  EXPECT_LT(rel(slices[0].specific_impact_energy.mean, slices[1].specific_impact_energy.mean), 0.06);
  EXPECT_LT(rel(slices[0].power.mean, slices[1].power.mean), 0.04);
  // Measured: 0.9 % and 0.3 % apart (2 sampled revolutions; standard errors 1.3-2.5 %).
  EXPECT_LT(rel(slices[1].specific_impact_energy.mean, whole.specific_impact_energy.mean), 0.06);
  EXPECT_LT(rel(slices[1].power.mean, whole.power.mean), 0.05);
}

bool warns_of_smooth_slice(const MillResult& r) {
  for (const auto& w : r.warnings)
    if (w.find("periodic slice of a pot without fins") != std::string::npos) return true;
  return false;
}

// A smooth pot's end plates drag its charge round; a slice leaves them out (measured on the 60 L
// pot at 0.6 Nc: E_W 8 % low), so its result carries a warning. A pot with fins does not.
TEST(PeriodicSlice, SmoothPotSlicesWarn) {
  MillScene s = long_pot();
  s.run.settle_time = 0.05;
  s.run.warmup_revolutions = 0;
  s.run.sample_revolutions = 1;
  s.run.periodic_slice = 0.07;
  s.run.threads = 1;
  EXPECT_FALSE(warns_of_smooth_slice(run_mill(s)));
  s.pot.fins = Fins{};
  EXPECT_TRUE(warns_of_smooth_slice(run_mill(s)));
}

TEST(PeriodicSlice, RockingTooLongAndTooShortSlicesAreRefused) {
  MillScene s = long_pot();
  s.run.periodic_slice = 0.3;
  EXPECT_THROW(periodic_slice_of(s), std::invalid_argument);
  s.run.periodic_slice = 0.06;  // 6 ball diameters
  EXPECT_THROW(periodic_slice_of(s), std::invalid_argument);
  s.run.periodic_slice = 0.1;
  EXPECT_NO_THROW(periodic_slice_of(s));
  s.rocking = Rocking{};
  s.rocking->amplitude = 0.5;
  s.rocking->frequency = 0.2;
  EXPECT_THROW(periodic_slice_of(s), std::invalid_argument);
}

}  // namespace
}  // namespace millopt::mill
