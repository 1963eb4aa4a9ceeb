// The rocking pot against oracles written here, apart from src/mill: its pose and the velocity its
// walls give a contact against a finite difference of the pose theta(t) = A sin(2 pi f (t - t0))
// about world x after Omega (t - t0) about the pot axis (docs/reference/scene.md); one frictionless
// ball in the swinging trough against its equation of motion; the swing drive power of a slowly
// rocked charge against the gravity torque of its centre of mass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "dem/contact_law.h"
#include "dem/contact_params.h"
#include "dem/engine.h"
#include "mill/impact_ledger.h"
#include "mill/mill_run.h"
#include "mill/pot_walls.h"
#include "scenes.h"

namespace millopt::mill {
namespace {

using dem::Vec3;
constexpr double pi = std::numbers::pi;

// The swing angle and its first two derivatives [rad, rad/s, rad/s^2]; 0 before the start.
struct Swing {
  double amplitude, frequency, start;
  double w() const { return 2 * pi * frequency; }
  double s(double t) const { return t > start ? t - start : 0.0; }
  double angle(double t) const { return amplitude * std::sin(w() * s(t)); }
  double rate(double t) const { return t > start ? amplitude * w() * std::cos(w() * s(t)) : 0.0; }
  double acceleration(double t) const { return t > start ? -amplitude * w() * w() * std::sin(w() * s(t)) : 0.0; }
};

// Pot frame -> world: the turn about the pot's own axis, then the swing about world x.
Mat3 oracle_orientation(const Swing& swing, double spin, double t) {
  return (Eigen::AngleAxisd(swing.angle(t), Vec3::UnitX()) * Eigen::AngleAxisd(spin * swing.s(t), Vec3::UnitZ()))
      .toRotationMatrix();
}

// Velocity of the pot's material point that is at world `x` at time t: central difference over
// +-h of the oracle pose (truncation h^2/6 |x'''|, about 1e-9 m/s here; rounding 1e-16 |x| / h).
constexpr double fd_step = 1e-5;  // [s]
Vec3 fd_velocity(const Swing& swing, double spin, double t, const Vec3& x) {
  const Vec3 material = oracle_orientation(swing, spin, t).transpose() * x;
  return (oracle_orientation(swing, spin, t + fd_step) - oracle_orientation(swing, spin, t - fd_step)) * material /
         (2 * fd_step);
}
// The same for the swing alone (the turn held at its value at t): the part the run books as swing power.
Vec3 fd_swing_velocity(const Swing& swing, double t, const Vec3& x) {
  const Mat3 now = Eigen::AngleAxisd(swing.angle(t), Vec3::UnitX()).toRotationMatrix();
  const auto at = [&](double u) { return Eigen::AngleAxisd(swing.angle(u), Vec3::UnitX()).toRotationMatrix(); };
  return (at(t + fd_step) - at(t - fd_step)) * now.transpose() * x / (2 * fd_step);
}

dem::ContactParams soft_contact(double friction, double damping_ratio) {
  dem::ElasticMaterial m;
  m.youngs_modulus = 1e7;
  return dem::make_contact_params(m, m, friction, damping_ratio);
}

// A ball touching exactly one surface of the pot: its centre, the surface's nearest point and the
// normal towards the centre, all in the pot frame, and the overlap.
struct Touch {
  const char* where;
  Vec3 centre, point, normal;
  double overlap;
};

// Shell (off the axis, towards either end plate), both end plates (off the axis) and two fins
// (inner face and side), for a pot of radius R, length L and fins of height h and width w at
// angles 2 pi k / n; ball radius r, overlap 0.1 r.
std::vector<Touch> single_touches(const PotGeometry& pot, double r) {
  const double R = pot.radius(), hl = 0.5 * pot.length, h = pot.fins.height, hw = 0.5 * pot.fins.width, d = 0.1 * r;
  const double between = pi / pot.fins.count;  // half-way between fins 0 and 1
  const auto radial = [](double a) { return Vec3(std::cos(a), std::sin(a), 0); };
  const auto tangential = [](double a) { return Vec3(-std::sin(a), std::cos(a), 0); };
  std::vector<Touch> out;
  for (double z : {0.6 * hl, -0.5 * hl}) {
    const double a = z > 0 ? between : 5 * between;
    out.push_back({"shell", (R - r + d) * radial(a) + z * Vec3::UnitZ(), R * radial(a) + z * Vec3::UnitZ(), -radial(a), d});
  }
  for (double side : {-1.0, 1.0}) {
    const Vec3 at = 0.4 * R * radial(3 * between + 0.3 * side);
    out.push_back({"end plate", at + side * (hl - r + d) * Vec3::UnitZ(), at + side * hl * Vec3::UnitZ(), -side * Vec3::UnitZ(), d});
  }
  {  // fin 1, its inner face, off the fin's middle
    const double a = pot.fin_angle(1), s = 0.3 * hw, z = 0.3 * hl;
    const Vec3 face = (R - h) * radial(a) + s * tangential(a) + z * Vec3::UnitZ();
    out.push_back({"fin face", face - (r - d) * radial(a), face, -radial(a), d});
  }
  {  // fin 3, its trailing side, half-way up
    const double a = pot.fin_angle(3), u = R - 0.5 * h, z = -0.4 * hl;
    const Vec3 side = u * radial(a) - hw * tangential(a) + z * Vec3::UnitZ();
    out.push_back({"fin side", side - (r - d) * tangential(a), side, -tangential(a), d});
  }
  return out;
}

TEST(Rocking, WallsMoveAsTheFiniteDifferenceOfThePose) {
  // A fin pot turning at 5 rad/s and swinging 0.5 rad at 0.3 Hz from t0 = 0.4 s, caught before
  // the start and at four phases (theta of both signs, theta' of both signs). First its pose
  // against the oracle's. Then each ball touches one surface (shell, end plate, fin face or side)
  // and moves, without spin, with the velocity the oracle pose gives the surface's material point
  // at the contact: the relative velocity is zero, so the contact's force is the linear spring
  // K_n delta along the normal alone, no dashpot and no tangential force. A wall velocity wrong by
  // dv adds the dashpots' 2 zeta sqrt(m K) dv (50 N s/m here: 0.7 % of the spring force at
  // 0.1 m/s; the tolerance is 1e-8 of it, the finite difference good to 1e-9 m/s). The drive power booked is F . v_wall with the
  // same oracle velocity, split into swing (theta' alone) and turn.
  const PotGeometry pot{0.30, 0.16, {5, 0.03, 0.02}, false};
  const double spin = 5.0, r = 0.01, dt = 1e-5;
  const Swing swing{0.5, 0.3, 0.4};
  const PotMotion motion(spin, Rocking{swing.amplitude, swing.frequency}, swing.start);
  const dem::ContactParams c = soft_contact(0.8, 0.3);
  const std::vector<Touch> touches = single_touches(pot, r);
  using Walls = PotWalls<true, true>;
  int moving = 0;
  for (double t : {0.2, 0.9, 1.7, 2.6, 3.3}) {
    const PotPose pose = motion.pose<true>(t);
    const Mat3 q = oracle_orientation(swing, spin, t);
    EXPECT_LT((pose.orientation - q).norm(), 1e-14) << "t " << t;
    EXPECT_NEAR(pose.swing_rate, swing.rate(t), 1e-14) << "t " << t;

    dem::Particles p;
    std::vector<Vec3> wall_velocity, swing_velocity, point;
    for (const Touch& k : touches) {
      const std::size_t i = p.add_sphere(q * k.centre, r, 2500.0);
      point.push_back(q * k.point);
      wall_velocity.push_back(fd_velocity(swing, spin, t, point.back()));
      swing_velocity.push_back(fd_swing_velocity(swing, t, point.back()));
      p.set_velocity(i, wall_velocity.back());
      moving += wall_velocity.back().norm() > 0.1;
    }
    Walls walls(pot, motion, c, p.size(), 1, 0.1 * r);
    ImpactLedger ledger(1, ImpactSpeed::full);
    std::size_t escaped = dem::no_particle;
    walls.begin_force_evaluation(t, dem::BallTravel{true, 0.0});
    walls.add_forces<dem::LinearVoigt>(0, p.size(), p, dt, 0, ledger, escaped);
    ASSERT_EQ(escaped, dem::no_particle);
    const PowerTally power = walls.take_power();
    double want_swing = 0, want_turn = 0, scale = 0;
    for (std::size_t i = 0; i < touches.size(); ++i) {
      const Touch& k = touches[i];
      const Vec3 elastic = c.hertz_coefficient * std::sqrt(r) * k.overlap * (q * k.normal);
      const Vec3 got(p.fx[i], p.fy[i], p.fz[i]), torque(p.tx[i], p.ty[i], p.tz[i]);
      EXPECT_LT((got - elastic).norm(), 1e-8 * elastic.norm())
          << k.where << " at t " << t << ": " << got.transpose() << " against the spring's " << elastic.transpose()
          << " (wall velocity " << wall_velocity[i].transpose() << ")";
      EXPECT_LT(torque.norm(), 1e-8 * elastic.norm() * r) << k.where << " at t " << t << ": no tangential force";
      want_swing += got.dot(swing_velocity[i]);
      want_turn += got.dot(wall_velocity[i] - swing_velocity[i]);
      scale += got.norm() * wall_velocity[i].norm();
    }
    EXPECT_NEAR(power.swing, want_swing, 1e-8 * scale + 1e-12) << "t " << t;
    EXPECT_NEAR(power.tumbling, want_turn, 1e-8 * scale + 1e-12) << "t " << t;
    EXPECT_LT(power.dissipated, 1e-8 * scale * dt + 1e-15) << "t " << t;
  }
  EXPECT_GE(moving, 4 * static_cast<int>(touches.size())) << "after the start every wall point moves";
}

TEST(Rocking, FrictionlessBallSlidesAlongTheSwingingTroughAsItsEquationOfMotion) {
  // One frictionless ball at the bottom of a smooth pot (R 60 mm, L 300 mm) that turns at 4 rad/s
  // and swings 0.3 rad at 1 Hz, starting tilted (t0 = -T/4: theta(0) = A, theta'(0) = 0) with the
  // ball at rest on the lowest line, off the middle. A frictionless shell pushes only along its
  // radius, so the turn does nothing to the ball and it stays on the lowest line (world x = 0),
  // at rho = R - r from the axis: in the frame that swings with the pot, X = (0, -rho, zeta), the
  // axial component of m a = N + m g is (rotating frame, omega = theta' e_x)
  //     zeta'' = g sin(theta) + rho theta'' + theta'^2 zeta,
  // gravity along the tilted axis, the Euler force of the ball's offset rho below the swing axis
  // (through the pot centre) and the centrifugal one; zeta(0) = zeta0, zeta'(0) = 0. Integrated
  // here by RK4 and mapped back to the world, against the DEM's ball over two swings (it slides
  // about 12 cm along the axis and back each swing). The DEM's ball sinks into the wall by
  // m N / K_n (3e-8 m) and its step (10 us, 30 per contact period) errs by less than that: they
  // differ by 6e-8 m at most (measured); the tolerance, 1 um, is 1e-5 of the slide. Wrong
  // kinematics miss by centimetres: the Euler term alone is worth 10 cm over the two swings, a
  // reversed swing or a quarter-period phase error tilts the trough the other way, an amplitude
  // taken for degrees leaves it level, and a swing velocity of the wrong sign in the contact has
  // the dashpot kick the ball off the wall.
  const PotGeometry pot{0.12, 0.30, {}, false};
  const double r = 0.005, rho = pot.radius() - r, spin = 4.0, dt = 1e-5, g = standard_gravity;
  const Swing swing{0.3, 1.0, -0.25};
  const PotMotion motion(spin, Rocking{swing.amplitude, swing.frequency}, swing.start);
  const dem::ContactParams c = soft_contact(0.0, 1.0);
  const auto world = [&](double t, double zeta) { return Eigen::AngleAxisd(swing.angle(t), Vec3::UnitX()) * Vec3(0, -rho, zeta); };
  dem::Particles p;
  p.add_sphere(world(0.0, -0.06), r, 2500.0);
  using Walls = PotWalls<false, true>;
  Walls walls(pot, motion, c, 1, 1, 0.1 * r);
  ImpactLedger ledger(1, ImpactSpeed::full);
  dem::EngineSettings es;
  es.time_step = dt;
  es.gravity = Vec3(0, -g, 0);
  dem::Engine<dem::LinearVoigt, Walls, ImpactLedger> engine(es, c, p, walls, ledger);

  // The oracle: RK4 on (zeta, zeta') in steps of 1 ms (error of order 1e-12 m).
  struct State { double zeta, rate; };
  const auto derivative = [&](double t, const State& y) {
    return State{y.rate, g * std::sin(swing.angle(t)) + rho * swing.acceleration(t) + swing.rate(t) * swing.rate(t) * y.zeta};
  };
  const auto add = [](const State& y, double h, const State& k) { return State{y.zeta + h * k.zeta, y.rate + h * k.rate}; };
  State y{-0.06, 0.0};
  double t = 0.0, lowest = y.zeta, highest = y.zeta;
  const double h = 1e-3;
  for (int out = 1; out <= 40; ++out) {  // every 50 ms
    engine.run(5000);
    for (int k = 0; k < 50; ++k, t += h) {
      const State k1 = derivative(t, y), k2 = derivative(t + h / 2, add(y, h / 2, k1)),
                  k3 = derivative(t + h / 2, add(y, h / 2, k2)), k4 = derivative(t + h, add(y, h, k3));
      y = State{y.zeta + h / 6 * (k1.zeta + 2 * k2.zeta + 2 * k3.zeta + k4.zeta),
                y.rate + h / 6 * (k1.rate + 2 * k2.rate + 2 * k3.rate + k4.rate)};
    }
    t = out * 0.05;
    lowest = std::min(lowest, y.zeta);
    highest = std::max(highest, y.zeta);
    const Vec3 want = world(t, y.zeta), got = p.position(0);
    ASSERT_LT((got - want).norm(), 1e-6) << "t " << t << " s: the ball at " << got.transpose() << ", its equation of motion gives "
                                         << want.transpose() << " (zeta " << y.zeta << " m)";
  }
  EXPECT_NEAR(engine.time(), 2.0, 1e-9);
  EXPECT_GT(highest - lowest, 0.1) << "the ball slides along the trough";
  EXPECT_LT(std::max(highest, -lowest) + r, 0.5 * pot.length) << "and never reaches an end plate";
}

TEST(Rocking, SwingPowerOfASlowlyRockedChargeIsItsGravityTorqueTimesTheSwingRate) {
  // 40 balls in the smooth lab pot swinging 0.35 rad at 0.25 Hz and turning once in 15.6 s, with
  // friction 5 at every contact: slow enough for the charge to move quasi-statically, so the
  // walls' torque on it balances gravity's, tau_wall = -(r_cm x M g), up to its rate of change
  // of angular momentum. The swing drive then delivers theta' e_x . tau_wall = -theta' M g z_cm
  // and the turn Omega axis . tau_wall = Omega M g x_cm cos(theta) (the axis is (0, -sin theta,
  // cos theta)), with theta(t) = A sin(2 pi f t) from spin-up and r_cm from the balls' positions in
  // snapshots, five in each batch of a sixteenth of a swing (8 batches, from 1/16 to 9/16 of
  // it: both signs of theta and theta'). The batches' reported powers against these, to 8 % of
  // the largest: measured within 4.2 % (swing) and 4.6 % (turn). The charge's inertia,
  // I_xx theta' theta'' with I_xx = sum m (y^2 + z^2), makes about 1 % of it; the rest is
  // the charge settling towards the lower end plate as the tilt reverses. A swing power of the
  // wrong sign misses by twice the largest, one left out or booked as the turn's by all of it.
  MillScene s = testing::lab_scene(40, 0.5, false);
  const Swing swing{0.35, 0.25, 0.0};  // the snapshots' clock starts at spin-up
  s.rocking = Rocking{swing.amplitude, swing.frequency};
  const double swing_period = 1.0 / swing.frequency;
  s.speed_rpm = 60.0 / (3.9 * swing_period);  // 2 revolutions are 7.8 swings: ceil(7.8) = 8 batches
  s.balls.friction = s.wall.friction = 5.0;
  s.run.warmup_revolutions = 0.25 / s.revolution_period();
  s.run.sample_revolutions = 2;
  s.run.batch_revolutions = 1.0 / 16;  // of a swing period: 0.25 s
  s.run.time_step = analyse_stability(s).auto_time_step;
  const auto whole_steps = [&](double seconds) { return static_cast<double>(std::lround(seconds / s.run.time_step)) * s.run.time_step; };
  const double warm = whole_steps(s.run.warmup_revolutions * s.revolution_period());
  const double batch = whole_steps(s.run.batch_revolutions * swing_period);
  constexpr int per_batch = 5, batches = 8;
  for (int k = 0; k < batches; ++k)
    for (int j = 0; j < per_batch; ++j) s.snapshot_times.push_back(warm + batch * (k + (j + 0.5) / per_batch));
  const double spin = rpm_to_rad_per_s(s.speed_rpm), g = standard_gravity;
  const double m = pi / 6 * std::pow(s.balls.diameter, 3) * s.balls.density;
  std::vector<double> swing_power(batches, 0.0), turn_power(batches, 0.0);
  int taken = 0;
  const MillResult r = run_mill(s, [&](const Snapshot& snap) {
    // M r_cm [kg m] in the world frame: the snapshot's orientation undoes the one it applied,
    // so these are the balls' own positions whatever the pose.
    Vec3 moment = Vec3::Zero();
    for (const Vec3& x : snap.position) moment += m * (snap.orientation * x);
    const int k = taken++ / per_batch;
    swing_power[k] += -swing.rate(snap.time) * g * moment.z() / per_batch;
    turn_power[k] += spin * g * moment.x() * std::cos(swing.angle(snap.time)) / per_batch;
  });
  ASSERT_EQ(taken, batches * per_batch);
  ASSERT_EQ(r.batches.size(), static_cast<std::size_t>(batches));
  const auto [low, high] = std::minmax_element(swing_power.begin(), swing_power.end());
  ASSERT_GT(*high, 2e-3) << "the swing lifts the charge";
  ASSERT_LT(*low, -1e-3) << "and lets it down";
  const double swing_scale = std::max(*high, -*low), turn_scale = *std::max_element(turn_power.begin(), turn_power.end());
  for (int k = 0; k < batches; ++k) {
    EXPECT_NEAR(r.batches[k].swing_power, swing_power[k], 0.08 * swing_scale) << "batch " << k << " of the swing drive [W]";
    EXPECT_NEAR(r.batches[k].power, turn_power[k], 0.08 * turn_scale) << "batch " << k << " of the turn [W]";
  }
}

}  // namespace
}  // namespace millopt::mill
