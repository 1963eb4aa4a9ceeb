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

// One force evaluation of the pot's walls at time t on cleared forces; no ball may escape.
template <class Walls>
void add_wall_forces(Walls& walls, dem::Particles& p, double t, double dt, ImpactLedger& ledger) {
  clear_forces(p);
  std::size_t escaped = dem::no_particle;
  walls.begin_force_evaluation(t, dem::BallTravel{true, 0.0});
  walls.template add_forces<dem::HertzMindlin>(0, p.size(), p, dt, 0, ledger, escaped);
  EXPECT_EQ(escaped, dem::no_particle);
}

// Forces and torques on the first n balls of `p` against a reference, to round-off of the largest force.
template <class Forces>
void expect_same_forces(const Forces& p, const Forces& ref, std::size_t n, double r) {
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
    clear_forces(ref);
    add_wall_forces(walls, p, t, dt, ledger);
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
                                     [&](const Vec3& f, const Vec3& at, double, double) { ref_power += f.dot(spin.cross(at)); });
    }
  }
  ASSERT_GT(touching, 100);
  ASSERT_LT(touching, 250) << "some balls must be clear of the shell";
  expect_same_forces(p, ref, n, r);
  const ImpactTotals got = ledger.take(), want = ref_ledger.take();
  EXPECT_EQ(got.collisions[1], touching) << "each contact starts once";
  EXPECT_EQ(got.collisions[1], want.collisions[1]);
  EXPECT_NEAR(got.energy_full[1], want.energy_full[1], 1e-12 * want.energy_full[1]);
  EXPECT_NEAR(walls.take_power().tumbling, ref_power, 1e-12 * std::abs(ref_power) + 1e-15);
}

// The pot's fins and end plates as plain geometry, in the world frame for the pose `q` (pot frame
// -> world), written apart from PotWalls: each end plate a plane through the pot axis' end, each
// box fin the slab {u >= R - h, |s| <= w/2} in its own radial (u) and tangential (s) directions (a
// centre inside the pot never reaches the slab's far side), a fin of another profile its prism
// (fin_prism, prism_contact) in those directions. The shell as in
// cylinder_inside_contact, for the balls that touch it too. In the order PotWalls adds a ball's
// contacts (shell, plate -z, plate +z, fins), with its history slots.
struct PlainContact {
  dem::SurfaceContact contact;
  std::size_t slot;
  dem::ContactKind kind;
};
std::vector<PlainContact> plain_contacts(const PotGeometry& pot, const Mat3& q, const Vec3& x, double r) {
  std::vector<PlainContact> out;
  const Vec3 axis = q * Vec3::UnitZ();
  const double R = pot.radius(), z = axis.dot(x), hl = 0.5 * pot.length;
  const Vec3 off_axis = x - z * axis;
  const double rho = off_axis.norm();
  if (rho + r > R) out.push_back({{-off_axis / rho, rho + r - R, R * off_axis / rho + z * axis}, 0, dem::ContactKind::ball_wall});
  if (const double gap = z + hl; gap < r) out.push_back({{axis, r - gap, x - gap * axis}, 1, dem::ContactKind::ball_wall});
  if (const double gap = hl - z; gap < r) out.push_back({{-axis, r - gap, x + gap * axis}, 2, dem::ContactKind::ball_wall});
  for (int k = 0; k < pot.fins.count; ++k) {
    const double a = pot.fin_angle(k);
    const Vec3 eu = q * Vec3(std::cos(a), std::sin(a), 0), es = q * Vec3(-std::sin(a), std::cos(a), 0);
    const double u = eu.dot(x), s = es.dot(x);
    if (!pot.fins.is_box()) {
      dem::SurfaceContact c;
      const dem::RoundedPrism prism = fin_prism(pot.fins, R, hl);
      if (!dem::prism_contact(Vec3(u, s, axis.dot(x)), r, prism, c)) continue;
      const Vec3 n = c.normal.x() * eu + c.normal.y() * es + c.normal.z() * axis;
      const Vec3 at = c.point.x() * eu + c.point.y() * es + c.point.z() * axis;
      out.push_back({{n, c.overlap, at}, static_cast<std::size_t>(3 + k), dem::ContactKind::ball_fin});
      continue;
    }
    const double du = std::max(R - pot.fins.height - u, 0.0), ds = std::max(std::abs(s) - 0.5 * pot.fins.width, 0.0);
    const double dist = std::hypot(du, ds);
    if (dist >= r) continue;
    const Vec3 nearest = x + du * eu - std::copysign(ds, s) * es;
    out.push_back({{(x - nearest) / dist, r - dist, nearest}, static_cast<std::size_t>(3 + k), dem::ContactKind::ball_fin});
  }
  return out;
}

