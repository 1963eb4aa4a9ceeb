// A scripted two-ball collision gives exactly one collision with the impact energy 1/2 m v^2.
#include <gtest/gtest.h>

#include "dem/engine.h"
#include "dem/plane_walls.h"
#include "mill/impact_ledger.h"

namespace millopt::mill {
namespace {

TEST(ImpactLedger, TwoBallCollisionEnergyIsExact) {
  dem::Particles p;
  const double r = 0.0075, rho = 3452, v = 1.7;
  p.add_sphere(dem::Vec3(-0.01, 0, 0), r, rho);
  p.add_sphere(dem::Vec3(0.01, 0, 0), r, rho);
  p.set_velocity(0, dem::Vec3(v / 2, 0, 0));
  p.set_velocity(1, dem::Vec3(-v / 2, 0, 0));
  p.set_angular_velocity(0, dem::Vec3(0, 0, 40));  // spin adds a tangential part at the contact
  const dem::ContactParams c = dem::make_contact_params({3.5e8, 0.23}, {3.5e8, 0.23}, 0.8, 1.0);
  dem::PlaneWalls none({}, c, 2);
  ImpactLedger ledger(1, ImpactSpeed::normal);
  dem::EngineSettings s;
  s.time_step = 1e-6;
  s.gravity = dem::Vec3::Zero();
  dem::Engine<dem::LinearVoigt, dem::PlaneWalls, ImpactLedger> engine(s, c, p, none, ledger);
  engine.run(20000);
  const ImpactTotals t = ledger.take();
  const double m = p.mass[0];
  EXPECT_EQ(t.total_collisions(), 1);
  EXPECT_EQ(t.collisions[static_cast<int>(dem::ContactKind::ball_ball)], 1);
  // No force acts before the onset: the impact speed is exactly the approach speed.
  EXPECT_NEAR(t.energy_normal[0], 0.5 * m * v * v, 1e-12);
  const double vt = 40 * r;  // surface speed of the spinning ball at the contact
  EXPECT_NEAR(t.energy_full[0], 0.5 * m * (v * v + vt * vt), 1e-12);
  EXPECT_EQ(t.spectrum_counts[SpectrumBins::bin_of(0.5 * m * v * v)], 1);
  EXPECT_EQ(ledger.take().total_collisions(), 0) << "take() clears the tallies";
}

TEST(ImpactLedger, SpectrumBinsAreLogSpaced) {
  EXPECT_EQ(SpectrumBins::bin_of(1e-13), 0);
  EXPECT_EQ(SpectrumBins::bin_of(0.0), 0);
  EXPECT_EQ(SpectrumBins::bin_of(1.5e-12), 1);
  EXPECT_EQ(SpectrumBins::bin_of(1e-11 * 1.0001), 1 + SpectrumBins::per_decade);
  EXPECT_EQ(SpectrumBins::bin_of(5.0), SpectrumBins::count - 1);
  EXPECT_NEAR(SpectrumBins::lower_edge(1 + SpectrumBins::per_decade), 1e-11, 1e-24);
}

}  // namespace
}  // namespace millopt::mill
