// The candidate pairs (engine.h) leave out only pairs that cannot touch before their next refresh:
// a run that refreshes them every step (a contact skin of 1 nm, i.e. a pass over the whole list)
// and runs that refresh them rarely must give bit-identical states, through a bed falling in,
// bouncing and settling (contacts starting and ending every step), also with a periodic axis
// and over several threads.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "scenes.h"

namespace millopt::dem {
namespace {

constexpr double box = 0.13;  // [m]

struct RunResult {
  Particles p;
  long steps, refreshes, builds;
  std::size_t candidates, list_pairs, contacts;
};

RunResult fall(double contact_skin, int threads, bool periodic) {
  RunResult r{testing::random_bed(500, box, 7), 25000, 0, 0, 0, 0, 0};
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, 0.3);
  std::vector<PlaneWall> sides = testing::box_walls(box);
  if (periodic) sides.resize(4);  // the z walls go: z wraps instead
  PlaneWalls walls(sides, c, r.p.size());
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = 4e-6;
  s.threads = threads;
  s.contact_skin = contact_skin;
  if (periodic) s.periodic_z = box;
  Engine<LinearVoigt, PlaneWalls, NullImpactSink> engine(s, c, r.p, walls, sink);
  for (int call = 0; call < 5; ++call) engine.run(r.steps / 5);  // 0.1 s: the lower layers landed, the upper ones falling
  r.refreshes = engine.candidate_refreshes();
  r.builds = engine.neighbours().builds();
  r.candidates = engine.candidate_pairs();
  r.list_pairs = engine.neighbours().pair_count();
  r.contacts = engine.touching_pairs();
  return r;
}

bool same_state(const Particles& a, const Particles& b) {
  auto same = [](const std::vector<double>& u, const std::vector<double>& v) {
    return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(double)) == 0;
  };
  return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z) && same(a.vx, b.vx) && same(a.vy, b.vy) &&
         same(a.vz, b.vz) && same(a.wx, b.wx) && same(a.wy, b.wy) && same(a.wz, b.wz);
}

void expect_rare_refreshes_change_nothing(int threads, bool periodic) {
  const RunResult every_step = fall(1e-9, threads, periodic);
  ASSERT_GE(every_step.refreshes, every_step.steps) << "a 1 nm contact skin must refresh every step";
  ASSERT_GT(every_step.contacts, 100u) << "the lower balls must have landed";
  for (double contact_skin : {0.0 /* the default */, 1e-3 /* most of the skin */}) {
    const RunResult rare = fall(contact_skin, threads, periodic);
    EXPECT_LT(rare.refreshes, every_step.steps / 4) << "contact skin " << contact_skin;
    EXPECT_GE(rare.refreshes, rare.builds);  // a rebuild refreshes
    EXPECT_LT(rare.candidates, rare.list_pairs);
    EXPECT_TRUE(same_state(rare.p, every_step.p)) << "contact skin " << contact_skin << " m changed the run";
  }
}

TEST(CandidatePairs, RareRefreshesGiveTheSameRun) { expect_rare_refreshes_change_nothing(1, false); }
TEST(CandidatePairs, RareRefreshesGiveTheSameRunPeriodicOnTwoThreads) { expect_rare_refreshes_change_nothing(2, true); }

}  // namespace
}  // namespace millopt::dem
