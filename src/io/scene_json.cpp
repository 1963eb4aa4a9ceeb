#include "io/scene_json.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "dem/contact_params.h"
#include "io/convergence_json.h"
#include "io/plausibility.h"
#include "mill/convergence.h"
#include "mill/mill_run.h"
#include "mill/pot_slice.h"
#include "mill/filling.h"
#include "mill/stability.h"

namespace millopt::io {

using mill::MillScene;

namespace {
bool positive(double v) { return v > 0.0; }
}  // namespace

dem::ElasticMaterial read_material(const JsonNode& n, const dem::ElasticMaterial& fallback) {
  dem::ElasticMaterial m;
  m.youngs_modulus = number_or(n, "youngs_modulus", fallback.youngs_modulus, "a Young's modulus in Pa, > 0 and <= 1e13",
                               [](double v) { return v > 0.0 && v <= 1e13; });
  m.poisson_ratio = number_or(n, "poisson_ratio", fallback.poisson_ratio, "a Poisson's ratio in (-1, 0.5)",
                              [](double v) { return v > -1.0 && v < 0.5; });
  return m;
}

mill::Rocking read_rocking(const JsonNode& r) {
  r.expect_object({"swings_per_minute", "amplitude_deg"});
  mill::Rocking rock;
  rock.frequency = r.at("swings_per_minute").number("a swing frequency in swings per minute, > 0 and <= 600",
                                                    [](double v) { return v > 0 && v <= 600; }) / 60.0;
  // The paper gives no amplitude: it must be stated.
  rock.amplitude = r.at("amplitude_deg").number("a swing amplitude in degrees, >= 0 and < 90",
                                                [](double v) { return v >= 0 && v < 90; }) * std::numbers::pi / 180.0;
  return rock;
}

double read_friction(const JsonNode& n, double fallback) {
  return number_or(n, "friction", fallback, "a friction coefficient >= 0 and <= 10",
                   [](double v) { return v >= 0.0 && v <= 10.0; });
}

void read_fin_profile(const JsonNode& f, mill::Fins& fins) {
  fins.profile = mill::FinProfile::box;
  if (const auto p = f.find("profile")) {
    const std::string name = p->string({"box", "plate", "trapezoid", "rounded"});
    for (const auto k : {mill::FinProfile::plate, mill::FinProfile::trapezoid, mill::FinProfile::rounded})
      if (name == mill::fin_profile_name(k)) fins.profile = k;
  }
  fins.top_width = 0.0;
  if (fins.profile == mill::FinProfile::trapezoid) {
    const double w = fins.width;
    fins.top_width = f.at("top_width").number("a fin top width in m, >= 0 and at most the width (" + std::to_string(w) + " m)",
                                              [w](double v) { return v >= 0 && v <= w; });
  } else if (const auto t = f.find("top_width")) {
    t->fail(std::string("no \"top_width\" with the \"") + mill::fin_profile_name(fins.profile) +
            "\" profile (only a \"trapezoid\" has one)");
  }
}

namespace {

void read_mill(const JsonNode& m, MillScene& s) {
  m.expect_object({"diameter", "length", "fins", "speed", "rocking"});
  s.pot.diameter = m.at("diameter").number("an inner diameter in m, > 0 and <= 20", [](double v) { return v > 0 && v <= 20; },
                                           pot_length_slip);
  s.pot.length = m.at("length").number("an inner length in m, > 0 and <= 50", [](double v) { return v > 0 && v <= 50; },
                                       pot_length_slip);
  check_pot_size(m, s.pot.diameter, s.pot.length);
  if (const auto f = m.find("fins")) {
    f->expect_object({"count", "height", "width", "profile", "top_width"});
    s.pot.fins.count = static_cast<int>(f->at("count").integer("a fin count from 0 to 64", [](long v) { return v >= 0 && v <= 64; }));
    const double R = s.pot.radius();
    s.pot.fins.height = f->at("height").number("a fin height in m, >= 0 and below the pot radius",
                                               [R](double v) { return v >= 0 && v < R; });
    if (s.pot.fins.present()) {
      const double slot = 2 * std::numbers::pi * (R - s.pot.fins.height) / s.pot.fins.count;
      s.pot.fins.width = f->at("width").number("a fin width in m, > 0 and narrower than the spacing between fins",
                                               [slot](double v) { return v > 0 && v < slot; });
    } else {
      s.pot.fins.width = number_or(*f, "width", 0.0, "a fin width in m, >= 0", [](double v) { return v >= 0; });
    }
    read_fin_profile(*f, s.pot.fins);
  }
  const JsonNode speed = m.at("speed");
  speed.expect_object({"fraction_of_critical", "rpm"});
  if (*speed.one_of({"fraction_of_critical", "rpm"}, true) == "rpm") {
    s.speed_rpm = speed.at("rpm").number("a speed in rpm, > 0 and <= 10000", [](double v) { return v > 0 && v <= 1e4; });
  } else {
    const double f = speed.at("fraction_of_critical").number("a fraction of the critical speed N/Nc, > 0 and <= 10",
                                                            [](double v) { return v > 0 && v <= 10; }, speed_fraction_slip);
    s.speed_rpm = f * mill::critical_speed_rpm(s.pot.diameter);
  }
  if (const auto r = m.find("rocking")) s.rocking = read_rocking(*r);
}

void read_balls(const JsonNode& b, MillScene& s) {
  b.expect_object({"diameter", "count", "fill", "bed_porosity", "density", "youngs_modulus", "poisson_ratio", "friction"});
  const double smallest = std::min(s.pot.diameter, s.pot.length);
  s.balls.diameter = b.at("diameter").number("a ball diameter in m, > 0 and smaller than the pot's diameter and length",
                                             [smallest](double v) { return v > 0 && v < smallest; });
  if (s.pot.fins.present()) {
    // The balls must pass between the fins at their tips.
    const double gap = 2 * std::numbers::pi * (s.pot.radius() - s.pot.fins.height) / s.pot.fins.count - s.pot.fins.width;
    if (s.balls.diameter >= gap)
      b.at("diameter").fail("a ball diameter smaller than the gap between fins (" + std::to_string(gap) + " m)");
    if (s.balls.diameter >= 2 * (s.pot.radius() - s.pot.fins.height))
      b.at("diameter").fail("a ball diameter smaller than the free diameter inside the fins");
  }
  const double porosity = number_or(b, "bed_porosity", s.balls.bed_porosity, "a bed porosity from 0.2 to 0.7",
                                    [](double v) { return v >= 0.2 && v <= 0.7; });
  s.balls.bed_porosity = porosity;
  if (*b.one_of({"count", "fill"}, true) == "count") {
    s.balls.count = static_cast<int>(b.at("count").integer("a ball count from 1 to 10000000", [](long v) { return v >= 1 && v <= 10000000; }));
  } else {
    const double fill = b.at("fill").number("a ball filling fraction J, > 0 and <= 0.9", [](double v) { return v > 0 && v <= 0.9; });
    s.balls.count = mill::ball_count_for_fill(s.pot, s.balls.diameter, fill, porosity);
    if (s.balls.count < 1) b.at("fill").fail("a filling that holds at least one ball");
  }
  // The charge must fit the pot at the starting lattice (checked now so nothing is written).
  if (long sites = 0; !mill::charge_fits(s.pot, s.balls.diameter, s.balls.count, sites))
    b.at(b.has("count") ? "count" : "fill")
        .fail("a charge that fits the pot: " + mill::charge_does_not_fit(s.balls.diameter, s.balls.count, sites));
  s.balls.density = number_or(b, "density", s.balls.density, "a density in kg/m^3, > 0 and <= 30000",
                              [](double v) { return v > 0 && v <= 3e4; });
  s.balls.material = read_material(b, s.balls.material);
  s.balls.friction = read_friction(b, s.balls.friction);
}

}  // namespace

void read_contact(const JsonNode& c, MillScene& s) {
  c.expect_object({"model", "damping"});
  s.law = c.at("model").string({"voigt", "hertz-mindlin"}) == "voigt" ? dem::ContactLaw::linear_voigt
                                                                      : dem::ContactLaw::hertz_mindlin;
  s.damping_ratio = 1.0;
  if (const auto d = c.find("damping")) {
    if (d->is_string()) {
      d->string({"critical"});
    } else if (d->is_object()) {
      d->expect_object({"restitution", "damping_ratio"});
      if (*d->one_of({"restitution", "damping_ratio"}, true) == "restitution") {
        const double e = d->at("restitution").number("a coefficient of restitution in (0, 1]", [](double v) { return v > 0 && v <= 1; });
        s.damping_ratio = dem::damping_ratio_for_restitution(s.law, e);
      } else {
        s.damping_ratio = d->at("damping_ratio").number("a damping ratio zeta from 0 to 10", [](double v) { return v >= 0 && v <= 10; });
      }
    } else {
      d->fail("\"critical\" or {\"restitution\": e} or {\"damping_ratio\": zeta}");
    }
  }
}

namespace {

// run.target_relative_error with run.convergence: the cheapest fidelity of a convergence table
// (millopt convergence) whose measured error meets the target sets the step factor, the warm-up
// and the sampled revolutions.
void read_target_error(const JsonNode& r, mill::RunSettings& run) {
  const JsonNode target = r.at("target_relative_error");
  const double wanted = target.number("a relative error from 0.001 to 0.5", [](double v) { return v >= 0.001 && v <= 0.5; });
  for (const char* key : {"time_step", "warmup_revolutions", "sample_revolutions", "law_precision"})
    if (const auto k = r.find(key)) k->fail(std::string("no ") + key + ": run.target_relative_error picks it");
  const JsonNode where = r.at("convergence");
  const std::filesystem::path file = resolve_input_path(where, "a convergence.json written by millopt convergence");
  const JsonNode table = JsonNode::load_file(file.string());
  if (!table.at("complete").boolean()) where.fail("a complete convergence table (" + file.string() + " is partial)");
  const std::vector<mill::Rung> rungs = read_rungs(table.at("rungs"));
  const auto f = mill::cheapest_meeting(rungs, wanted);
  if (!f) {
    const auto loosest = mill::cheapest_meeting(rungs, 1e9);
    target.fail("a target that a rung of " + file.string() + " meets" +
                (loosest ? "" : " (it has no rung with two or more samples)"));
  }
  run.time_step_auto = true;
  run.time_step_factor = f->time_step_factor;
  run.warmup_revolutions = f->warmup_revolutions;
  run.sample_revolutions = f->sample_revolutions;
  run.periodic_slice = f->periodic_slice;
  run.law_precision = f->law_precision;
  run.predicted_relative_error = f->relative_error;
  // The table's slices are 8 or 16 diameters of its scene's balls: studies, whose designs change
  // the ball size, take the slice in those diameters.
  const double table_ball = table.at("scene").at("balls").at("diameter").number("a ball diameter", [](double v) { return v > 0; });
  run.periodic_slice_diameters = f->periodic_slice > 0 ? f->periodic_slice / table_ball : 0.0;
}

}  // namespace

dem::LawPrecision read_law_precision(const JsonNode& n) {
  return n.string({"double", "single"}) == "single" ? dem::LawPrecision::single_precision : dem::LawPrecision::double_precision;
}

void read_run(const JsonNode& r, MillScene& s) {
  r.expect_object({"time_step", "settle_time", "warmup_revolutions", "sample_revolutions", "seed", "threads",
                   "impact_speed", "neighbour_skin", "target_relative_error", "convergence", "periodic_slice", "end_correction",
                   "law_precision", "collision_hold_time", "collision_min_normal_speed", "batches_per_revolution"});
  if (r.has("convergence") && !r.has("target_relative_error"))
    r.at("convergence").fail("run.convergence only together with run.target_relative_error");
  auto& run = s.run;
  if (const auto dt = r.find("time_step"); dt && dt->is_string()) {
    dt->string({"auto"});
    run.time_step_auto = true;
  } else {
    run.time_step = number_or(r, "time_step", run.time_step, "a time step in s, > 0 and <= 1e-3, or \"auto\"",
                              [](double v) { return v > 0 && v <= 1e-3; });
  }
  run.settle_time = number_or(r, "settle_time", run.settle_time, "a settling time in s, >= 0 and <= 100", [](double v) { return v >= 0 && v <= 100; });
  run.warmup_revolutions = number_or(r, "warmup_revolutions", run.warmup_revolutions, "a number of revolutions, >= 0 and <= 1000",
                                     [](double v) { return v >= 0 && v <= 1000; });
  run.sample_revolutions = static_cast<int>(integer_or(r, "sample_revolutions", run.sample_revolutions,
                                                       "a whole number of revolutions from 2 to 10000 (batches for the standard error)",
                                                       [](long v) { return v >= 2 && v <= 10000; }));
  run.batches_per_revolution = static_cast<int>(integer_or(r, "batches_per_revolution", run.batches_per_revolution,
                                                           "a whole number of batches per revolution (per swing period) from 1 to 64",
                                                           [](long v) { return v >= 1 && v <= 64; }));
  run.seed = static_cast<std::uint32_t>(integer_or(r, "seed", run.seed, "a seed from 0 to 4294967295",
                                                   [](long v) { return v >= 0 && v <= 4294967295L; }));
  run.threads = static_cast<int>(integer_or(r, "threads", run.threads, "a thread count from 1 to 256", [](long v) { return v >= 1 && v <= 256; }));
  if (const auto i = r.find("impact_speed")) {
    const std::string speed = i->string({"full", "normal", "full_once"});
    run.impact_speed = speed == "full" ? mill::ImpactSpeed::full : speed == "full_once" ? mill::ImpactSpeed::full_once : mill::ImpactSpeed::normal;
  }
  // "auto" (the default): derived from the contact duration (mill/stability.h, collision_times).
  const auto auto_or = [&r](const char* key, double fallback, const std::string& expected, double most) {
    const auto k = r.find(key);
    if (!k) return fallback;
    if (k->is_string()) {
      k->string({"auto"});
      return -1.0;
    }
    return k->number(expected + ", or \"auto\"", [most](double v) { return v >= 0 && v <= most; });
  };
  run.collision_hold_time = auto_or("collision_hold_time", run.collision_hold_time, "a hold time in s, >= 0 and <= 0.1", 0.1);
  run.collision_min_normal_speed =
      auto_or("collision_min_normal_speed", run.collision_min_normal_speed, "a normal approach speed in m/s, >= 0 and <= 10", 10.0);
  if (const auto lp = r.find("law_precision")) run.law_precision = read_law_precision(*lp);
  const double radius = 0.5 * s.balls.diameter;
  run.neighbour_skin = number_or(r, "neighbour_skin", run.neighbour_skin, "a skin in m, >= 0 and <= the ball radius",
                                 [radius](double v) { return v >= 0 && v <= radius; });
  if (r.has("target_relative_error")) read_target_error(r, run);
  if (const auto sl = r.find("periodic_slice")) {
    run.periodic_slice_diameters = 0;  // a slice given in metres replaces one picked by target error
    if (s.rocking) sl->fail("no periodic slice for a rocking mill (its axis swings): leave run.periodic_slice out");
    const double shortest = mill::min_slice_diameters * s.balls.diameter, L = s.pot.length;
    run.periodic_slice = sl->number("a periodic slice length in m, at least " + std::to_string(shortest) + " (7 ball diameters)" +
                                        (L > 0 ? " and at most the pot length " + std::to_string(L) : std::string()),
                                    [&](double v) { return v >= shortest && (L <= 0 || v <= L); });
  }
  if (const auto ec = r.find("end_correction")) {
    run.end_correction = ec->boolean();
    if (run.end_correction && run.periodic_slice <= 0)
      ec->fail("run.end_correction only together with run.periodic_slice (it corrects a slice for the end plates)");
  }
}

// "auto" takes the step analyse_stability suggests; an explicit step must respect the limit.
void apply_time_step_policy(const JsonNode& n, mill::MillScene& s, const SceneOptions& options) {
  if (s.run.time_step_auto) {
    mill::resolve_auto_time_step(s);
    return;
  }
  const mill::StabilityReport st = mill::analyse_stability(s);
  if (st.beyond_limit() && !options.allow_unstable) {
    const auto where = n.find("run") ? n.at("run").find("time_step") : std::nullopt;
    char limits[256];
    std::snprintf(limits, sizeof limits, "%.3g s (normal springs of a dense bed %.3g s, spin mode %.3g s; %.2g steps per contact at this step); suggested: \"auto\" = %.3g s",
                  st.stability_limit, st.normal_limit, st.spin_limit, st.steps_per_contact, st.auto_time_step);
    const std::string msg = std::string("a time step at most the stability limit of this scene, ") + limits + "; or pass --allow-unstable";
    if (where) where->fail(msg);
    throw InputError(n.file(), n.path() + "/run/time_step", "default time step " + std::to_string(s.run.time_step) +
                                                                " s is too large: expected " + msg);
  }
  if (st.too_soft() && !options.allow_unstable) {
    const JsonNode balls = n.at("balls");
    balls.find("youngs_modulus").value_or(balls).fail(
        "balls stiff enough for the expected impacts: the largest expected overlap is " +
        std::to_string(st.expected_overlap_ratio * 100).substr(0, 5) + " % of the ball radius (at " +
        std::to_string(st.max_impact_speed).substr(0, 4) + " m/s), above the " +
        std::to_string(mill::refuse_overlap_ratio * 100).substr(0, 2) +
        " % bound; raise the Young's modulus, or pass --allow-unstable");
  }
}

MillScene read_scene(const JsonNode& n, const SceneOptions& options) {
  n.expect_object({"$schema", "mill", "balls", "wall", "powder", "contact", "run", "output"});
  n.check_schema_reference();
  MillScene s;
  read_mill(n.at("mill"), s);
  read_balls(n.at("balls"), s);
  if (const auto w = n.find("wall")) {
    w->expect_object({"youngs_modulus", "poisson_ratio", "friction"});
    s.wall.material = read_material(*w, s.balls.material);
    s.wall.friction = read_friction(*w, s.balls.friction);
  } else {
    s.wall.material = s.balls.material;
    s.wall.friction = s.balls.friction;
  }
  const JsonNode powder = n.at("powder");
  powder.expect_object({"mass"});
  s.powder_mass = powder.at("mass").number("a powder mass W in kg, > 0", positive);
  if (const auto c = n.find("contact")) read_contact(*c, s);
  if (const auto r = n.find("run")) read_run(*r, s);
  apply_time_step_policy(n, s, options);
  if (const auto o = n.find("output")) {
    o->expect_object({"snapshot_times"});
    if (const auto t = o->find("snapshot_times")) {
      const double window = (s.run.warmup_revolutions + s.run.sample_revolutions) * s.revolution_period();
      double previous = -1;
      for (const auto& e : t->elements()) {
        const double v = e.number("a time in s after spin-up, increasing, within the run (" + std::to_string(window) + " s)",
                                  [&](double x) { return x > previous && x >= 0 && x <= window; });
        s.snapshot_times.push_back(v);
        previous = v;
      }
    }
  }
  return s;
}

MillScene load_scene_file(const std::string& file, const SceneOptions& options) {
  return read_scene(JsonNode::load_file(file), options);
}

nlohmann::json scene_to_json(const MillScene& s) {
  using nlohmann::json;
  json mill = {{"diameter", s.pot.diameter}, {"length", s.pot.length}, {"speed", {{"rpm", s.speed_rpm}}}};
  if (s.pot.fins.count > 0) {
    mill["fins"] = {{"count", s.pot.fins.count}, {"height", s.pot.fins.height}, {"width", s.pot.fins.width}};
    // Only for the other profiles: a box scene keeps its text, and its hash.
    if (s.pot.fins.profile != mill::FinProfile::box) mill["fins"]["profile"] = mill::fin_profile_name(s.pot.fins.profile);
    if (s.pot.fins.profile == mill::FinProfile::trapezoid) mill["fins"]["top_width"] = s.pot.fins.top_width;
  }
  if (s.rocking)
    mill["rocking"] = {{"swings_per_minute", s.rocking->frequency * 60.0},
                       {"amplitude_deg", s.rocking->amplitude * 180.0 / std::numbers::pi}};
  json out = {
      {"mill", mill},
      {"balls", {{"diameter", s.balls.diameter}, {"count", s.balls.count}, {"density", s.balls.density},
                 {"youngs_modulus", s.balls.material.youngs_modulus}, {"poisson_ratio", s.balls.material.poisson_ratio},
                 {"friction", s.balls.friction}, {"bed_porosity", s.balls.bed_porosity}}},
      {"wall", {{"youngs_modulus", s.wall.material.youngs_modulus}, {"poisson_ratio", s.wall.material.poisson_ratio},
                {"friction", s.wall.friction}}},
      {"powder", {{"mass", s.powder_mass}}},
      {"contact", {{"model", dem::contact_law_name(s.law)}, {"damping", {{"damping_ratio", s.damping_ratio}}}}},
      {"run", {{"time_step", s.run.time_step}, {"settle_time", s.run.settle_time},
               {"warmup_revolutions", s.run.warmup_revolutions}, {"sample_revolutions", s.run.sample_revolutions},
               {"seed", s.run.seed}, {"threads", s.run.threads},
               {"impact_speed", mill::impact_speed_name(s.run.impact_speed)},
               {"law_precision", dem::law_precision_name(s.run.law_precision)},
               {"neighbour_skin", s.run.neighbour_skin}}}};
  if (s.run.periodic_slice > 0) out["run"]["periodic_slice"] = s.run.periodic_slice;
  if (s.run.end_correction) out["run"]["end_correction"] = true;
  if (s.run.batches_per_revolution != 1) out["run"]["batches_per_revolution"] = s.run.batches_per_revolution;
  // Only when set: the derived defaults leave the scene (and its hash) as it was before they existed.
  if (s.run.collision_hold_time >= 0) out["run"]["collision_hold_time"] = s.run.collision_hold_time;
  if (s.run.collision_min_normal_speed >= 0) out["run"]["collision_min_normal_speed"] = s.run.collision_min_normal_speed;
  if (!s.snapshot_times.empty()) out["output"] = {{"snapshot_times", s.snapshot_times}};
  return out;
}

nlohmann::json scene_derived_json(const MillScene& s) {
  const double ball_mass = std::numbers::pi / 6 * std::pow(s.balls.diameter, 3) * s.balls.density;
  return {{"critical_speed_rpm", s.critical_speed()},
          {"speed_fraction_of_critical", s.speed_rpm / s.critical_speed()},
          {"pot_volume_m3", s.pot.free_volume()},
          {"fill", mill::fill_of_ball_count(s.pot, s.balls.diameter, s.balls.count, s.balls.bed_porosity)},
          {"ball_mass_total_kg", ball_mass * s.balls.count},
          {"damping_ratio", s.damping_ratio},
          {"rocking", s.rocking.has_value() && s.rocking->amplitude > 0},
          {"fins", s.pot.fins.present()}};
}

}  // namespace millopt::io

namespace millopt::io {
std::string text_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string scene_hash(const mill::MillScene& scene) { return text_hash(scene_to_json(scene).dump()); }
}  // namespace millopt::io