// Ball centres in the pot frame at the fins (their inner faces, their sides, the edges between,
// and where they meet the end plates or the shell) and at the end plates, with gaps from -0.3 r
// (overlapping) to 0.3 r; none inside a fin.
std::vector<Vec3> centres_at_fins_and_plates(const PotGeometry& pot, double r, int per_fin, int per_plate) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double R = pot.radius(), h = pot.fins.height, hw = 0.5 * pot.fins.width, hl = 0.5 * pot.length;
  const auto gap = [&] { return 0.3 * r * unit(rng); };
  const auto in_a_fin = [&](const Vec3& c) {
    for (int k = 0; k < pot.fins.count; ++k) {
      const double a = pot.fin_angle(k), u = std::cos(a) * c.x() + std::sin(a) * c.y(), s = -std::sin(a) * c.x() + std::cos(a) * c.y();
      if (u > R - h - 0.7 * r && std::abs(s) < hw + 0.7 * r) return true;
    }
    return false;
  };
  std::vector<Vec3> out;
  for (int k = 0; k < pot.fins.count; ++k) {
    const double a = pot.fin_angle(k), ca = std::cos(a), sa = std::sin(a);
    for (int j = 0; j < per_fin; ++j) {
      // Every other one at an end plate as well.
      const double z = j % 2 ? (hl - 0.7 * r) * unit(rng) : (j % 4 ? 1 : -1) * (hl - r - gap());
      double u, s;
      if (j % 3 == 0) {  // the inner face, and beyond its edges
        u = R - h - r - gap();
        s = (hw + r) * unit(rng);
      } else {  // a side, from the inner edge to the shell
        u = R - h - r + (h + 0.3 * r) * 0.5 * (1 + unit(rng));
        s = (j % 3 == 1 ? 1 : -1) * (hw + r + gap());
      }
      out.emplace_back(ca * u - sa * s, sa * u + ca * s, z);
    }
  }
  for (int j = 0; j < per_plate; ++j) {
    const double z = (j % 2 ? 1 : -1) * (hl - r - gap());
    const double rho = (R - 0.7 * r) * std::sqrt(0.5 * (1 + unit(rng))), phi = std::numbers::pi * unit(rng);
    const Vec3 c(rho * std::cos(phi), rho * std::sin(phi), z);
    if (!in_a_fin(c)) out.push_back(c);
  }
  return out;
}

