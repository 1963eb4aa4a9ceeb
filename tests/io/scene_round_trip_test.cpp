// A scene survives a write and a read: through a scene file (scene_to_json, then read_scene) as
// the same scene for a run, and through the wire codec (to an MPI rank) bit for bit. On every
// shipped scene, the experiments' scenes of the shipped calibration inputs, and the scenes the
// shipped studies run at their start point at each fidelity (periodic slices, targets picked
// from convergence tables, rocking pots). Field by field (tests/io/scene_compare.h), not through
// either codec's own output, so a field one of them drops or mangles shows. The fuzz target
// (tests/fuzz/loader_fuzz.cpp) checks the same on the scenes it makes up.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/calibration_json.h"
#include "io/scene_json.h"
#include "io/scene_wire.h"
#include "io/study_json.h"
#include "mill/stability.h"
#include "scene_compare.h"
#include "study/study.h"
#include "study/sweep.h"

namespace millopt {
namespace {

namespace fs = std::filesystem;

std::vector<std::pair<std::string, mill::MillScene>> shipped_scene_documents() {
  std::vector<std::pair<std::string, mill::MillScene>> out;
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(MILLOPT_STUDIES_DIR))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string name = fs::relative(f, MILLOPT_STUDIES_DIR).string();
    const io::JsonNode root = io::JsonNode::load_file(f.string());
    if (root.has("calibration")) {  // a study: the scenes it runs
      const study::Study st = io::read_study(root);
      if (st.sweep) {
        mill::MillScene s = study::scene_of_point(st.space, st.fixed, *st.sweep, st.sweep->points().front()).scene;
        mill::resolve_auto_time_step(s);
        out.emplace_back(name + " at its first point", s);
        continue;
      }
      const study::Design d = st.space.design_of(st.space.start(), st.space.ball_diameter_choices().front());
      std::vector<const study::Fidelity*> levels{&st.explore};
      if (st.confirm) levels.push_back(&*st.confirm);
      for (const auto* level : levels) {
        mill::MillScene s = study::scene_at(st, d, *level);
        mill::resolve_auto_time_step(s);
        out.emplace_back(name + " at its start point, " + level->name, s);
      }
    } else if (root.has("experiments") && !root.has("coefficients")) {  // a calibration input (not a fit)
      for (const auto& e : io::read_calibration_input(root).experiments) out.emplace_back(name + ": " + e.name, e.scene);
    } else if (root.has("mill")) {  // a scene file
      out.emplace_back(name, io::read_scene(root));
    }
  }
  return out;
}

TEST(SceneRoundTrip, ShippedScenesReadBackFromTheirFileUnchanged) {
  const auto scenes = shipped_scene_documents();
  ASSERT_GE(scenes.size(), 30u);
  int rocking = 0, slices = 0, fins = 0;
  for (const auto& [name, s] : scenes) {
    const std::string text = io::scene_to_json(s).dump(2);
    mill::MillScene back;
    ASSERT_NO_THROW(back = io::read_scene(io::JsonNode::parse(text, "resolved " + name))) << name << ":\n" << text;
    EXPECT_EQ(test::scene_differences(s, back, test::RoundTrip::file), "") << name;
    // And the file once more: the text it writes is a fixed point.
    EXPECT_EQ(io::scene_to_json(back).dump(2), text) << name;
    rocking += s.rocking.has_value();
    slices += s.run.periodic_slice > 0;
    fins += s.pot.fins.present();
  }
  EXPECT_GT(rocking, 5);
  EXPECT_GT(slices, 0);
  EXPECT_GT(fins, 5);
}

