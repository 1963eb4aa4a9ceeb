// The pot's boundary takes its shell contacts through a vectorised pass and looks only at the
// balls its screen kept (src/mill/pot_walls.h). Both must give what the plain contact geometry
// (dem/wall_geometry.h through dem/surface_batch.h) gives, and the screen must not change a run.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "dem/contact_law.h"
#include "dem/contact_params.h"
#include "dem/engine.h"
#include "mill/filling.h"
#include "mill/impact_ledger.h"
#include "mill/pot_walls.h"

namespace millopt::mill {
namespace {

using dem::Vec3;

dem::ContactParams soft_contact() {
  dem::ElasticMaterial m;
  m.youngs_modulus = 1e7;
  return dem::make_contact_params(m, m, 0.8, 0.3);
}

// Balls around the shell of a smooth pot, at random angles and heights away from the end plates,
// with gaps from -0.3 r (overlapping) to 0.3 r and random velocities and spins; world frame for
// the pose `q`.
dem::Particles balls_at_the_shell(const PotGeometry& pot, const Mat3& q, int count, double r) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  dem::Particles p;
  for (int k = 0; k < count; ++k) {
    const double phi = std::numbers::pi * unit(rng), gap = 0.3 * r * unit(rng);
    const double rho = pot.radius() - r - gap, z = (0.5 * pot.length - 2 * r) * unit(rng);
    const std::size_t i = p.add_sphere(q * Vec3(rho * std::cos(phi), rho * std::sin(phi), z), r, 2500.0);
    p.vx[i] = 2 * unit(rng); p.vy[i] = 2 * unit(rng); p.vz[i] = 2 * unit(rng);
    p.wx[i] = 50 * unit(rng); p.wy[i] = 50 * unit(rng); p.wz[i] = 50 * unit(rng);
  }
  return p;
}

void clear_forces(dem::Particles& p) {
  for (auto* f : {&p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz}) std::fill(f->begin(), f->end(), 0.0);
}

TEST(PotWalls, ShellContactsAreThoseOfTheContactGeometryInAnyPose) {
  // A rocking pot caught mid-swing, so that its frame is a general rotation. Two evaluations at the
  // same pose: the second starts from the springs the first left.
  const PotGeometry pot{0.30, 0.40, {}, false};
  const PotMotion motion(5.0, Rocking{0.5, 0.3}, 0.0);
  const double t = 0.77, dt = 1e-5, r = 0.01;
  const PotPose pose = motion.pose<true>(t);
  const dem::ContactParams c = soft_contact();
  dem::Particles p = balls_at_the_shell(pot, pose.orientation, 300, r);
  const std::size_t n = p.size();
  PotWalls<false, true> walls(pot, motion, c, n, 1, 0.1 * r);
  ImpactLedger ledger(1, ImpactSpeed::full);

  // The reference: each ball's shell contact through the plain geometry, one batch a ball.
  dem::Particles ref = p;
  dem::WallHistory history;
  history.resize(n, PotWalls<false, true>::first_fin_slot);
  ImpactLedger ref_ledger(1, ImpactSpeed::full);
  double ref_power = 0.0;
  int touching = 0;
  const Vec3 spin = pose.spin_rate * pose.axis;
  for (int round = 0; round < 2; ++round) {
    clear_forces(p);
    clear_forces(ref);
    std::size_t escaped = dem::no_particle;
    walls.begin_force_evaluation(t, dem::BallTravel{true, 0.0});
    walls.add_forces<dem::HertzMindlin>(0, n, p, dt, 0, ledger, escaped);
    EXPECT_EQ(escaped, dem::no_particle);
    touching = 0;
    for (std::size_t i = 0; i < n; ++i) {
      dem::SurfaceContact sc;
      if (!dem::cylinder_inside_contact(pose.orientation.transpose() * ref.position(i), r, pot.radius(), sc)) continue;
      ++touching;
      const dem::SurfaceContact w{pose.orientation * sc.normal, sc.overlap, pose.orientation * sc.point};
      dem::SurfaceBatch batch;
      batch.add(i, w, ref, pose.angular_velocity.cross(w.point), history, i * history.slots_per_ball,
                dem::ContactKind::ball_wall);
      batch.flush<dem::HertzMindlin>(c, dt, ref, history, 0, ref_ledger,
                                     [&](const Vec3& f, const Vec3& at, double) { ref_power += f.dot(spin.cross(at)); });
    }
  }
  ASSERT_GT(touching, 100);
  ASSERT_LT(touching, 250) << "some balls must be clear of the shell";
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(ref.fx[i]) + std::abs(ref.fy[i]) + std::abs(ref.fz[i]));
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(p.fx[i], ref.fx[i], 1e-12 * scale) << i;
    EXPECT_NEAR(p.fy[i], ref.fy[i], 1e-12 * scale) << i;
    EXPECT_NEAR(p.fz[i], ref.fz[i], 1e-12 * scale) << i;
    EXPECT_NEAR(p.tx[i], ref.tx[i], 1e-12 * scale * r) << i;
    EXPECT_NEAR(p.ty[i], ref.ty[i], 1e-12 * scale * r) << i;
    EXPECT_NEAR(p.tz[i], ref.tz[i], 1e-12 * scale * r) << i;
  }
  const ImpactTotals got = ledger.take(), want = ref_ledger.take();
  EXPECT_EQ(got.collisions[1], touching) << "each contact starts once";
  EXPECT_EQ(got.collisions[1], want.collisions[1]);
  EXPECT_NEAR(got.energy_full[1], want.energy_full[1], 1e-12 * want.energy_full[1]);
  EXPECT_NEAR(walls.take_power().tumbling, ref_power, 1e-12 * std::abs(ref_power) + 1e-15);
}

