#include "io/scene_wire.h"

namespace millopt::io {

using nlohmann::json;

namespace {
json material(const dem::ElasticMaterial& m) { return {m.youngs_modulus, m.poisson_ratio}; }
dem::ElasticMaterial material_of(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }
}  // namespace

json scene_wire_json(const mill::MillScene& s) {
  const auto& r = s.run;
  json j = {{"pot", {s.pot.diameter, s.pot.length, s.pot.fins.count, s.pot.fins.height, s.pot.fins.width, s.pot.periodic,
                     static_cast<int>(s.pot.fins.profile), s.pot.fins.top_width}},
            {"speed_rpm", s.speed_rpm},
            {"balls", {s.balls.diameter, s.balls.count, s.balls.density, material(s.balls.material), s.balls.friction,
                       s.balls.bed_porosity}},
            {"wall", {material(s.wall.material), s.wall.friction}},
            {"powder_mass", s.powder_mass}, {"law", static_cast<int>(s.law)}, {"damping_ratio", s.damping_ratio},
            {"run", {r.time_step, r.time_step_auto, r.time_step_factor, r.settle_time, r.warmup_revolutions,
                     r.sample_revolutions, r.seed, r.threads, static_cast<int>(r.impact_speed), static_cast<int>(r.law_precision),
                     r.neighbour_skin, r.periodic_slice, r.end_correction, r.batch_revolutions, r.predicted_relative_error,
                     r.periodic_slice_diameters, r.collision_hold_time, r.collision_min_normal_speed, r.batches_per_revolution}},
            {"snapshot_times", s.snapshot_times}};
  if (s.rocking) j["rocking"] = {s.rocking->amplitude, s.rocking->frequency};
  return j;
}

mill::MillScene scene_from_wire(const json& j) {
  mill::MillScene s;
  const json& p = j.at("pot");
  s.pot.diameter = p.at(0);
  s.pot.length = p.at(1);
  s.pot.fins.count = p.at(2);
  s.pot.fins.height = p.at(3);
  s.pot.fins.width = p.at(4);
  s.pot.periodic = p.at(5);
  s.pot.fins.profile = static_cast<mill::FinProfile>(p.at(6).get<int>());
  s.pot.fins.top_width = p.at(7);
  s.speed_rpm = j.at("speed_rpm");
  const json& b = j.at("balls");
  s.balls.diameter = b.at(0);
  s.balls.count = b.at(1);
  s.balls.density = b.at(2);
  s.balls.material = material_of(b.at(3));
  s.balls.friction = b.at(4);
  s.balls.bed_porosity = b.at(5);
  s.wall.material = material_of(j.at("wall").at(0));
  s.wall.friction = j.at("wall").at(1);
  s.powder_mass = j.at("powder_mass");
  s.law = static_cast<dem::ContactLaw>(j.at("law").get<int>());
  s.damping_ratio = j.at("damping_ratio");
  const json& r = j.at("run");
  auto& run = s.run;
  run.time_step = r.at(0);
  run.time_step_auto = r.at(1);
  run.time_step_factor = r.at(2);
  run.settle_time = r.at(3);
  run.warmup_revolutions = r.at(4);
  run.sample_revolutions = r.at(5);
  run.seed = r.at(6);
  run.threads = r.at(7);
  run.impact_speed = static_cast<mill::ImpactSpeed>(r.at(8).get<int>());
  run.law_precision = static_cast<dem::LawPrecision>(r.at(9).get<int>());
  run.neighbour_skin = r.at(10);
  run.periodic_slice = r.at(11);
  run.end_correction = r.at(12);
  run.batch_revolutions = r.at(13);
  run.predicted_relative_error = r.at(14);
  run.periodic_slice_diameters = r.at(15);
  run.collision_hold_time = r.at(16);
  run.collision_min_normal_speed = r.at(17);
  run.batches_per_revolution = r.at(18);
  s.snapshot_times = j.at("snapshot_times").get<std::vector<double>>();
  if (j.contains("rocking")) s.rocking = mill::Rocking{j["rocking"].at(0).get<double>(), j["rocking"].at(1).get<double>()};
  return s;
}

}  // namespace millopt::io