// A resting pot tilted at the top of its swing (no wall moves, none of the balls moves): each
// contact's force is then the Hertz spring alone, K sqrt(r delta) delta along its normal, so the
// forces give the overlap and normal of every fin, end plate and shell contact, against the
// plain geometry; at least `fin_contacts` on the fins and `several` balls with more than one.
void expect_resting_contacts_of_the_plain_geometry(const PotGeometry& pot, long fin_contacts, long several_least) {
  const double r = 0.01, f = 0.3, dt = 1e-5;
  const PotMotion motion(0.0, Rocking{0.5, f}, 0.0);
  const double t = 0.25 / f;  // theta = A, theta' = 0
  const PotPose pose = motion.pose<true>(t);
  ASSERT_LT(pose.angular_velocity.norm(), 1e-15);
  const dem::ContactParams c = soft_contact();
  dem::Particles p;
  for (const Vec3& x : centres_at_fins_and_plates(pot, r, 80, 300)) p.add_sphere(pose.orientation * x, r, 2500.0);
  const std::size_t n = p.size();
  PotWalls<true, true> walls(pot, motion, c, n, 1, 0.1 * r);
  ImpactLedger ledger(1, ImpactSpeed::full);
  std::size_t escaped = dem::no_particle;
  walls.begin_force_evaluation(t, dem::BallTravel{true, 0.0});
  walls.add_forces<dem::HertzMindlin>(0, n, p, dt, 0, ledger, escaped);
  EXPECT_EQ(escaped, dem::no_particle);

  long fin = 0, plate = 0, shell = 0, several = 0;
  double scale = 0.0;
  std::vector<Vec3> want(n, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const auto contacts = plain_contacts(pot, pose.orientation, p.position(i), r);
    for (const auto& pc : contacts) {
      const double d = pc.contact.overlap;
      want[i] += c.hertz_coefficient * std::sqrt(r * d) * d * pc.contact.normal;
      fin += pc.kind == dem::ContactKind::ball_fin;
      plate += pc.slot == 1 || pc.slot == 2;
      shell += pc.slot == 0;
    }
    several += contacts.size() > 1;
    scale = std::max(scale, want[i].norm());
  }
  ASSERT_GT(fin, fin_contacts) << fin_profile_name(pot.fins.profile) << " fins";
  ASSERT_GT(plate, 180);
  ASSERT_GT(shell, 30);
  ASSERT_GT(several, several_least) << "balls on a fin and an end plate, a fin and the shell, a plate and the shell; "
                                    << fin_profile_name(pot.fins.profile) << " fins";
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 got(p.fx[i], p.fy[i], p.fz[i]), torque(p.tx[i], p.ty[i], p.tz[i]);
    EXPECT_LT((got - want[i]).norm(), 1e-12 * scale) << "ball " << i << " at " << (pose.orientation.transpose() * p.position(i)).transpose()
                                                     << " in the pot frame: " << got.transpose() << " against " << want[i].transpose();
    EXPECT_LT(torque.norm(), 1e-12 * scale * r) << "normal forces act through the centre, ball " << i;
  }
  const ImpactTotals got = ledger.take();
  EXPECT_EQ(got.collisions[1], shell + plate);
  EXPECT_EQ(got.collisions[2], fin);
}

TEST(PotWalls, FinAndEndPlateContactsAreThoseOfThePlainGeometry) {
  // Five fins, so that no fin's frame lines up with the world axes.
  expect_resting_contacts_of_the_plain_geometry(PotGeometry{0.30, 0.16, {5, 0.03, 0.02}, false}, 120, 50);
}

TEST(PotWalls, FinProfileContactsAreThoseOfTheirPrisms) {
  // The same for the fins' other profiles, whose balls go through the prism code: every fin and
  // plate contact, with its slot, against the prism in the fin's own frame.
  Fins trapezoid{5, 0.03, 0.02, FinProfile::trapezoid, 0.012}, rounded{5, 0.03, 0.02, FinProfile::rounded, 0.0};
  // Fewer contacts than the box's: the centres are placed around the box, which holds the profile.
  expect_resting_contacts_of_the_plain_geometry(PotGeometry{0.30, 0.16, trapezoid, false}, 50, 25);
  expect_resting_contacts_of_the_plain_geometry(PotGeometry{0.30, 0.16, rounded, false}, 80, 40);
}

// Balls of radius r at the fins and end plates (centres_at_fins_and_plates) in the pose, moving
// and spinning at random.
dem::Particles moving_balls_at_the_fins(const PotGeometry& pot, const PotPose& pose, double r) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  dem::Particles p;
  for (const Vec3& x : centres_at_fins_and_plates(pot, r, 80, 300)) {
    const std::size_t i = p.add_sphere(pose.orientation * x, r, 2500.0);
    p.set_velocity(i, Vec3(2 * unit(rng), 2 * unit(rng), 2 * unit(rng)));
    p.set_angular_velocity(i, Vec3(50 * unit(rng), 50 * unit(rng), 50 * unit(rng)));
  }
  return p;
}

