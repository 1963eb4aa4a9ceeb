// Same input and thread count: bit-identical. 1 and 2 threads: the same statistics.
#include <gtest/gtest.h>

#include <cstring>

#include "scenes.h"

namespace millopt::dem {
namespace {

struct BedResult {
  std::vector<double> x, y, z;  // in caller-id order
  double mean_height;
};

BedResult settle(int threads) {
  const double box = 0.13;
  Particles p = testing::random_bed(500, box, 21);
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, 1.0);
  PlaneWalls walls(testing::box_walls(box), c, p.size());
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = 4e-6;  // the linear law at Table 1 stiffness is unstable in a dense bed at 1e-5
  s.threads = threads;
  Engine<LinearVoigt, PlaneWalls, NullImpactSink> engine(s, c, p, walls, sink);
  engine.run(75000);  // 0.3 s: fallen and settled
  BedResult r{std::vector<double>(p.size()), std::vector<double>(p.size()), std::vector<double>(p.size()), 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    r.x[p.id[i]] = p.x[i];
    r.y[p.id[i]] = p.y[i];
    r.z[p.id[i]] = p.z[i];
    r.mean_height += p.y[i] / static_cast<double>(p.size());
  }
  return r;
}

TEST(Determinism, SameThreadCountIsBitIdentical) {
  const auto a = settle(2), b = settle(2);
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.y.data(), b.y.data(), a.y.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.z.data(), b.z.data(), a.z.size() * sizeof(double)), 0);
}

TEST(Determinism, OneAndTwoThreadsGiveTheSameBed) {
  const auto a = settle(1), b = settle(2);
  // A settled bed of 500 balls in a 12 cm box: the mean height agrees to well under a radius.
  EXPECT_NEAR(a.mean_height, b.mean_height, 0.1 * testing::ball_radius);
  EXPECT_LT(a.mean_height, 0.06) << "the bed must have settled";
}

}  // namespace
}  // namespace millopt::dem