// A small fin pot rocking and turning at `spin` x Nc, from the placement on: the charge falls,
// hits the shell, the fins and the end plates.
template <class Walls>
dem::Particles run_rocking_fin_pot(double screen_reach, long steps, double spin_of_critical, Rocking rocking) {
  const PotGeometry pot{0.12, 0.06, {3, 0.012, 0.006}, false};
  const double r = 0.005, spin = spin_of_critical * rpm_to_rad_per_s(critical_speed_rpm(pot.diameter));
  const PotMotion motion(spin, rocking, 0.0);
  dem::Particles p;
  for (const auto& x : place_balls(pot, 2 * r, 150, 3)) p.add_sphere(x, r, 2500.0);
  Walls walls(pot, motion, soft_contact(), p.size(), 1, screen_reach);
  ImpactLedger ledger(1, ImpactSpeed::full);
  dem::EngineSettings es;
  es.time_step = 5e-6;
  es.gravity = Vec3(0, -standard_gravity, 0);
  es.skin = 2 * r;  // rebuilds (which rescreen) rare: the screen must follow the balls' travel
  dem::Engine<dem::HertzMindlin, Walls, ImpactLedger> engine(es, soft_contact(), p, walls, ledger);
  for (int chunk = 0; chunk < 4; ++chunk) engine.run(steps / 4);  // positions set between calls
  return p;
}

TEST(PotWalls, TheScreenChangesNoRun) {
  // Screening at every step (reach 0) against screens kept for a few steps and for hundreds: the
  // same contacts in the same order, so the same state bit for bit. Once with the walls' speed
  // mostly from the spin (3 Nc) and once mostly from the swing (0.8 rad at 5 Hz against 0.5 Nc):
  // a screen that forgot either part of the walls' speed would miss contacts; and once in a
  // resting pot, where only the balls move.
  using Walls = PotWalls<true, true>;
  const long steps = 20000;  // 0.1 s: several fin passes, a third or half a swing
  for (const auto& [spin, rocking] : {std::pair{3.0, Rocking{0.6, 3.0}}, std::pair{0.5, Rocking{0.8, 5.0}}, std::pair{0.0, Rocking{}}}) {
    const dem::Particles every = run_rocking_fin_pot<Walls>(0.0, steps, spin, rocking);
    for (double reach : {0.0005, 0.005}) {
      const dem::Particles kept = run_rocking_fin_pot<Walls>(reach, steps, spin, rocking);
      ASSERT_EQ(kept.size(), every.size());
      for (std::size_t i = 0; i < every.size(); ++i) {
        ASSERT_EQ(kept.x[i], every.x[i]) << "spin " << spin << " Nc, reach " << reach << " m, ball " << i;
        ASSERT_EQ(kept.vy[i], every.vy[i]) << "spin " << spin << " Nc, reach " << reach << " m, ball " << i;
        ASSERT_EQ(kept.wz[i], every.wz[i]) << "spin " << spin << " Nc, reach " << reach << " m, ball " << i;
      }
    }
  }
  EXPECT_THROW(Walls(PotGeometry{0.12, 0.06, {}, false}, PotMotion(1.0, {}, 0.0), soft_contact(), 1, 1, -1e-3),
               std::invalid_argument);
}

}  // namespace
}  // namespace millopt::mill
