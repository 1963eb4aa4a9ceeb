// Engine calls may end anywhere (chunks, batches, snapshots, checkpoints): a rocking, turning fin
// pot stepped in one call and cut into pieces, at a few steps and at every step for a stretch,
// must reach the same state, collisions, impact energies and drive power bit for bit; and so
// must the run saved midway and loaded into a new engine.
#include <gtest/gtest.h>

#include <numeric>
#include <string>
#include <vector>

#include "dem/contact_law.h"
#include "dem/contact_params.h"
#include "dem/engine.h"
#include "mill/filling.h"
#include "mill/impact_ledger.h"
#include "mill/pot_walls.h"

namespace millopt::mill {
namespace {

using dem::Vec3;

struct PotRun {
  dem::Particles p;
  ImpactTotals impacts;
  PowerTally power;
};

// 150 balls of 10 mm dropped into a 12 x 6 cm pot with three fins, turning at 3 Nc and rocking
// 0.6 rad at 3 Hz: the charge falls onto the shell, the fins and the end plates. The pot's
// screen is kept for up to 0.5 mm of travel.
struct FinPot {
  using Walls = PotWalls<true, true>;
  static constexpr double r = 0.005;
  static dem::ContactParams contact() {
    dem::ElasticMaterial m;
    m.youngs_modulus = 1e7;
    return dem::make_contact_params(m, m, 0.8, 0.3);
  }
  static dem::EngineSettings settings() {
    dem::EngineSettings es;
    es.time_step = 5e-6;
    es.gravity = Vec3(0, -standard_gravity, 0);
    return es;
  }
  static dem::Particles charge(const PotGeometry& pot) {
    dem::Particles p;
    for (const auto& x : place_balls(pot, 2 * r, 150, 3)) p.add_sphere(x, r, 2500.0);
    return p;
  }
  const PotGeometry pot{0.12, 0.06, {3, 0.012, 0.006}, false};
  dem::Particles p = charge(pot);
  Walls walls{pot, PotMotion(3.0 * rpm_to_rad_per_s(critical_speed_rpm(pot.diameter)), Rocking{0.6, 3.0}, 0.0),
              contact(), p.size(), 1, 0.1 * r};
  ImpactLedger ledger{1, ImpactSpeed::full};
  dem::Engine<dem::HertzMindlin, Walls, ImpactLedger> engine{settings(), contact(), p, walls, ledger};

  PotRun result() { return {p, ledger.take(), walls.take_power()}; }
};

// Stepped in engine calls of `calls` steps each.
PotRun run_fin_pot(const std::vector<long>& calls) {
  FinPot pot;
  for (long n : calls) pot.engine.run(n);
  return pot.result();
}

TEST(SplitRuns, FinPotRunInPiecesIsTheRunInOneCall) {
  const long steps = 8000;  // 0.04 s: the charge on the shell and the fins, contacts starting and ending
  const PotRun whole = run_fin_pot({steps});
  ASSERT_GT(whole.impacts.collisions[static_cast<int>(ContactKind::ball_fin)], 0) << "the balls must hit the fins";
  ASSERT_GT(whole.impacts.collisions[static_cast<int>(ContactKind::ball_ball)], 100) << "and each other";
  std::vector<long> every_step(1000, 1);  // 1000 calls of one step, then the rest
  every_step.push_back(steps - 1000);
  for (const auto& calls : {std::vector<long>{1, 2999, 1, 0, 4999}, every_step}) {
    ASSERT_EQ(std::accumulate(calls.begin(), calls.end(), 0L), steps);
    const PotRun cut = run_fin_pot(calls);
    const std::string where = "cut into " + std::to_string(calls.size()) + " calls";
    for (std::size_t i = 0; i < whole.p.size(); ++i) {
      ASSERT_EQ(cut.p.id[i], whole.p.id[i]) << where << ", ball " << i;
      for (auto a : {&dem::Particles::x, &dem::Particles::y, &dem::Particles::z, &dem::Particles::vx,
                     &dem::Particles::vy, &dem::Particles::vz, &dem::Particles::wx, &dem::Particles::wy,
                     &dem::Particles::wz})
        ASSERT_EQ((cut.p.*a)[i], (whole.p.*a)[i]) << where << ", ball " << i;
    }
    EXPECT_EQ(cut.impacts.collisions, whole.impacts.collisions) << where;
    EXPECT_EQ(cut.impacts.energy_full, whole.impacts.energy_full) << where;
    EXPECT_EQ(cut.impacts.energy_once, whole.impacts.energy_once) << where;
    EXPECT_EQ(cut.power.tumbling, whole.power.tumbling) << where;
    EXPECT_EQ(cut.power.swing, whole.power.swing) << where;
    EXPECT_EQ(cut.power.dissipated, whole.power.dissipated) << where;
  }
}

// A run saved after `first` steps and loaded into a new pot, engine and ledger goes on as the
// run in one call: the state holds what the next step needs (the held half-step velocities too).
TEST(SplitRuns, FinPotSavedAndLoadedMidwayIsTheRunInOneCall) {
  const PotRun whole = run_fin_pot({4000});
  for (const long first : {1L, 2345L}) {
    FinPot before;
    before.engine.run(first);
    dem::StateWriter w;
    before.engine.save(w);
    before.walls.save(w);
    before.ledger.save(w);
    FinPot after;
    dem::StateReader r(w.bytes());
    after.engine.load(r);
    after.walls.load(r);
    after.ledger.load(r);
    ASSERT_TRUE(r.at_end());
    after.engine.run(4000 - first);
    const PotRun cut = after.result();
    for (std::size_t i = 0; i < whole.p.size(); ++i)
      for (auto a : {&dem::Particles::x, &dem::Particles::vx, &dem::Particles::wz})
        ASSERT_EQ((cut.p.*a)[i], (whole.p.*a)[i]) << "saved after " << first << " steps, ball " << i;
    EXPECT_EQ(cut.power.tumbling, whole.power.tumbling) << "saved after " << first << " steps";
  }
}

}  // namespace
}  // namespace millopt::mill
