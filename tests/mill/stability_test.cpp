// Time scales of a scene against closed forms, and the stability limit against the DEM itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "dem/scenes.h"
#include "mill/mill_run.h"
#include "mill/stability.h"
#include "scenes.h"

namespace millopt::mill {
namespace {

MillScene paper_60L() {
  MillScene s;
  s.pot = {0.344, 0.690, {3, 0.020, 0.010}};
  s.speed_rpm = 0.8 * critical_speed_rpm(0.344);
  s.balls.diameter = 0.015;
  s.balls.count = 7870;
  s.powder_mass = 10.2;
  s.run.time_step = 1e-5;
  return s;
}

TEST(Stability, PaperTable1FiguresMatchClosedForms) {
  const StabilityReport r = analyse_stability(paper_60L());
  // Linear ball-ball contact of 15 mm balls: K = 1.5087e7 N/m, m* = 3.0495e-3 kg.
  const double m_eff = M_PI / 6 * std::pow(0.015, 3) * 3452 / 2;
  const double w = std::sqrt(1.5087e7 / m_eff);
  EXPECT_NEAR(r.ball_ball.frequency, w, 1e-3 * w);
  // Critical damping: force zero at w t = 2; stability 2 (sqrt 2 - 1) / w.
  EXPECT_NEAR(r.ball_ball.contact_duration, 2 / w, 1e-3 / w);
  EXPECT_NEAR(r.ball_ball.stability_limit, 2 * (std::sqrt(2.0) - 1) / w, 1e-3 / w);
  EXPECT_NEAR(r.single_contact_limit, 11.8e-6, 0.1e-6);
  // The paper's 10 us step: 2.8 steps per contact and beyond the dense-bed limit.
  EXPECT_NEAR(r.steps_per_contact, 2.84, 0.02);
  EXPECT_TRUE(r.beyond_limit());
  EXPECT_FALSE(r.warnings.empty());
  // Rayleigh time pi r sqrt(rho/G)/(0.1631 nu + 0.8766), G = E / (2 (1 + nu)).
  EXPECT_NEAR(r.rayleigh_time, M_PI * 0.0075 * std::sqrt(3452 / (3.5e8 / 2.46)) / (0.1631 * 0.23 + 0.8766), 1e-9);
  // Shell speed plus free fall across the pot.
  EXPECT_NEAR(r.max_impact_speed, rpm_to_rad_per_s(0.8 * 72.11) * 0.172 + std::sqrt(2 * standard_gravity * 0.344), 0.01);
  // Spin mode of a ball against shell and end plate plus a neighbour (3 contacts share its spin):
  // mass m / 8.5 on k_t = K_w / (2 (1 + nu)), damping ratio sqrt(8.5).
  const double m = 2 * m_eff, K_w = 4.0 / 3 * 3.5e8 / (2 * (1 - 0.23 * 0.23)) * std::sqrt(0.0075);
  const double w_spin = std::sqrt(8.5 * K_w / 2.46 / m), z_spin = std::sqrt(8.5);
  EXPECT_NEAR(r.ball_wall.spin_limit, 2 * (std::sqrt(1 + z_spin * z_spin) - z_spin) / w_spin, 1e-3 * r.ball_wall.spin_limit);
  EXPECT_NEAR(r.spin_limit, 3.03e-6, 0.02e-6);
  EXPECT_NEAR(r.stability_limit, r.spin_limit, 1e-15) << "the spin mode is the tightest limit for Table 1";
  EXPECT_NEAR(r.auto_time_step, std::min({0.5 * 0.7 * r.single_contact_limit, 0.8 * r.spin_limit, r.contact_duration / 8}),
              1e-12);
}

// The spin mode in the DEM, where it is exact: a ball at rest on a floor, pushed sideways, moves in
// u = x + r phi (mass m / 3.5, translation plus rotation) on the tangential spring and dashpot,
// decoupled from the normal spring. Below the closed-form limit the mode dies away and the ball
// rolls on at 5/7 of the push (its angular momentum about the contact point is kept); beyond it
// the mode grows until the slider slips. One ball on a flat floor has no chaos to hide behind, so
// the limit is checked 3 % either side.
template <class Law>
double spin_mode_growth(double factor_of_limit) {
  const double r = dem::testing::ball_radius, g = 9.81;
  const auto params = dem::make_contact_params(dem::testing::table1_material(), dem::testing::table1_material(), 0.8, 1.0);
  dem::Particles p;
  p.add_sphere(dem::Vec3(0, r, 0), r, dem::testing::table1_density);
  const double m = 1.0 / p.inv_mass[0];
  // The static overlap under the ball's weight (Hertz: solve m g = K delta^1.5 by iteration).
  double overlap = 1e-6;
  for (int i = 0; i < 50; ++i) overlap = m * g / Law::stiffness(params, overlap, m, r).kn;
  p.y[0] = r - overlap;
  const dem::Stiffness s = Law::stiffness(params, overlap, m, r);
  const double zeta = s.eta_t / (2.0 * std::sqrt(s.kt * m));
  dem::PlaneWalls floor({{dem::Vec3(0, 1, 0), 0.0, dem::Vec3::Zero()}}, params, 1);
  dem::NullImpactSink sink;
  dem::EngineSettings es;
  es.time_step = factor_of_limit * spin_mode_limit(s.kt, m, zeta, 1);
  dem::Engine<Law, dem::PlaneWalls, dem::NullImpactSink> engine(es, params, p, floor, sink);
  engine.run(1);
  const double push = 1e-6;  // [m/s]: the spring stays far below the slider's cap
  p.vx[0] = push;
  double peak = 0;
  for (int i = 0; i < 2000; ++i) {
    engine.run(1);
    if (i >= 1800) peak = std::max(peak, std::abs(p.vx[0]));
  }
  return peak / push;
}

TEST(Stability, SpinModeLimitIsSharpForOneContact) {
  EXPECT_NEAR(spin_mode_growth<dem::LinearVoigt>(0.97), 5.0 / 7.0, 1e-3) << "stable: rolls on at 5/7 of the push";
  EXPECT_GT(spin_mode_growth<dem::LinearVoigt>(1.03), 10.0) << "unstable just beyond the limit";
  EXPECT_NEAR(spin_mode_growth<dem::HertzMindlin>(0.97), 5.0 / 7.0, 1e-3);
  EXPECT_GT(spin_mode_growth<dem::HertzMindlin>(1.03), 10.0);
}

// Several contacts share a ball's spin; the limit takes three (1 + 2.5 n = 8.5) for a wall contact.
// That is conservative: the stiffest mode of a ball in a corner of three perpendicular walls has
// 7.5 k_t / m (eigenvalues of the 6 x 6 stiffness and mass, tangential and normal springs), and
// such a ball stays at rest up to 1.5 x that limit in the DEM. In a small fin pot of 60 balls the
// energy balance stopped runs at 1.2-1.5 x the limit once a ball had wedged, but the wedging is
// chaotic (a change in the last bit of a force moves it, and 1.7-2.5 x ran through), so it cannot
// be a test. What is tested in the pot: at "auto" the energy balance closes.
TEST(Stability, AutoStepClosesTheEnergyBalanceInAFinPot) {
  MillScene s = testing::table1_fin_pot(0.04, 60);
  s.run.settle_time = 0.2;
  s.run.warmup_revolutions = 1;
  s.run.sample_revolutions = 5;
  s.run.time_step = 1e-6;
  s.run.time_step = analyse_stability(s).auto_time_step;
  const MillResult ok = run_mill(s);
  for (const auto& b : ok.batches) EXPECT_LT(b.energy.relative_error(), warn_energy_error);
  EXPECT_LT(ok.max_overlap_ratio, 0.01);
}

TEST(Stability, SteelBallsNeedMuchSmallerSteps) {
  MillScene s = paper_60L();
  s.balls.material = {2.1e11, 0.3};
  s.wall.material = {2.1e11, 0.3};
  s.balls.density = 7850;
  const StabilityReport r = analyse_stability(s);
  EXPECT_TRUE(r.beyond_limit()) << "dt = 10 us must be refused for steel";
  EXPECT_LT(r.auto_time_step, 1e-6);
  EXPECT_GT(r.auto_time_step, 1e-8);
  s.law = dem::ContactLaw::hertz_mindlin;
  const StabilityReport h = analyse_stability(s);
  // Hertz: the peak overlap at the largest impact speed, (5 m* v^2 / (4 K))^(2/5), with K from the
  // materials: 4/3 E* sqrt(R*), E* = E / (2 (1 - nu^2)) for two steel balls, R* = r / 2.
  const double m_eff = M_PI / 6 * std::pow(0.015, 3) * 7850 / 2;
  const double K = 4.0 / 3 * 2.1e11 / (2 * (1 - 0.3 * 0.3)) * std::sqrt(0.0075 / 2);
  // Shell speed at 0.8 N_c (Omega_c = 2 sqrt(g / (2 D)), Eq. 11) plus free fall across the pot.
  const double v = 0.8 * 2 * std::sqrt(standard_gravity / (2 * 0.344)) * 0.172 + std::sqrt(2 * standard_gravity * 0.344);
  ASSERT_NEAR(h.max_impact_speed, v, 1e-12 * v);
  const double delta = std::pow(5 * m_eff * v * v / (4 * K), 0.4);
  EXPECT_NEAR(h.ball_ball.peak_overlap_ratio * 0.0075, delta, 1e-9 * delta);
  EXPECT_NEAR(h.ball_ball.stiffness, 1.5 * K * std::sqrt(delta), 1e-9 * h.ball_ball.stiffness) << "tangent stiffness there";
  EXPECT_NEAR(h.ball_ball.frequency, std::sqrt(1.5 * K * std::sqrt(delta) / m_eff), 1e-9 * h.ball_ball.frequency);
  // Undamped Hertz contact time 2.9432 delta_max / v (Johnson, Contact Mechanics, ch. 11).
  EXPECT_NEAR(h.ball_ball.contact_duration, 2.9432 * delta / v, 1e-9 * h.ball_ball.contact_duration);
}

// The dense-bed factor is a measurement: check it where it was measured, a settled bed of 500
// Table 1 balls with critical damping, stable at the bed limit and unstable at the single-contact one.
dem::Particles settle_bed(double dt, bool& failed) {
  const double box = 0.13;
  dem::Particles p = dem::testing::random_bed(500, box, 21);
  const auto c = dem::make_contact_params(dem::testing::table1_material(), dem::testing::table1_material(), 0.8, 1.0);
  dem::PlaneWalls walls(dem::testing::box_walls(box), c, p.size());
  dem::NullImpactSink sink;
  dem::EngineSettings s;
  s.time_step = dt;
  dem::Engine<dem::LinearVoigt, dem::PlaneWalls, dem::NullImpactSink> engine(s, c, p, walls, sink);
  failed = false;
  try {
    engine.run(static_cast<long>(0.3 / dt));
  } catch (const dem::NumericalFailure&) {
    failed = true;
  }
  return p;
}

TEST(Stability, DenseBedLimitHoldsInTheDem) {
  const StabilityReport r = analyse_stability(paper_60L());
  bool failed = false;
  settle_bed(r.stability_limit, failed);
  EXPECT_FALSE(failed) << "stable at the dense-bed limit";
  settle_bed(r.single_contact_limit, failed);
  EXPECT_TRUE(failed) << "a dense bed is unstable at the single-contact limit";
}

}  // namespace
}  // namespace millopt::mill
