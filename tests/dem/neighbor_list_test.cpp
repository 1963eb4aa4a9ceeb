// The Verlet list never misses a contact: compared with brute force on a dense bed.
#include <gtest/gtest.h>

#include <algorithm>

#include "scenes.h"

namespace millopt::dem {
namespace {

std::size_t brute_force_contacts(const Particles& p) {
  std::size_t c = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double rs = p.radius[i] + p.radius[j];
      if ((p.position(i) - p.position(j)).squaredNorm() < rs * rs) ++c;
    }
  return c;
}

TEST(NeighborList, BuildListsEveryPairWithinTheCutoff) {
  Particles p = testing::random_bed(400, 0.14, 11);
  NeighborList list(0.002, 2);
  list.build(p, nullptr);
  std::size_t brute = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius[i] + p.radius[j] + 0.002;
      if ((p.position(i) - p.position(j)).squaredNorm() < cut * cut) {
        ++brute;
        const std::size_t a = i, b = j;
        bool found = false;
        for (auto k = list.begin(a); k < list.end(a); ++k) found |= list.partner[k] == b;
        EXPECT_TRUE(found) << a << " " << b;
      }
    }
  EXPECT_EQ(list.pair_count(), brute);
  // Sorted into cells: ids form a permutation.
  std::vector<int> seen(p.size(), 0);
  for (auto id : p.id) seen.at(id)++;
  for (int s : seen) EXPECT_EQ(s, 1);
}

// Each thread's halo end bounds its pairs' partners, and is reached by one of them.
TEST(NeighborList, ThreadRangesBoundTheirPartners) {
  Particles p = testing::random_bed(400, 0.14, 11);
  NeighborList list(0.002, 3);
  list.build(p, nullptr);
  ASSERT_EQ(list.range_begin(0), 0u);
  ASSERT_EQ(list.range_end(2), p.size());
  for (int t = 0; t < 3; ++t) {
    std::size_t pairs = 0, last = list.range_end(t);
    for (std::size_t i = list.range_begin(t); i < list.range_end(t); ++i)
      for (auto k = list.begin(i); k < list.end(i); ++k) {
        ASSERT_EQ(list.owner[k], i);
        ASSERT_GT(list.partner[k], i);
        last = std::max<std::size_t>(last, list.partner[k] + 1);
        ++pairs;
      }
    EXPECT_GT(pairs, 0u) << "thread " << t << " has no pairs";
    EXPECT_EQ(list.touch_end(t), last) << "thread " << t;
  }
}

TEST(NeighborList, SkinNeverMissesAContactInADenseFallingBed) {
  const double box = 0.15;
  Particles p = testing::random_bed(600, box, 5);  // 600 of 625 lattice sites
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, 0.3);
  PlaneWalls walls(testing::box_walls(box), c, p.size());
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = 4e-6;
  s.skin = 0.0002;  // thin skin: many rebuilds, the criterion must hold between each
  Engine<LinearVoigt, PlaneWalls, NullImpactSink> engine(s, c, p, walls, sink);
  std::size_t max_contacts = 0;
  for (int k = 0; k < 300; ++k) {
    engine.run(150);  // 0.18 s in all: the bed has fallen
    const std::size_t brute = brute_force_contacts(p);
    ASSERT_EQ(engine.touching_pairs(), brute) << "after step " << engine.step_count();
    max_contacts = std::max(max_contacts, brute);
  }
  EXPECT_GT(max_contacts, 100u) << "the bed must be dense enough to test anything";
  EXPECT_GT(engine.neighbours().builds(), 10);
}

}  // namespace
}  // namespace millopt::dem

namespace millopt::dem {
namespace {

// A periodic z axis: every pair within the cut-off by the minimum image is listed once, with
// the shift that makes it the minimum image.
TEST(NeighborList, PeriodicZListsMinimumImagePairs) {
  Particles p = testing::random_bed(400, 0.14, 11);
  const double period = 0.14, lower = -0.07, skin = 0.002;
  NeighborList list(skin, 2);
  list.set_periodic_z(period, lower);
  list.build(p, nullptr);
  std::size_t brute = 0, across = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(p.z[i], lower);
    EXPECT_LT(p.z[i], lower + period);
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      double dz = p.z[i] - p.z[j];
      dz -= period * std::round(dz / period);
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], cut = p.radius[i] + p.radius[j] + skin;
      if (dx * dx + dy * dy + dz * dz >= cut * cut) continue;
      ++brute;
      int found = 0;
      for (auto k = list.begin(i); k < list.end(i); ++k)
        if (list.partner[k] == j) {
          ++found;
          EXPECT_NEAR(p.z[i] - p.z[j] + list.shift_z[k], dz, 1e-12);
          across += list.shift_z[k] != 0.0;
        }
      EXPECT_EQ(found, 1) << i << " " << j;
    }
  }
  EXPECT_EQ(list.pair_count(), brute);
  EXPECT_GT(across, 10u) << "pairs across the seam must be tested";
}

TEST(NeighborList, PeriodicLengthBelowThreeCellsIsRefused) {
  Particles p = testing::random_bed(50, 0.14, 3);
  NeighborList list(0.002, 1);
  list.set_periodic_z(2.5 * (2 * testing::ball_radius + 0.002), 0.0);
  EXPECT_THROW(list.build(p, nullptr), std::invalid_argument);
}

// A head-on collision across the seam gives the velocities of the same collision in free space.
TEST(NeighborList, CollisionAcrossThePeriodicSeamMatchesFreeSpace) {
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, 0.3);
  const double r = testing::ball_radius, period = 0.1;
  const auto run = [&](bool periodic) {
    Particles p;
    // Free space: the pair straddles z = 0.05; periodic: the same pair, one ball wrapped by a period.
    p.set_velocity(p.add_sphere(Vec3(0, 0, 0.05 - 1.2 * r), r, testing::table1_density), Vec3(0, 0, 0.5));
    p.set_velocity(p.add_sphere(Vec3(0.001, 0, 0.05 + 1.2 * r - (periodic ? period : 0.0)), r, testing::table1_density),
                   Vec3(0, 0, -0.5));
    PlaneWalls walls({}, c, p.size());
    NullImpactSink sink;
    EngineSettings s;
    s.time_step = 2e-6;
    s.gravity = Vec3::Zero();
    if (periodic) {
      s.periodic_z = period;
      s.periodic_z_lower = -0.05;
    }
    Engine<LinearVoigt, PlaneWalls, NullImpactSink> engine(s, c, p, walls, sink);
    engine.run(4000);
    std::vector<Vec3> v(2);
    for (std::size_t i = 0; i < 2; ++i) v[p.id[i]] = p.velocity(i);
    return v;
  };
  const auto free = run(false), wrapped = run(true);
  EXPECT_LT(free[0].z(), 0.0) << "the balls must have collided";
  for (int b = 0; b < 2; ++b) EXPECT_NEAR((free[b] - wrapped[b]).norm(), 0.0, 1e-9) << b;
}

}  // namespace
}  // namespace millopt::dem
