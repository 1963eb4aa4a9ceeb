// The Verlet list never misses a contact: compared with brute force on a dense bed.
#include <gtest/gtest.h>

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
