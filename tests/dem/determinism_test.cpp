// Same input and thread count: bit-identical. Other thread counts: the same forces up to the
// order of the sums, and the same statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "scenes.h"

namespace millopt::dem {
namespace {

struct BedResult {
  std::vector<double> x, y, z;  // in caller-id order
  double mean_height;
};

constexpr double bed_box = 0.13;  // [m]

// `steps` steps of the bed `p` in the box on `threads` threads; returns the touching pairs.
std::size_t run_bed(Particles& p, int threads, long steps) {
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, 1.0);
  PlaneWalls walls(testing::box_walls(bed_box), c, p.size());
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = 4e-6;  // the linear law at Table 1 stiffness is unstable in a dense bed at 1e-5
  s.threads = threads;
  Engine<LinearVoigt, PlaneWalls, NullImpactSink> engine(s, c, p, walls, sink);
  engine.run(steps);
  return engine.touching_pairs();
}

BedResult settle(int threads) {
  Particles p = testing::random_bed(500, bed_box, 21);
  run_bed(p, threads, 75000);  // 0.3 s: fallen and settled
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

// Not named Determinism.*: CI's sanitizer stage leaves those out as heavy, and this one (20 s
// there) checks the halo indexing. Each thread's pairs reach beyond its range into a halo, added to the balls' forces after the
// pair stage. With 7 threads on 500 balls a range (~70 balls) is thinner than a cell layer, so
// halos span several ranges. The forces on every ball must equal the one-thread forces up to
// the rounding of a different summation order.
TEST(ThreadRanges, AnyThreadCountGivesTheSameForces) {
  Particles packed = testing::random_bed(500, bed_box, 21);
  run_bed(packed, 1, 75000);  // 0.3 s: fallen into a bed, most balls touching
  std::vector<std::array<double, 6>> reference;  // force and torque in caller-id order, 1 thread
  for (int threads : {1, 2, 3, 4, 7}) {
    Particles p = packed;
    // The list and one force evaluation.
    ASSERT_GT(run_bed(p, threads, 0), 400u) << "the bed must be packed";
    std::vector<std::array<double, 6>> f(p.size());
    double scale = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      f[p.id[i]] = {p.fx[i], p.fy[i], p.fz[i], p.tx[i], p.ty[i], p.tz[i]};
      scale = std::max({scale, std::abs(p.fx[i]), std::abs(p.fy[i]), std::abs(p.fz[i])});
    }
    if (threads == 1) {
      reference = f;
      continue;
    }
    for (std::size_t b = 0; b < f.size(); ++b)
      for (int k = 0; k < 6; ++k)
        ASSERT_NEAR(f[b][k], reference[b][k], 1e-11 * scale * (k < 3 ? 1.0 : testing::ball_radius))
            << "ball " << b << " component " << k << " at " << threads << " threads";
  }
}

// A run cut into several run() calls must be the run in one call, bit for bit: callers cut
// at chunks, batches and snapshots, and none of these may change a trajectory. A bed of 300
// balls flung at random in the box (contacts with each other and the walls start and end every
// step), on two threads, cut at a few places and at every step for a stretch.
struct SplitRun {
  Particles p;
  double dissipated = 0, dissipated_normal = 0, wall_dissipated = 0;
  long clamps = 0, onsets = 0;
  double onset_speed = 0;  // summed over the onsets [m/s]
};

// Onsets counted per thread, summed in thread order.
struct OnsetSink {
  struct alignas(64) Tally { long count = 0; double speed = 0; };
  std::vector<Tally> t = std::vector<Tally>(2);
  void on_impact(int thread, ContactKind, double, double, double v, std::uint32_t) {
    ++t[thread].count;
    t[thread].speed += v;
  }
};

SplitRun run_split(const std::vector<long>& calls) {
  SplitRun r{testing::random_bed(300, bed_box, 5)};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> speed(-0.5, 0.5);  // [m/s]
  for (std::size_t i = 0; i < r.p.size(); ++i) {
    r.p.set_velocity(i, Vec3(speed(rng), speed(rng), speed(rng)));
    r.p.set_angular_velocity(i, Vec3(speed(rng), speed(rng), speed(rng)) / testing::ball_radius);
  }
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, 0.3);
  PlaneWalls walls(testing::box_walls(bed_box), c, r.p.size());
  OnsetSink sink;
  EngineSettings s;
  s.time_step = 4e-6;
  s.threads = 2;
  Engine<HertzMindlin, PlaneWalls, OnsetSink> engine(s, c, r.p, walls, sink);
  for (long n : calls) engine.run(n);
  r.dissipated = engine.take_dissipation();
  r.dissipated_normal = engine.take_normal_dissipation();
  r.wall_dissipated = walls.take_dissipation();
  r.clamps = engine.tensile_clamps();
  for (const auto& t : sink.t) {
    r.onsets += t.count;
    r.onset_speed += t.speed;
  }
  return r;
}

TEST(SplitRuns, RunInPiecesIsTheRunInOneCall) {
  constexpr long steps = 3000;  // 12 ms: most balls have hit another or a wall
  const SplitRun whole = run_split({steps});
  ASSERT_GT(whole.onsets, 300) << "the balls must collide";
  std::vector<long> every_step(steps - 2000, 1);  // 1000 calls of one step, then the rest
  every_step.push_back(2000);
  for (const auto& calls : {std::vector<long>{1, 1499, 1, 1499}, std::vector<long>{700, 0, 1300, 999, 1}, every_step}) {
    ASSERT_EQ(std::accumulate(calls.begin(), calls.end(), 0L), steps);
    const SplitRun cut = run_split(calls);
    const std::string where = "cut into " + std::to_string(calls.size()) + " calls";
    for (std::size_t i = 0; i < whole.p.size(); ++i) {
      ASSERT_EQ(cut.p.id[i], whole.p.id[i]) << where << ", ball " << i;
      for (auto a : {&Particles::x, &Particles::y, &Particles::z, &Particles::vx, &Particles::vy, &Particles::vz,
                     &Particles::wx, &Particles::wy, &Particles::wz, &Particles::fx, &Particles::fy, &Particles::fz})
        ASSERT_EQ((cut.p.*a)[i], (whole.p.*a)[i]) << where << ", ball " << i;
    }
    EXPECT_EQ(cut.dissipated, whole.dissipated) << where;
    EXPECT_EQ(cut.dissipated_normal, whole.dissipated_normal) << where;
    EXPECT_EQ(cut.wall_dissipated, whole.wall_dissipated) << where;
    EXPECT_EQ(cut.clamps, whole.clamps) << where;
    EXPECT_EQ(cut.onsets, whole.onsets) << where;
    EXPECT_EQ(cut.onset_speed, whole.onset_speed) << where;
  }
}

}  // namespace
}  // namespace millopt::dem
