// A monosized charge takes the pair stage's uniform path (contact_batch.h): one radius and one mass
// for every pair instead of four loads. It must be detected only when every ball has the same
// radius and mass, and it must give bit-identical lanes to the general path on the same pairs.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>

#include "dem/contact_batch.h"
#include "scenes.h"

namespace millopt::dem {
namespace {

TEST(UniformBalls, OnlyWhenEveryRadiusAndMassIsTheSame) {
  Particles p = testing::random_bed(200, 0.1, 3);
  const UniformBalls same = UniformBalls::of(p);
  ASSERT_TRUE(same);
  EXPECT_EQ(same.radius, testing::ball_radius);
  EXPECT_EQ(same.mass, p.mass[0]);

  Particles bigger = p;
  bigger.add_sphere(Vec3(0.5, 0.5, 0.5), 1.01 * testing::ball_radius, testing::table1_density);
  EXPECT_FALSE(UniformBalls::of(bigger));
  Particles denser = p;
  denser.add_sphere(Vec3(0.5, 0.5, 0.5), testing::ball_radius, 1.01 * testing::table1_density);
  EXPECT_FALSE(UniformBalls::of(denser));
  EXPECT_FALSE(UniformBalls::of(Particles{}));
}

// Every lane the force pass writes, for the first `n` contacts.
void expect_same_lanes(const ContactBatch& a, const ContactBatch& b, std::size_t n) {
  const auto same = [n](const auto& x, const auto& y, const char* name) {
    EXPECT_EQ(std::memcmp(x.data(), y.data(), n * sizeof(x[0])), 0) << name;
  };
  const LawLanes &la = a.law, &lb = b.law;
  same(la.nx, lb.nx, "nx"); same(la.ny, lb.ny, "ny"); same(la.nz, lb.nz, "nz");
  same(la.overlap, lb.overlap, "overlap"); same(la.m_eff, lb.m_eff, "m_eff"); same(la.r_eff, lb.r_eff, "r_eff");
  same(la.vx, lb.vx, "vx"); same(la.vy, lb.vy, "vy"); same(la.vz, lb.vz, "vz");
  same(la.sx, lb.sx, "sx"); same(la.sy, lb.sy, "sy"); same(la.sz, lb.sz, "sz");
  same(la.fx, lb.fx, "fx"); same(la.fy, lb.fy, "fy"); same(la.fz, lb.fz, "fz");
  same(la.tx, lb.tx, "tx"); same(la.ty, lb.ty, "ty"); same(la.tz, lb.tz, "tz");
  same(la.dissipated, lb.dissipated, "dissipated"); same(la.clamped, lb.clamped, "clamped");
  same(a.impact_mass, b.impact_mass, "impact_mass"); same(a.normal_speed, b.normal_speed, "normal_speed");
  same(a.speed2, b.speed2, "speed2");
}

template <class Law>
void compare_paths() {
  // A bed squeezed to 93 % of its spacing, so that neighbours overlap by a few percent of a radius,
  // moving and spinning at random, with random springs: contacts that stick, slide and clamp.
  Particles p = testing::random_bed(400, 0.15, 11);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.set_position(i, 0.93 * p.position(i));
    p.set_velocity(i, 3.0 * Vec3(u(rng), u(rng), u(rng)));
    p.set_angular_velocity(i, 200.0 * Vec3(u(rng), u(rng), u(rng)));
  }
  NeighborList list(0.4 * testing::ball_radius, 1);
  list.build(p, nullptr);
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    list.spring_x[k] = 3e-4 * u(rng); list.spring_y[k] = 3e-4 * u(rng); list.spring_z[k] = 3e-4 * u(rng);
  }
  const double friction = 0.8;
  const ContactParams params =
      make_contact_params(testing::table1_material(), testing::table1_material(), friction, 0.3);
  const UniformBalls uniform = UniformBalls::of(p);
  ASSERT_TRUE(uniform);

  auto general = std::make_unique<ContactBatch>(), fast = std::make_unique<ContactBatch>();
  for (std::uint32_t k = 0; k < list.pair_count() && !general->full(); ++k) {
    const std::uint32_t i = list.owner[k], j = list.partner[k];
    const bool touches = (p.position(i) - p.position(j)).norm() < p.radius[i] + p.radius[j];
    general->offer(k, touches);
    fast->offer(k, touches);
  }
  ASSERT_EQ(general->size, ContactBatch::capacity) << "the bed should give a full batch of contacts";
  general->compute_forces<Law, false, false>(p, list, params, 1e-6, uniform);
  fast->compute_forces<Law, false, true>(p, list, params, 1e-6, uniform);
  expect_same_lanes(*general, *fast, general->size);
  // The batch takes the law's clamp and slider, and sticks too: |F_t| = mu F_n when sliding.
  int clamped = 0, sliding = 0;
  for (std::size_t h = 0; h < general->size; ++h) {
    const LawLanes& f = general->law;
    const Vec3 tangential(f.tx[h], f.ty[h], f.tz[h]);
    const double normal = (Vec3(f.fx[h], f.fy[h], f.fz[h]) - tangential).norm();
    clamped += f.clamped[h];
    sliding += normal > 0.0 && tangential.norm() >= friction * normal * (1.0 - 1e-9);
  }
  EXPECT_GT(clamped, 0);
  EXPECT_GT(sliding, 0);
  EXPECT_LT(sliding + clamped, static_cast<int>(general->size));
}

TEST(UniformBalls, SameLanesAsTheGeneralPathHertzMindlin) { compare_paths<HertzMindlin>(); }
TEST(UniformBalls, SameLanesAsTheGeneralPathLinearVoigt) { compare_paths<LinearVoigt>(); }

}  // namespace
}  // namespace millopt::dem
