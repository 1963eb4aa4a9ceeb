// The specific impact energy of paper Eq. 10, E_W = (sum of the impact energies) / (W t): a ball
// dropped in a resting pot against its free fall, and a mill run against its own sums.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/engine.h"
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
  for (double e : a.totals.energy_normal) by_kind += e;
  EXPECT_NEAR(a.impact_energy / by_kind, 1.0, 1e-12) << "the normal speed by default";
  s.powder_mass *= 2;
  const MillResult b = run_mill(s);
  EXPECT_EQ(b.totals.total_collisions(), a.totals.total_collisions()) << "the same run";
  EXPECT_EQ(b.impact_energy, a.impact_energy);
  EXPECT_NEAR(b.specific_impact_energy.mean / a.specific_impact_energy.mean, 0.5, 1e-12);
  EXPECT_NEAR(b.specific_impact_energy.stderr_ / a.specific_impact_energy.stderr_, 0.5, 1e-12);
}

}  // namespace
}  // namespace millopt::mill