// The shipped scenes leave many keys at their defaults, where a key the file forgot would read
// back as that default unseen (bed_porosity dropped from scene_to_json passed the test above).
// Here every field the file carries is moved off its default, on a rocking fin pot and on a
// periodic slice with the end correction.
TEST(SceneRoundTrip, FieldsAwayFromTheirDefaultsReadBack) {
  mill::MillScene s = io::load_scene_file(std::string(MILLOPT_STUDIES_DIR) + "/paper-60L-rocking-0.8Nc.json");
  ASSERT_TRUE(s.rocking && s.pot.fins.present());
  s.pot.fins.height *= 1.3;
  s.pot.fins.width = 0.007;
  s.pot.fins.profile = mill::FinProfile::trapezoid;
  s.pot.fins.top_width = 0.003;
  s.rocking->frequency = 0.25;
  s.rocking->amplitude = 0.4;
  s.balls.density = 7800;
  s.balls.material = {2.1e11, 0.29};
  s.balls.friction = 0.55;
  s.balls.bed_porosity = 0.37;
  s.wall.material = {1.9e11, 0.27};
  s.wall.friction = 0.35;
  s.powder_mass *= 1.3;
  s.law = dem::ContactLaw::hertz_mindlin;
  s.damping_ratio = 0.45;
  s.run.time_step = 2.5e-6;
  s.run.settle_time = 0.3;
  s.run.warmup_revolutions = 1.5;
  s.run.sample_revolutions = 5;
  s.run.batches_per_revolution = 4;
  s.run.seed = 77;
  s.run.threads = 3;
  s.run.impact_speed = mill::ImpactSpeed::full_once;
  s.run.collision_hold_time = 3e-5;
  s.run.collision_min_normal_speed = 2e-4;
  s.run.law_precision = dem::LawPrecision::single_precision;
  s.run.neighbour_skin = 0.3 * 0.5 * s.balls.diameter;
  s.snapshot_times = {0.5, 1.25};
  mill::MillScene slice = s;
  slice.rocking.reset();
  slice.run.periodic_slice = 10 * s.balls.diameter;
  slice.run.end_correction = true;
  slice.pot.fins.profile = mill::FinProfile::rounded;
  slice.pot.fins.top_width = 0.0;
  for (const auto& [name, x] : {std::pair{"rocking fin pot", s}, std::pair{"periodic slice", slice}}) {
    const std::string text = io::scene_to_json(x).dump(2);
    mill::MillScene back;
    ASSERT_NO_THROW(back = io::read_scene(io::JsonNode::parse(text, name))) << text;
    EXPECT_EQ(test::scene_differences(x, back, test::RoundTrip::file), "") << name << ":\n" << text;
  }
}

TEST(SceneRoundTrip, ShippedScenesCrossTheWireBitForBit) {
  for (auto [name, s] : shipped_scene_documents()) {
    s.run.batch_revolutions = 0.3;  // not a scene key, but a task carries it
    s.pot.periodic = s.run.periodic_slice > 0;
    const mill::MillScene back = io::scene_from_wire(nlohmann::json::parse(io::scene_wire_json(s).dump()));
    EXPECT_EQ(test::scene_differences(s, back, test::RoundTrip::exact), "") << name;
  }
}

TEST(SceneRoundTrip, TheComparisonSeesEveryFieldItNames) {
  // The oracle itself: a change in any one field is a difference, in both modes where the file
  // carries it.
  const mill::MillScene base = io::load_scene_file(std::string(MILLOPT_STUDIES_DIR) + "/paper-60L-rocking-0.8Nc.json");
  ASSERT_TRUE(base.rocking);
  const std::vector<std::pair<const char*, void (*)(mill::MillScene&)>> changes = {
      {"mill.diameter", [](mill::MillScene& s) { s.pot.diameter *= 1.01; }},
      {"mill.fins.height", [](mill::MillScene& s) { s.pot.fins.height += 1e-3; }},
      {"mill.fins.profile", [](mill::MillScene& s) { s.pot.fins.profile = mill::FinProfile::plate; }},
      {"mill.fins.top_width", [](mill::MillScene& s) { s.pot.fins.top_width += 1e-3; }},
      {"mill.speed.rpm", [](mill::MillScene& s) { s.speed_rpm += 1e-9; }},
      {"mill.rocking.amplitude", [](mill::MillScene& s) { s.rocking->amplitude *= 1 + 1e-14; }},
      {"balls.count", [](mill::MillScene& s) { ++s.balls.count; }},
      {"wall.friction", [](mill::MillScene& s) { s.wall.friction += 0.1; }},
      {"contact.damping_ratio", [](mill::MillScene& s) { s.damping_ratio += 0.1; }},
      {"run.time_step", [](mill::MillScene& s) { s.run.time_step *= 0.5; }},
      {"run.seed", [](mill::MillScene& s) { ++s.run.seed; }},
      {"run.batches_per_revolution", [](mill::MillScene& s) { s.run.batches_per_revolution = 2; }},
      {"run.impact_speed", [](mill::MillScene& s) { s.run.impact_speed = mill::ImpactSpeed::full; }},
      {"run.collision_hold_time", [](mill::MillScene& s) { s.run.collision_hold_time = 2e-5; }},
      {"run.collision_min_normal_speed", [](mill::MillScene& s) { s.run.collision_min_normal_speed = 1e-3; }},
      {"output.snapshot_times", [](mill::MillScene& s) { s.snapshot_times.push_back(0.5); }},
  };
  for (const auto& [field, change] : changes) {
    mill::MillScene s = base;
    change(s);
    for (auto how : {test::RoundTrip::file, test::RoundTrip::exact})
      EXPECT_NE(test::scene_differences(base, s, how).find(field), std::string::npos) << field;
  }
}

}  // namespace
}  // namespace millopt
