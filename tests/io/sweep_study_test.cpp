// Sweep points: their order, what each point changes in the scene, and the paper's Table 5
// ball counts from one ball filling J (equal ball mass across ball sizes).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "io/study_json.h"
#include "study/study.h"
#include "study/sweep.h"

namespace millopt::study {
namespace {

TEST(Sweep, LastAxisOutermostSoAPartialSweepHoldsWholeCurves) {
  Sweep s;
  s.axes = {{SweepVariable::fin_height, {0.0, 0.005, 0.01}}, {SweepVariable::speed_fraction, {0.6, 0.8}}};
  const auto p = s.points();
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p[0], (std::vector<double>{0.0, 0.6}));
  EXPECT_EQ(p[2], (std::vector<double>{0.01, 0.6}));
  EXPECT_EQ(p[3], (std::vector<double>{0.0, 0.8}));
  // A full factorial of four axes, the first turning fastest.
  Sweep grid;
  grid.axes = {{SweepVariable::ball_diameter, {0.008, 0.01}}, {SweepVariable::fin_height, {0.0, 0.003, 0.006}},
               {SweepVariable::fill, {0.2, 0.3}}, {SweepVariable::speed_fraction, {0.6, 0.8}}};
  const auto g = grid.points();
  ASSERT_EQ(g.size(), 24u);
  EXPECT_EQ(g[1], (std::vector<double>{0.01, 0.0, 0.2, 0.6}));
  EXPECT_EQ(g[2], (std::vector<double>{0.008, 0.003, 0.2, 0.6}));
  EXPECT_EQ(g[6], (std::vector<double>{0.008, 0.0, 0.3, 0.6}));
  EXPECT_EQ(g[12], (std::vector<double>{0.008, 0.0, 0.2, 0.8}));
  EXPECT_EQ(g[23], (std::vector<double>{0.01, 0.006, 0.3, 0.8}));
  std::set<std::vector<double>> distinct(g.begin(), g.end());
  EXPECT_EQ(distinct.size(), 24u);
}

TEST(Sweep, FrictionSetsBallAndWallAndMotionDropsTheRocking) {
  const Study st = io::load_study_file(std::string(MILLOPT_STUDIES_DIR) + "/sweeps/paper-60L-speed-motion.json");
  ASSERT_TRUE(st.sweep);
  const auto tumbling = scene_of_point(st.space, st.fixed, *st.sweep, {0.8, 0.0});
  const auto rocking = scene_of_point(st.space, st.fixed, *st.sweep, {0.8, 1.0});
  EXPECT_FALSE(tumbling.scene.rocking);
  ASSERT_TRUE(rocking.scene.rocking);
  EXPECT_NEAR(rocking.scene.speed_rpm, 0.8 * rocking.scene.critical_speed(), 1e-12);
  Sweep friction;
  friction.axes = {{SweepVariable::friction, {0.15, 0.8}}};
  const auto f = scene_of_point(st.space, st.fixed, friction, {0.15});
  EXPECT_EQ(f.scene.balls.friction, 0.15);
  EXPECT_EQ(f.scene.wall.friction, 0.15);
}

TEST(Sweep, BallSizeSweepReproducesTable5Counts) {
  const Study st = io::load_study_file(std::string(MILLOPT_STUDIES_DIR) + "/sweeps/paper-60L-ball-size.json");
  ASSERT_TRUE(st.sweep);
  const int table5[] = {26560, 7870, 3320, 984};  // 10, 15, 20, 30 mm
  const auto points = st.sweep->points();
  ASSERT_EQ(points.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto p = scene_of_point(st.space, st.fixed, *st.sweep, points[k]);
    EXPECT_NEAR(p.scene.balls.count, table5[k], 0.002 * table5[k]) << points[k][0];
    EXPECT_NEAR(p.scene.pot.diameter, 0.344, 1e-9);
    EXPECT_NEAR(p.scene.pot.length, 0.69, 1e-9);
    EXPECT_EQ(p.scene.powder_mass, 10.2);
  }
}

// A slice picked by target error is in the convergence table's ball diameters: a sweep point
// gets the slice an optimisation's exploration gives the same design, for every ball size.
TEST(Sweep, ASliceByTargetErrorScalesWithEachPointsBalls) {
  const Study sweep = io::load_study_file(std::string(MILLOPT_STUDIES_DIR) + "/benchmarks/60L-slice-throughput.json");
  const Study optimise = io::load_study_file(std::string(MILLOPT_STUDIES_DIR) + "/paper-60L-tumbling-optimize.json");
  ASSERT_TRUE(sweep.sweep);
  std::set<double> slices;
  for (const auto& point : sweep.sweep->points()) {
    const auto p = scene_of_point(sweep.space, sweep.fixed, *sweep.sweep, point);
    const double explored = scene_at(optimise, p.design, optimise.explore).run.periodic_slice;
    ASSERT_GT(explored, 0) << p.design.ball_diameter;
    EXPECT_NEAR(p.scene.run.periodic_slice, explored, 1e-12) << p.design.ball_diameter;
    EXPECT_GE(p.scene.run.periodic_slice, 7 * p.design.ball_diameter);
    slices.insert(p.scene.run.periodic_slice);
  }
  EXPECT_EQ(slices.size(), 2u);  // 20 and 30 mm balls
}

TEST(Sweep, EveryShippedSweepStudyLoads) {
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(MILLOPT_STUDIES_DIR) + "/sweeps")) {
    const Study st = io::load_study_file(e.path().string());
    ASSERT_TRUE(st.sweep) << e.path();
    EXPECT_GE(st.sweep->points().size(), 4u) << e.path();
    ++count;
  }
  EXPECT_EQ(count, 5);
}

}  // namespace
}  // namespace millopt::study
