#include "io/summary_json.h"

#include "build_info.h"
#include "io/scene_json.h"

namespace millopt::io {

using nlohmann::json;

json provenance_json(int threads, std::uint32_t seed) {
  return {{"version", build_info::version}, {"git_describe", build_info::git_describe},
          {"compiler", build_info::compiler}, {"cxx_flags", build_info::cxx_flags},
          {"build_type", build_info::build_type}, {"threads", threads}, {"seed", seed}};
}

json stability_json(const mill::MillScene& scene, const mill::StabilityReport& r) {
  const auto contact = [](const mill::ContactTimescale& t) {
    return json{{"stiffness", t.stiffness}, {"frequency", t.frequency}, {"stability_limit", t.stability_limit},
                {"spin_limit", t.spin_limit}, {"contact_duration", t.contact_duration},
                {"peak_overlap_ratio", t.peak_overlap_ratio}};
  };
  return {{"time_step", r.time_step},
          {"time_step_auto", scene.run.time_step_auto},
          {"auto_time_step", r.auto_time_step},
          {"stability_limit", r.stability_limit},
          {"dense_bed_normal_limit", r.normal_limit},
          {"spin_limit", r.spin_limit},
          {"single_contact_stability_limit", r.single_contact_limit},
          {"dense_bed_factor", mill::dense_bed_stability_factor},
          {"contact_duration", r.contact_duration},
          {"steps_per_contact", r.steps_per_contact},
          {"rayleigh_time", r.rayleigh_time},
          {"max_impact_speed", r.max_impact_speed},
          {"ball_ball", contact(r.ball_ball)},
          {"ball_wall", contact(r.ball_wall)},
          {"warnings", r.warnings},
          {"units", {{"time", "s"}, {"stiffness", "N/m"}, {"frequency", "rad/s"}, {"speed", "m/s"}}}};
}

namespace {
json per_kind(auto value) {
  json j = json::object();
  for (int k = 0; k < dem::contact_kind_count; ++k) j[dem::contact_kind_name(static_cast<dem::ContactKind>(k))] = value(k);
  return j;
}
}  // namespace

json collision_rate_json(const mill::ImpactTotals& t, double seconds) {
  return per_kind([&](int k) { return static_cast<double>(t.collisions[k]) / seconds; });
}

json summary_json(const mill::MillScene& scene, const mill::MillResult& r) {
  const auto& t = r.totals;
  const double T = r.sampled_time;
  json spectrum = json::array();
  for (int b = 0; b < mill::SpectrumBins::count; ++b) {
    spectrum.push_back({{"energy_from", b == 0 ? 0.0 : mill::SpectrumBins::lower_edge(b)},
                        {"energy_to", b == mill::SpectrumBins::count - 1 ? -1.0 : mill::SpectrumBins::lower_edge(b + 1)},
                        {"collisions", t.spectrum_counts[b]},
                        {"energy", t.spectrum_energy[b]}});
  }
  json batches = json::array();
  for (const auto& b : r.batches)
    batches.push_back({{"duration", b.duration}, {"specific_impact_energy", b.specific_impact_energy},
                       {"specific_impact_energy_normal", b.specific_impact_energy_normal},
                       {"specific_impact_energy_full", b.specific_impact_energy_full},
                       {"specific_impact_energy_full_once", b.specific_impact_energy_full_once},
                       {"specific_dissipation_normal", b.specific_dissipation_normal},
                       {"power", b.power}, {"swing_power", b.swing_power}, {"collisions", b.collisions},
                       {"energy_balance_relative_error", b.energy.relative_error()}});
  json stability = stability_json(scene, mill::analyse_stability(scene));
  const auto& e = r.energy_balance;
  stability["measured"] = {{"max_overlap_ratio", r.max_overlap_ratio},
                           {"max_step_travel_ratio", r.max_step_travel},
                           {"energy_balance", {{"pot_work", e.pot_work},
                                               {"dissipation", e.dissipation},
                                               {"kinetic_potential_change", e.energy_change},
                                               {"residual", e.residual()},
                                               {"relative_error", e.relative_error()}}}};
  const double stepping = r.stage_times.total() > 0 ? r.stage_times.total() : 1.0;
  const mill::CollisionTimes rule = mill::collision_times(scene);
  json out = {
      {"units", {{"specific_impact_energy", "J/(kg s)"}, {"power", "W"}, {"energy", "J"}, {"time", "s"},
                 {"collision_rate", "1/s"}, {"speed", "m/s"}}},
      {"specific_impact_energy", r.specific_impact_energy.mean},
      {"specific_impact_energy_stderr", r.specific_impact_energy.stderr_},
      {"impact_speed", mill::impact_speed_name(scene.run.impact_speed)},
      {"specific_impact_energy_normal", r.specific_impact_energy_normal.mean},
      {"specific_impact_energy_normal_stderr", r.specific_impact_energy_normal.stderr_},
      {"specific_impact_energy_full", r.specific_impact_energy_full.mean},
      {"specific_impact_energy_full_stderr", r.specific_impact_energy_full.stderr_},
      {"specific_impact_energy_full_once", r.specific_impact_energy_full_once.mean},
      {"specific_impact_energy_full_once_stderr", r.specific_impact_energy_full_once.stderr_},
      {"collision_rule", {{"hold_time", rule.hold_time}, {"hold_steps", mill::collision_rule(scene).hold_steps},
                          {"min_normal_speed", rule.min_normal_speed}, {"contact_duration", rule.contact_duration},
                          {"typical_impact_speed", rule.typical_impact_speed},
                          {"collisions_counted", t.total_collisions_once()}}},
      {"specific_dissipation_normal", r.specific_dissipation_normal.mean},
      {"specific_dissipation_normal_stderr", r.specific_dissipation_normal.stderr_},
      {"impact_energy_total", r.impact_energy},
      {"collisions", per_kind([&](int k) { return t.collisions[k]; })},
      {"collisions_total", t.total_collisions()},
      {"collision_rate", collision_rate_json(t, T)},
      {"collision_rate_total", static_cast<double>(t.total_collisions()) / T},
      {"impact_energy_by_kind", per_kind([&](int k) { return t.energy(scene.run.impact_speed)[k]; })},
      {"collision_energy_spectrum", spectrum},
      {"power", r.power.mean},
      {"power_stderr", r.power.stderr_},
      {"swing_power", r.swing_power.mean},
      {"swing_power_stderr", r.swing_power.stderr_},
      {"batches", batches},
      {"balls", scene.balls.count},
      {"time_step", scene.run.time_step},
      {"steps", r.steps},
      {"settle_time", r.settle_time},
      {"settle_speed", r.settle_speed},
      {"sampled_time", T},
      {"wall_time", r.stepping_wall_time},
      {"particle_steps_per_second", r.particle_steps_per_second},
      {"stage_share", {{"integrate", r.stage_times.integrate / stepping},
                       {"neighbours", r.stage_times.neighbours / stepping},
                       {"pair_forces", r.stage_times.pair_forces / stepping},
                       {"finish_and_walls", r.stage_times.finish / stepping}}},
      {"neighbour_builds", r.neighbour_builds},
      {"contacts_per_ball", r.contacts_per_ball},
      {"max_overlap_ratio", r.max_overlap_ratio},
      {"tensile_clamps", r.tensile_clamps},
      {"warnings", r.warnings},
      {"derived", scene_derived_json(scene)},
      {"stability", stability},
      {"scene", scene_to_json(scene)},
      {"provenance", provenance_json(scene.run.threads, scene.run.seed)}};
  if (scene.run.periodic_slice > 0) {
    out["periodic_slice"] = {{"length", scene.run.periodic_slice}, {"balls_simulated", r.simulated_balls},
                             {"power_scale_to_whole_pot", r.slice_scale},
                             {"end_correction", scene.run.end_correction},
                             {"note", scene.run.end_correction
                                          ? "the pot counted as one capped slice (with the end plates) plus periodic ones: "
                                            "X = (1 - f) X_periodic + f X_capped with f = 1 / power_scale_to_whole_pot, batch by "
                                            "batch; collisions, spectrum and energy balance are both slices' together"
                                          : "E_W is per kg of the slice's powder; power scaled to the whole pot; "
                                            "collisions, spectrum and energy balance are the slice's"}};
    const auto part = [](const mill::SliceFigures& f) {
      return json{{"specific_impact_energy", f.specific_impact_energy.mean},
                  {"specific_impact_energy_stderr", f.specific_impact_energy.stderr_},
                  {"power", f.power.mean}, {"power_stderr", f.power.stderr_}};
    };
    if (r.periodic_slice) out["periodic_slice"]["periodic_part"] = part(*r.periodic_slice);
    if (r.capped_slice) out["periodic_slice"]["capped_part"] = part(*r.capped_slice);
  }
  return out;
}

json failure_json(const mill::MillScene& scene, const dem::FailureReport& f) {
  return {{"failure", {{"step", f.step}, {"time", f.time}, {"ball", f.ball}, {"quantity", f.quantity},
                       {"cause", f.cause}, {"suggestion", f.suggestion}}},
          {"stability", stability_json(scene, mill::analyse_stability(scene))},
          {"scene", scene_to_json(scene)},
          {"provenance", provenance_json(scene.run.threads, scene.run.seed)}};
}

}  // namespace millopt::io
