// A sphere on an incline: stick and slip of the Coulomb slider, and rolling without slipping.
#include <gtest/gtest.h>

#include "scenes.h"

namespace millopt::dem {
namespace {

struct InclineResult {
  double acceleration;  // along the slope [m/s^2]
  double spin_acceleration;  // of omega_z [rad/s^2]; the ball rolls in the -z sense for +x motion
  double speed;         // final speed along the slope [m/s]
};

// The floor is y = 0; gravity is tilted by theta so the slope runs along +x.
template <class Law>
InclineResult roll(double theta, double mu, bool lock_rotation, double dt) {
  const double g = 9.81;
  Particles p;
  p.add_sphere(Vec3(0, testing::ball_radius, 0), testing::ball_radius, testing::table1_density);
  if (lock_rotation) p.inv_inertia[0] = 0.0;  // a sliding block: the slider alone holds it
  const ContactParams params = make_contact_params(testing::table1_material(), testing::table1_material(), mu, 1.0);
  PlaneWalls floor({{Vec3(0, 1, 0), 0.0, Vec3::Zero()}}, params, 1);
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = dt;
  s.gravity = Vec3(g * std::sin(theta), -g * std::cos(theta), 0);
  Engine<Law, PlaneWalls, NullImpactSink> engine(s, params, p, floor, sink);
  const auto steps = [&](double t) { return static_cast<long>(std::lround(t / dt)); };
  engine.run(steps(0.05));  // settle into the contact
  const double v1 = p.vx[0], w1 = p.wz[0], t1 = engine.time();
  engine.run(steps(0.1));
  const double dt_window = engine.time() - t1;
  return {(p.vx[0] - v1) / dt_window, (p.wz[0] - w1) / dt_window, p.vx[0]};
}

template <class Law>
void check_incline(double dt) {
  const double g = 9.81;
  const double mu = 0.5;
  // Block (no rotation) below tan(theta) = mu: sticks. Creep of the tangential spring only.
  {
    const double theta = std::atan(0.3);
    const auto r = roll<Law>(theta, mu, true, dt);
    EXPECT_LT(std::abs(r.speed), 1e-4) << "block must stick";
  }
  // Block above tan(theta) = mu: slides with a = g (sin - mu cos).
  {
    const double theta = std::atan(0.7);
    const auto r = roll<Law>(theta, mu, true, dt);
    EXPECT_NEAR(r.acceleration, g * (std::sin(theta) - mu * std::cos(theta)), 0.01);
  }
  // Free sphere, friction sufficient (mu >= 2/7 tan theta): rolls with a = 5/7 g sin theta.
  {
    const double theta = std::atan(0.7);
    const auto r = roll<Law>(theta, mu, false, dt);
    EXPECT_NEAR(r.acceleration, 5.0 / 7.0 * g * std::sin(theta), 0.01);
    EXPECT_NEAR(-r.spin_acceleration * testing::ball_radius, r.acceleration, 0.01) << "no slip: a = alpha r";
  }
  // Free sphere, friction too small (mu < 2/7 tan theta): slides and spins up at 5 mu g cos / (2 r).
  {
    const double theta = std::atan(0.7), mu_low = 0.1;
    const auto r = roll<Law>(theta, mu_low, false, dt);
    EXPECT_NEAR(r.acceleration, g * (std::sin(theta) - mu_low * std::cos(theta)), 0.01);
    EXPECT_NEAR(-r.spin_acceleration, 5 * mu_low * g * std::cos(theta) / (2 * testing::ball_radius),
                0.01 * 5 * mu_low * g / (2 * testing::ball_radius));
  }
}

TEST(Incline, LinearVoigtTwoTimeSteps) {
  check_incline<LinearVoigt>(1e-5);
  check_incline<LinearVoigt>(2.5e-6);
}

TEST(Incline, HertzMindlinTwoTimeSteps) {
  check_incline<HertzMindlin>(1e-5);
  check_incline<HertzMindlin>(2.5e-6);
}

TEST(Incline, SinglePrecisionLaws) {
  check_incline<SinglePrecision<LinearVoigt>>(1e-5);
  check_incline<SinglePrecision<HertzMindlin>>(1e-5);
}

}  // namespace
}  // namespace millopt::dem