TEST(PotWalls, FinAndEndPlateContactsOfMovingBallsInAnyPose) {
  // A pot turning and caught mid-swing (a general rotation, walls moving), balls at its fins and
  // end plates with random velocities and spins; two evaluations at the same pose, the second from
  // the springs the first left. Against one batch a ball of the plain geometry's contacts, each
  // with the wall's velocity at its point: the contact points, the springs' slots, the impacts
  // and the drive power must be PotWalls'.
  const PotGeometry pot{0.30, 0.16, {5, 0.03, 0.02}, false};
  const PotMotion motion(5.0, Rocking{0.5, 0.3}, 0.0);
  const double t = 0.77, dt = 1e-5, r = 0.01;
  const PotPose pose = motion.pose<true>(t);
  const dem::ContactParams c = soft_contact();
  dem::Particles p = moving_balls_at_the_fins(pot, pose, r);
  const std::size_t n = p.size();
  using Walls = PotWalls<true, true>;
  Walls walls(pot, motion, c, n, 1, 0.1 * r);
  ImpactLedger ledger(1, ImpactSpeed::full);

  dem::Particles ref = p;
  dem::WallHistory history;
  history.resize(n, Walls::first_fin_slot + pot.fins.count);
  ImpactLedger ref_ledger(1, ImpactSpeed::full);
  double ref_tumbling = 0.0, ref_swing = 0.0;
  const Vec3 spin = pose.spin_rate * pose.axis, swing = pose.swing_rate * Vec3::UnitX();
  long contacts = 0;
  for (int round = 0; round < 2; ++round) {
    clear_forces(ref);
    add_wall_forces(walls, p, t, dt, ledger);
    contacts = 0;
    for (std::size_t i = 0; i < n; ++i) {
      dem::SurfaceBatch batch;
      for (const auto& pc : plain_contacts(pot, pose.orientation, ref.position(i), r)) {
        batch.add(i, pc.contact, ref, pose.angular_velocity.cross(pc.contact.point), history,
                  i * history.slots_per_ball + pc.slot, pc.kind);
        ++contacts;
      }
      batch.flush<dem::HertzMindlin>(c, dt, ref, history, 0, ref_ledger, [&](const Vec3& f, const Vec3& at, double, double) {
        ref_tumbling += f.dot(spin.cross(at));
        ref_swing += f.dot(swing.cross(at));
      });
    }
  }
  ASSERT_GT(contacts, 350);
  expect_same_forces(p, ref, n, r);
  const ImpactTotals got = ledger.take(), want = ref_ledger.take();
  for (int k : {1, 2}) {
    EXPECT_EQ(got.collisions[k], want.collisions[k]) << dem::contact_kind_name(static_cast<dem::ContactKind>(k));
    EXPECT_NEAR(got.energy_full[k], want.energy_full[k], 1e-12 * want.energy_full[k]);
  }
  EXPECT_GT(want.collisions[2], 0);
  const PowerTally power = walls.take_power();
  EXPECT_NEAR(power.tumbling, ref_tumbling, 1e-12 * std::abs(ref_tumbling) + 1e-15);
  EXPECT_NEAR(power.swing, ref_swing, 1e-12 * std::abs(ref_swing) + 1e-15);
}

// The forces of two evaluations (the second from the springs the first left) on moving balls at
// the fins and end plates of a turning, swinging pot.
dem::Particles forces_at_the_fins(const PotGeometry& pot) {
  const PotMotion motion(5.0, Rocking{0.5, 0.3}, 0.0);
  const double t = 0.77, dt = 1e-5, r = 0.01;
  const PotPose pose = motion.pose<true>(t);
  dem::Particles p = moving_balls_at_the_fins(pot, pose, r);
  PotWalls<true, true> walls(pot, motion, soft_contact(), p.size(), 1, 0.1 * r);
  ImpactLedger ledger(1, ImpactSpeed::full);
  for (int round = 0; round < 2; ++round) add_wall_forces(walls, p, t, dt, ledger);
  return p;
}

TEST(PotWalls, AFinPolygonEqualToTheBoxIsTheBox) {
  // A trapezoid as wide at its tip as at the shell is the box, through the prism code: the same
  // forces to rounding. A plate is the box, through the box code: the same forces bit for bit.
  const PotGeometry box{0.30, 0.16, {5, 0.03, 0.02}, false};
  PotGeometry trapezoid = box, plate = box;
  trapezoid.fins.profile = FinProfile::trapezoid;
  trapezoid.fins.top_width = box.fins.width;
  plate.fins.profile = FinProfile::plate;
  const dem::Particles want = forces_at_the_fins(box), prism = forces_at_the_fins(trapezoid), same = forces_at_the_fins(plate);
  expect_same_forces(prism, want, want.size(), 0.01);
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(same.fx[i], want.fx[i]) << i;
    ASSERT_EQ(same.fy[i], want.fy[i]) << i;
    ASSERT_EQ(same.fz[i], want.fz[i]) << i;
    ASSERT_EQ(same.ty[i], want.ty[i]) << i;
  }
}

