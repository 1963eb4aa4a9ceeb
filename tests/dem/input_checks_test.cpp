// Bad input is refused at the DEM level; a numerical blow-up stops the run naming step and ball.
#include <gtest/gtest.h>

#include "scenes.h"

namespace millopt::dem {
namespace {

TEST(InputChecks, RefusesNonPhysicalParticlesAndSteps) {
  Particles p;
  EXPECT_THROW(p.add_sphere(Vec3::Zero(), -0.01, 3000), std::invalid_argument);
  EXPECT_THROW(p.add_sphere(Vec3::Zero(), 0.01, 0.0), std::invalid_argument);
  EXPECT_THROW(p.add_sphere(Vec3(NAN, 0, 0), 0.01, 3000), std::invalid_argument);
  p.add_sphere(Vec3::Zero(), 0.01, 3000);
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, 1.0);
  PlaneWalls none({}, c, 1);
  NullImpactSink sink;
  for (double dt : {0.0, -1e-5, static_cast<double>(NAN)}) {
    EngineSettings s;
    s.time_step = dt;
    EXPECT_THROW((Engine<LinearVoigt, PlaneWalls, NullImpactSink>(s, c, p, none, sink)), std::invalid_argument);
  }
  for (double contact_skin : {-1e-4, static_cast<double>(INFINITY), static_cast<double>(NAN)}) {
    EngineSettings s;
    s.contact_skin = contact_skin;
    EXPECT_THROW((Engine<LinearVoigt, PlaneWalls, NullImpactSink>(s, c, p, none, sink)), std::invalid_argument);
  }
  Particles empty;
  EXPECT_THROW((Engine<LinearVoigt, PlaneWalls, NullImpactSink>({}, c, empty, none, sink)), std::invalid_argument);
}

TEST(InputChecks, NonFiniteStateStopsTheRunNamingTheBall) {
  Particles p = testing::random_bed(20, 0.1, 1);
  p.vx[7] = NAN;
  const std::uint32_t bad_id = p.id[7];
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, 1.0);
  PlaneWalls walls(testing::box_walls(0.1), c, p.size());
  NullImpactSink sink;
  Engine<LinearVoigt, PlaneWalls, NullImpactSink> engine({}, c, p, walls, sink);
  try {
    engine.run(10);
    FAIL() << "expected a numerical failure";
  } catch (const NumericalFailure& f) {
    EXPECT_EQ(f.report().ball, bad_id);
    EXPECT_EQ(f.report().step, 1);
    EXPECT_NE(std::string(f.what()).find("non-finite"), std::string::npos);
  }
}

TEST(InputChecks, TimeStepFarTooLargeIsCaughtAsAnEscape) {
  // 1 ms steps on a 45 us contact: the ball tunnels through the floor.
  Particles p;
  p.add_sphere(Vec3(0, 0.05, 0), testing::ball_radius, testing::table1_density);
  p.set_velocity(0, Vec3(0, -20, 0));
  const ContactParams c = make_contact_params(testing::table1_material(), testing::table1_material(), 0.8, 1.0);
  PlaneWalls floor({{Vec3(0, 1, 0), 0.0, Vec3::Zero()}}, c, 1);
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = 1e-3;
  Engine<LinearVoigt, PlaneWalls, NullImpactSink> engine(s, c, p, floor, sink);
  EXPECT_THROW(engine.run(100), NumericalFailure);
}

}  // namespace
}  // namespace millopt::dem