TEST(PotWalls, FinVolumeIsTheProfileArea) {
  // The volume the fill counts from (free_volume), against the profile's area worked out by hand
  // and against a count of the prism's points on a fine grid inside the pot's flat-base
  // approximation (u <= R). The box's as it always was, to the bit.
  const double R = 0.15, L = 0.2, h = 0.012, w = 0.01, t = 0.004, a = 0.5 * w;
  const auto pot_with = [&](FinProfile profile, double height, double top) {
    return PotGeometry{2 * R, L, {3, height, w, profile, top}, false};
  };
  const double cylinder = std::numbers::pi * R * R * L;
  const PotGeometry box = pot_with(FinProfile::box, h, 0);
  EXPECT_EQ(box.free_volume(), cylinder - 3 * h * w * L);
  const double low = 0.003;  // a rounded fin lower than its half-round: a circular segment
  const std::vector<std::pair<PotGeometry, double>> cases = {
      {box, h * w},
      {pot_with(FinProfile::plate, h, 0), h * w},
      {pot_with(FinProfile::trapezoid, h, t), 0.5 * (w + t) * h},
      {pot_with(FinProfile::trapezoid, h, 0), 0.5 * w * h},
      {pot_with(FinProfile::rounded, h, 0), (h - a) * w + 0.5 * std::numbers::pi * a * a},
      {pot_with(FinProfile::rounded, low, 0), a * a * std::acos((a - low) / a) - (a - low) * std::sqrt(a * a - (a - low) * (a - low))},
  };
  for (const auto& [pot, area] : cases) {
    const char* name = fin_profile_name(pot.fins.profile);
    EXPECT_NEAR(pot.free_volume(), cylinder - 3 * area * L, 1e-12 * cylinder) << name << " " << pot.fins.height;
    const dem::RoundedPrism prism = fin_prism(pot.fins, R, 0.5 * L);
    const int n = 1000;
    const double du = pot.fins.height / n, ds = w / n;
    long in = 0;
    dem::SurfaceContact c;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Vec3 x(R - pot.fins.height + (i + 0.5) * du, -0.5 * w + (j + 0.5) * ds, 0.0);
        in += dem::prism_contact(x, 1e-12, prism, c) && c.overlap > 1e-12;  // the centre inside
      }
    EXPECT_NEAR(static_cast<double>(in) * du * ds, area, 2e-3 * area) << name << " " << pot.fins.height;
  }
}

TEST(PotWalls, ABallInARoundedFinHasLeftThePot) {
  // A centre within the half-round but off its core segment is inside the fin: the step must
  // stop, as for a centre inside a box.
  const PotGeometry pot{0.30, 0.16, {3, 0.03, 0.02, FinProfile::rounded, 0.0}, true};
  const double r = 0.005, R = pot.radius();
  dem::Particles p;
  p.add_sphere(Vec3(R - 0.03 + 0.004, 0.0, 0.0), r, 2500.0);          // in the half-round
  p.add_sphere(Vec3(R - 0.03 - 0.5 * r, 0.0, 0.0), r, 2500.0);        // touching its tip
  PotWalls<true, false> walls(pot, PotMotion(0.0, {}, 0.0), soft_contact(), p.size(), 1, 0.1 * r);
  ImpactLedger ledger(1, ImpactSpeed::full);
  std::size_t escaped = dem::no_particle;
  walls.begin_force_evaluation(0.0, dem::BallTravel{true, 0.0});
  walls.add_forces<dem::HertzMindlin>(0, p.size(), p, 1e-5, 0, ledger, escaped);
  EXPECT_EQ(escaped, 0u);
  EXPECT_LT(p.fx[1], 0.0) << "the tip pushes the other ball towards the axis";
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
