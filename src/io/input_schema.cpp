#include "io/input_schema.h"

#include <nlopt.h>

#include <stdexcept>

#include "grinding/kinetics.h"
#include "io/plausibility.h"
#include "mill/mill_scene.h"
#include "mill/pot_slice.h"
#include "study/study.h"

namespace millopt::io {

namespace {

using nlohmann::json;

// A number or an integer, its bounds chained on: number("...").above(0).max(20).
struct Num {
  json j;
  Num& min(double v) { j["minimum"] = v; return *this; }
  Num& above(double v) { j["exclusiveMinimum"] = v; return *this; }
  Num& max(double v) { j["maximum"] = v; return *this; }
  Num& below(double v) { j["exclusiveMaximum"] = v; return *this; }
  Num& byDefault(json v) { j["default"] = std::move(v); return *this; }
  operator json() const { return j; }  // NOLINT: the builder reads as a schema where one is expected
};
Num number(const std::string& d) { return Num{json{{"type", "number"}, {"description", d}}}; }
Num integer(const std::string& d) { return Num{json{{"type", "integer"}, {"description", d}}}; }

json text(const std::string& d, std::size_t min_length = 0) {
  json j = {{"type", "string"}, {"description", d}};
  if (min_length > 0) j["minLength"] = min_length;
  return j;
}
json flag(const std::string& d, bool fallback) { return {{"type", "boolean"}, {"description", d}, {"default", fallback}}; }
json choice(const std::string& d, const std::vector<std::string>& values, const std::string& fallback = "") {
  json j = {{"type", "string"}, {"description", d}, {"enum", values}};
  if (!fallback.empty()) j["default"] = fallback;
  return j;
}
json all_of(std::initializer_list<json> parts) {
  json out = json::array();
  for (const auto& p : parts) out.push_back(p);
  return out;
}
json ref(const std::string& definition) { return {{"$ref", "#/definitions/" + definition}}; }

// An object that takes exactly these keys (the loaders refuse any other).
json object(const std::string& d, json properties, const std::vector<std::string>& required = {}) {
  json o = {{"type", "object"}, {"description", d}, {"properties", std::move(properties)}, {"additionalProperties", false}};
  if (!required.empty()) o["required"] = required;
  return o;
}
json requires_keys(const std::vector<std::string>& keys) { return {{"required", keys}}; }
// Exactly one of the keys (the loaders' one_of(..., required = true)).
json exactly_one(const std::vector<std::string>& keys) {
  json branches = json::array();
  for (const auto& k : keys) branches.push_back(requires_keys({k}));
  return {{"oneOf", branches}};
}
// None of the keys.
json none_of(const std::vector<std::string>& keys) {
  json branches = json::array();
  for (const auto& k : keys) branches.push_back(requires_keys({k}));
  return {{"not", {{"anyOf", branches}}}};
}
// When `condition` holds, `then` must too.
json when(json condition, json then) { return {{"if", std::move(condition)}, {"then", std::move(then)}}; }
json has_value(const std::string& key, json value) {
  return {{"required", {key}}, {"properties", {{key, {{"const", std::move(value)}}}}}};
}

const mill::MillScene defaults{};
const study::OptimizerSettings optimizer_defaults{};

json schema_reference(const std::string& kind) {
  return text("The JSON Schema of this file, for an editor (millopt ignores it): a path or URL of the output of "
              "`millopt schema " + kind + "`.");
}

// Young's modulus, Poisson's ratio and friction, for balls or walls.
void add_material(json& properties, const std::string& of) {
  properties["youngs_modulus"] = number("Young's modulus E of the " + of + " [Pa]. Paper Table 1: 3.5e8 (a softened alumina).")
                                     .above(0).max(1e13).byDefault(defaults.balls.material.youngs_modulus);
  properties["poisson_ratio"] = number("Poisson's ratio nu of the " + of + " [-].")
                                    .above(-1).below(0.5).byDefault(defaults.balls.material.poisson_ratio);
  properties["friction"] = number("Coulomb friction coefficient of the " + of + " [-]. Paper Table 1: 0.8.")
                               .min(0).max(10).byDefault(defaults.balls.friction);
}

json density() {
  return number("Density of the balls [kg/m^3]. Paper Table 1: 3452 (alumina).").above(0).max(3e4).byDefault(defaults.balls.density);
}
json bed_porosity() {
  return number("Porosity of the settled ball bed [-], which turns a filling J into a ball count.")
      .min(0.2).max(0.7).byDefault(defaults.balls.bed_porosity);
}

json wall() {
  json p;
  add_material(p, "pot wall and fins");
  return object("The pot wall and fins; each key defaults to the balls' value.", p);
}

json rocking() {
  return object("Rocking motion: the pot's axis swings about the horizontal while the pot turns. Absent: a tumbling mill.",
                {{"swings_per_minute", number("Swing frequency [swings per minute].").above(0).max(600)},
                 {"amplitude_deg", number("Swing amplitude [degrees] (the paper gives none: it must be stated).").min(0).below(90)}},
                {"swings_per_minute", "amplitude_deg"});
}

json contact() {
  const json damping_object =
      object("Damping given by a coefficient of restitution or a damping ratio.",
             {{"restitution", number("Coefficient of restitution e of a head-on impact [-].").above(0).max(1)},
              {"damping_ratio", number("Damping ratio zeta [-] (1: critical).").min(0).max(10)}});
  json damping = {{"description", "\"critical\" (the paper's, the default), {\"restitution\": e} or {\"damping_ratio\": zeta}."},
                  {"default", "critical"},
                  {"oneOf", {choice("Critical damping, zeta = 1.", {"critical"}), damping_object}}};
  damping["oneOf"][1]["allOf"] = all_of({exactly_one({"restitution", "damping_ratio"})});
  return object("The contact law.",
                {{"model", choice("\"voigt\": the paper's linear spring-dashpot (Eq. 1-4); \"hertz-mindlin\": Hertz normal and "
                                  "Mindlin tangential springs.", {"voigt", "hertz-mindlin"})},
                 {"damping", damping}},
                {"model"});
}

json run() {
  const mill::RunSettings& r = defaults.run;
  json time_step = {{"description", "Time step [s], or \"auto\": the step the stability analysis suggests. An explicit step "
                                    "beyond the scene's stability limit is refused (unless --allow-unstable)."},
                    {"default", r.time_step},
                    {"oneOf", {number("Time step [s].").above(0).max(1e-3), choice("The suggested stable step.", {"auto"})}}};
  json o = object(
      "Run settings: time step, phases, sampling, threads.",
      {{"time_step", time_step},
       {"settle_time", number("The charge settles in the resting pot for this long [s].").min(0).max(100).byDefault(r.settle_time)},
       {"warmup_revolutions", number("Revolutions after spin-up that are discarded [revolutions].").min(0).max(1000)
                                  .byDefault(r.warmup_revolutions)},
       {"sample_revolutions", integer("Sampled revolutions, one batch each (or batches_per_revolution), for the mean and its standard error [revolutions].")
                                  .min(2).max(10000).byDefault(r.sample_revolutions)},
       {"batches_per_revolution", integer("Batches each sampled revolution (swing period of a rocking mill) is cut into, "
                                          "for more batch means in the same sampled window.")
                                      .min(1).max(64).byDefault(r.batches_per_revolution)},
       {"seed", integer("Seed of the initial placement.").min(0).max(4294967295.0).byDefault(r.seed)},
       {"threads", integer("OpenMP threads of the step.").min(1).max(256).byDefault(r.threads)},
       {"impact_speed", choice("The speed E_W counts: \"full_once\" (the default: the full relative speed at the onset of a "
                               "collision, once per collision), \"normal\" (the normal relative speed at impact) or \"full\" "
                               "(the full relative speed at every onset).",
                               {"normal", "full", "full_once"}, "full_once")},
       {"collision_hold_time", {{"description", "\"full_once\": a re-contact of the same pair, or ball and surface, within this time "
                                               "of their parting continues the collision [s]; \"auto\": the contact duration."},
                                {"default", "auto"},
                                {"oneOf", {number("Hold time [s].").min(0).max(0.1), choice("The contact duration.", {"auto"})}}}},
       {"collision_min_normal_speed", {{"description", "\"full_once\": an onset at a normal approach speed below this is not a "
                                                      "new collision [m/s]; \"auto\": g times the hold time."},
                                       {"default", "auto"},
                                       {"oneOf", {number("Threshold speed [m/s].").min(0).max(10),
                                                  choice("g times the hold time.", {"auto"})}}}},
       {"neighbour_skin", number("Neighbour-list skin [m], at most the ball radius; 0: 0.4 x the ball radius.").min(0)
                              .byDefault(r.neighbour_skin)},
       {"target_relative_error", number("Pick the cheapest fidelity of the convergence table (run.convergence) whose measured "
                                        "relative error of E_W and power meets this [-]. Replaces time_step, "
                                        "warmup_revolutions, sample_revolutions and law_precision.")
                                     .min(0.001).max(0.5)},
       {"convergence", text("Path of a convergence.json written by `millopt convergence`, relative to this file's folder; only "
                            "with target_relative_error.", 1)},
       {"periodic_slice", number("Simulate a periodic axial slice of this length [m] instead of the whole pot: at least 7 ball "
                                 "diameters and at most the pot length; tumbling mills only.")
                              .above(0)},
       {"end_correction", flag("With periodic_slice: add a slice between end plates, so that the pot's end plates count.", false)},
       {"law_precision", choice("Arithmetic of the contact law: \"double\" (the default) or \"single\".", {"double", "single"}, "double")}});
  json target = none_of({"time_step", "warmup_revolutions", "sample_revolutions", "law_precision"});
  target["required"] = {"convergence"};
  o["dependencies"] = {{"convergence", json::array({"target_relative_error"})}, {"target_relative_error", target}};
  o["allOf"] = all_of({when(has_value("end_correction", true), requires_keys({"periodic_slice"}))});
  return o;
}

// A rocking mill's axis swings: no periodic slice (in the run, or a fidelity's slice_diameters).
json rocking_has_no_slice(bool with_fidelity) {
  const json no_slice = {{"not", requires_keys({"periodic_slice"})}};
  json then = {{"properties", {{"run", no_slice}}}};
  if (with_fidelity) {
    const json level = {{"not", requires_keys({"slice_diameters"})}, {"properties", {{"run", no_slice}}}};
    then["properties"]["fidelity"] = {{"properties", {{"explore", level}, {"confirm", level}}}};
  }
  return when({{"required", {"mill"}}, {"properties", {{"mill", requires_keys({"rocking"})}}}}, then);
}

// The fins' cross-section: its profile, and a trapezoid's top width (only there).
void add_fin_profile(json& fins) {
  fins["properties"]["profile"] =
      choice("Cross-section of the fins: \"box\" (a rectangle, sharp edges), \"plate\" (the same, for a thin plate), "
             "\"trapezoid\" (width at the shell, top_width at the tip) or \"rounded\" (a rectangle whose tip is a "
             "half-round of radius width / 2).",
             {"box", "plate", "trapezoid", "rounded"}, "box");
  fins["properties"]["top_width"] =
      number("Width of a trapezoid fin at its tip [m], from 0 to the width; required with that profile, refused with the "
             "others.").min(0);
  json profile_rule = when(has_value("profile", "trapezoid"), requires_keys({"top_width"}));
  profile_rule["else"] = {{"not", requires_keys({"top_width"})}};
  fins["allOf"].push_back(profile_rule);
}

json scene_mill() {
  json fins = object(
      "Lifter fins (bars along the pot wall). Absent: a smooth pot.",
      {{"count", integer("Number of fins, evenly spaced.").min(0).max(64)},
       {"height", number("Radial height of the fins [m], below the pot radius.").min(0)},
       {"width", number("Width of the fins [m] (at the shell), narrower than the spacing between fins; required when count "
                        "and height are above 0.").min(0)}},
      {"count", "height"});
  fins["allOf"] = all_of({when({{"properties", {{"count", {{"minimum", 1}}}, {"height", {{"exclusiveMinimum", 0}}}}}},
                        {{"required", {"width"}}, {"properties", {{"width", {{"exclusiveMinimum", 0}}}}}})});
  add_fin_profile(fins);
  json speed = object("Tumbling speed: a fraction of the critical speed, or rpm.",
                      {{"fraction_of_critical", number("N/Nc [-], the fraction of the critical speed Nc = 42.3 / sqrt(D) rpm.")
                                                    .above(0).max(10)},
                       {"rpm", number("Tumbling speed N [rpm].").above(0).max(1e4)}});
  speed["allOf"] = all_of({exactly_one({"fraction_of_critical", "rpm"})});
  return object("The pot: size, fins, speed and motion.",
                {{"diameter", number("Inner diameter D of the pot [m]. Diameter and length make a pot of at most 100 m^3 "
                                     "(above 10 m^3 millopt warns: the paper's pots are 0.06 and 0.3 m^3).")
                                  .above(0).max(20)},
                 {"length", number("Inner length L of the pot [m].").above(0).max(50)},
                 {"fins", fins},
                 {"speed", speed},
                 {"rocking", ref("rocking")}},
                {"diameter", "length", "speed"});
}

json scene() {
  json balls_p = {
      {"diameter", number("Ball diameter [m], smaller than the pot (and than the gap between fins).").above(0)},
      {"count", integer("Number of balls.").min(1).max(1e7)},
      {"fill", number("Ball filling J [-]: the settled bed's share of the pot volume, bed porosity included.").above(0).max(0.9)},
      {"bed_porosity", bed_porosity()},
      {"density", density()}};
  add_material(balls_p, "balls");
  json balls = object("The grinding balls: size, number (count, or filling J) and material.", balls_p, {"diameter"});
  balls["allOf"] = all_of({exactly_one({"count", "fill"})});
  json o = object(
      "A millopt mill scene: one DEM run of one mill (`millopt simulate`).",
      {{"$schema", schema_reference("scene")},
       {"mill", scene_mill()},
       {"balls", balls},
       {"wall", ref("wall")},
       {"powder", object("The powder charge.", {{"mass", number("Powder mass W [kg] (paper Eq. 10).").above(0)}}, {"mass"})},
       {"contact", ref("contact")},
       {"run", ref("run")},
       {"output", object("What the run writes besides its summary.",
                         {{"snapshot_times", {{"type", "array"},
                                              {"description", "Times after spin-up [s] at which the balls' positions are "
                                                              "written, increasing, within the run."},
                                              {"items", number("A time after spin-up [s].").min(0)},
                                              {"uniqueItems", true}}}})}},
      {"mill", "balls", "powder"});
  o["allOf"] = all_of({rocking_has_no_slice(false)});
  return o;
}

json definitions() {
  return {{"wall", wall()}, {"rocking", rocking()}, {"contact", contact()}, {"run", run()}};
}

json document(const std::string& title, json body, json defs) {
  json out = {{"$schema", "http://json-schema.org/draft-07/schema#"}, {"title", title}};
  out.update(body);
  out["definitions"] = std::move(defs);
  return out;
}

// A design variable: a fixed number, a {"min", "max"} range, or (ball_diameter) listed values.
json variable(const std::string& d, const Num& value, bool listed) {
  Num smallest = value, largest = value;
  smallest.j["description"] = "The smallest value.";
  largest.j["description"] = "The largest value, above min.";
  json range = object("A range {\"min\", \"max\"} the optimiser explores.", {{"min", smallest}, {"max", largest}});
  if (listed) {
    range["description"] = "A range {\"min\", \"max\"} the optimiser explores, or {\"values\": [...]} it tries each of.";
    range["properties"]["values"] = {{"type", "array"}, {"description", "The values to try, increasing."},
                                     {"minItems", 1}, {"uniqueItems", true}, {"items", value}};
    range["oneOf"] = json::array({{{"required", {"min", "max"}}, {"not", requires_keys({"values"})}},
                                  {{"required", {"values"}}, {"not", {{"anyOf", json::array({requires_keys({"min"}), requires_keys({"max"})})}}}}});
  } else {
    range["required"] = {"min", "max"};
  }
  return {{"description", d}, {"oneOf", json::array({json(value), range})}};
}

json study() {
  json mill = object(
      "The pot of the mill to design: volume and length-to-diameter ratio, or diameter and length.",
      {{"volume", number("Inner volume of the pot [m^3]: at most 100 m^3, a warning above 10 m^3 (litres? 300 L = 0.3 m^3; "
                         "the paper's pots are 0.06 and 0.3 m^3).")
                      .above(0).max(largest_pot_volume)},
       {"length_to_diameter", number("L/D of the pot [-], with volume.").min(0.1).max(20).byDefault(2.0)},
       {"diameter", number("Inner diameter D [m], with length.").above(0).max(20)},
       {"length", number("Inner length L [m], with diameter.").above(0).max(50)},
       {"fins", object("Lifter fins; their height is a design variable (variables.fin_height).",
                       {{"count", integer("Number of fins, evenly spaced.").min(0).max(64)},
                        {"width", number("Width of the fins [m] (at the shell), narrower than the spacing between fins; "
                                         "required when count is above 0.").min(0)}},
                       {"count"})},
       {"rocking", ref("rocking")}});
  mill["properties"]["fins"]["allOf"] = all_of({
      when({{"properties", {{"count", {{"minimum", 1}}}}}}, {{"required", {"width"}}, {"properties", {{"width", {{"exclusiveMinimum", 0}}}}}})});
  add_fin_profile(mill["properties"]["fins"]);
  json by_volume = none_of({"diameter", "length"}), by_size = none_of({"volume", "length_to_diameter"});
  by_volume["required"] = {"volume"};
  by_size["required"] = {"diameter", "length"};
  mill["oneOf"] = all_of({by_volume, by_size});

  json balls_p = {{"density", density()}, {"bed_porosity", bed_porosity()}};
  add_material(balls_p, "balls");

  const Num ball = number("A ball diameter [m], below D/4.").above(0);
  const Num fin = number("A fin height [m], below D/4.").min(0);
  const Num fill = number("A ball filling J [-].").above(0).max(0.6);
  const Num speed = number("A fraction of the critical speed N/Nc [-]; above 1.5 the charge centrifuges (a percentage? 65 % "
                           "is 0.65).").above(0).max(largest_design_speed_fraction);
  const Num friction = number("A friction coefficient [-].").min(0).max(10);
  json variables = object(
      "The design variables: each a {\"min\", \"max\"} range for an optimisation, or a fixed number (in a sweep: every "
      "variable that is not swept, and none that is).",
      {{"ball_diameter", variable("Ball diameter [m]: a number, a range, or {\"values\": [...]}.", ball, true)},
       {"fin_height", variable("Fin height [m].", fin, false)},
       {"fill", variable("Ball filling J [-].", fill, false)},
       {"speed_fraction", variable("N/Nc [-].", speed, false)}});

  json powder = object(
      "The powder and the grinding target.",
      {{"mass", number("Powder mass W [kg], the same in every design.").above(0)},
       {"mass_per_volume", number("Powder mass per pot volume [kg/m^3].").above(0)},
       {"initial_d50", number("Initial median size D_0 [m] (metres, not micrometres: 40 um = 4e-05).").above(0)
                           .below(largest_median_size)},
       {"target_d50", number("Target median size [m], between the grinding limit D_l = limit_ratio x D_0 and D_0.").above(0)
                          .below(largest_median_size)},
       {"limit_ratio", number("Grinding limit D_l/D_0 [-]; default: the calibration's.").min(0).below(1)}},
      {"initial_d50", "target_d50"});
  powder["allOf"] = all_of({exactly_one({"mass", "mass_per_volume"})});

  std::vector<std::string> algorithms;
  for (int k = 0; k < NLOPT_NUM_ALGORITHMS; ++k) {
    const char* name = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(k));
    if (name && study::nlopt_algorithm_known(name)) algorithms.emplace_back(name);
  }
  std::vector<std::string> with_surrogate = algorithms;
  with_surrogate.insert(with_surrogate.begin(), "surrogate");
  const auto& od = optimizer_defaults;
  json optimizer = object(
      "The optimiser: the Gaussian-process surrogate (the default) or an NLopt algorithm.",
      {{"algorithm", choice("\"surrogate\" or an NLopt algorithm name (without NLOPT_).", with_surrogate, od.algorithm)},
       {"local_algorithm", choice("NLopt's local search for MLSL and AUGLAG.", algorithms, od.local_algorithm)},
       {"max_evaluations", integer("Evaluation budget, initial design included; with the surrogate at least the initial design.")
                               .min(1).max(100000).byDefault(od.max_evaluations)},
       {"seed", integer("Seed of every random choice of the optimiser.").min(0).max(4294967295.0).byDefault(od.seed)},
       {"x_tolerance_relative", number("NLopt: stop when steps are smaller than this fraction [-].").above(0).below(1)
                                    .byDefault(od.x_tolerance_relative)},
       {"initial_designs", integer("Surrogate: the space-filling initial design; default 2 (d + 1).").min(2).max(1000)},
       {"batch_size", integer("Surrogate: designs proposed at once (NLopt: 1).").min(1).max(256).byDefault(od.batch_size)},
       {"acquisition", choice("Surrogate: the acquisition function.", {"ei", "aei", "eqi", "nei"}, od.acquisition)},
       {"cost_aware", flag("Surrogate: expected improvement per predicted unit of work.", od.cost_aware)},
       {"stop_improvement", number("Surrogate: stop when the largest expected improvement is below this fraction of the noise "
                                   "standard deviation (0: run the whole budget) [-].")
                                .min(0).max(1).byDefault(od.stop_improvement)}});
  json nlopt = {{"required", {"algorithm"}}, {"properties", {{"algorithm", {{"not", {{"const", "surrogate"}}}}}}}};
  json nlopt_rules = none_of({"initial_designs", "acquisition", "cost_aware", "stop_improvement"});
  nlopt_rules["properties"] = {{"batch_size", {{"maximum", 1}}}};
  optimizer["allOf"] = all_of({when(nlopt, nlopt_rules)});

  const std::vector<std::string> sweepable = {"ball_diameter", "fin_height", "fill", "speed_fraction", "friction", "motion"};
  json axis = object("One axis of a sweep.",
                     {{"variable", choice("The swept variable.", sweepable)},
                      {"values", {{"type", "array"}, {"description", "Its values, increasing (motion: \"tumbling\", \"rocking\")."},
                                  {"minItems", 1}, {"uniqueItems", true}}}},
                     {"variable", "values"});
  const std::vector<std::pair<std::string, json>> axis_values = {
      {"ball_diameter", ball}, {"fin_height", fin}, {"fill", fill}, {"speed_fraction", speed}, {"friction", friction},
      {"motion", choice("A motion.", {"tumbling", "rocking"})}};
  for (const auto& [name, value] : axis_values)
    axis["allOf"].push_back(when(has_value("variable", name), {{"properties", {{"values", {{"items", value}}}}}}));

  json fidelity_level = object(
      "One fidelity: run settings over the study's, and a periodic slice.",
      {{"run", ref("run")},
       {"slice_diameters", number("Simulate a periodic slice this many ball diameters long (tumbling mills only) [-].")
                               .min(mill::min_slice_diameters).max(1000)},
       {"relative_error", number("The relative error of E_W and power at this fidelity [-].").min(0).max(0.5)}});
  json fidelity = object("Two fidelities: explore with the cheap one, confirm the best designs with the accurate one.",
                         {{"explore", ref("fidelity_level")},
                          {"confirm", ref("fidelity_level")},
                          {"confirm_designs", integer("Designs to confirm.").min(1).max(20)}},
                         {"explore"});
  fidelity["dependencies"] = {{"confirm_designs", json::array({"confirm"})}};

  json body = object(
      "A millopt study: the design space of one mill, its objective, and how to explore it (`millopt optimize`, or `millopt "
      "sweep` with a sweep section).",
      {{"$schema", schema_reference("study")},
       {"name", text("Name of the study, in reports.", 1)},
       {"mill", mill},
       {"balls", object("Ball material; their size and number are design variables.", balls_p)},
       {"wall", ref("wall")},
       {"contact", ref("contact")},
       {"powder", powder},
       {"calibration", text("Path of a calibration.json written by `millopt calibrate`, relative to this study's folder.", 1)},
       {"variables", variables},
       {"objective", choice("What to minimise (throughput: maximise); \"pareto\": grinding time against specific energy, with "
                            "the surrogate.", {"grinding_time", "specific_energy", "throughput", "pareto"}, "grinding_time")},
       {"constraints", object("Limits every design must respect.",
                              {{"max_power", number("Largest drive power [W].").above(0)},
                               {"max_ball_mass", number("Largest mass of the ball charge [kg].").above(0)}})},
       {"optimizer", optimizer},
       {"sweep", {{"type", "array"}, {"description", "A full factorial sweep of one to four axes (`millopt sweep`), the first "
                                                     "the plots' x axis."},
                  {"minItems", 1}, {"maxItems", 4}, {"items", axis}}},
       {"run", ref("run")},
       {"fidelity", fidelity},
       {"checkpoint_interval", number("Wall time between two checkpoints of a running evaluation [s], so that a run stopped "
                                      "mid-way continues on --resume; 0: none.").min(0).max(1e7)}},
      {"name", "mill", "powder", "calibration", "variables"});
  json sweep_rules = none_of({"optimizer", "fidelity"});
  sweep_rules["properties"] = {{"variables", {{"additionalProperties", {{"type", "number"}}}}}};
  json optimisation_rules = {{"properties", {{"variables", {{"required", {"ball_diameter", "fin_height", "fill", "speed_fraction"}}}}}}};
  json sweep_or_not = {{"if", requires_keys({"sweep"})}, {"then", sweep_rules}, {"else", optimisation_rules}};
  body["allOf"] = all_of({sweep_or_not, rocking_has_no_slice(true), when(has_value("objective", "pareto"),
                                             {{"properties", {{"optimizer", {{"properties", {{"algorithm", {{"const", "surrogate"}}}}}}}}}})});
  json defs = definitions();
  defs["fidelity_level"] = fidelity_level;
  return document("millopt study", body, defs);
}

json calibration() {
  json curve = object(
      "A measured grinding curve: D50 against grinding time, fitted with Eq. 12.",
      {{"time", {{"type", "array"},
                 {"description", "Grinding times, starting at 0, increasing (unit: time_unit)."},
                 {"minItems", 3},
                 {"items", json::array({json(number("t = 0.").min(0).max(0))})},
                 {"additionalItems", number("A later time, in time_unit.").above(0)},
                 {"uniqueItems", true}}},
       {"d50", {{"type", "array"},
                {"description", "Median sizes D50 [m] at those times, D_0 first, none larger than D_0 (metres, not "
                                "micrometres: 40 um = 4e-05)."},
                {"minItems", 3},
                {"items", number("A median size [m].").above(0).below(largest_median_size)}}},
       {"time_unit", choice("Unit of the times.", {"s", "min", "h"}, "s")}},
      {"time", "d50"});
  json kp = object("A grinding rate Kp measured elsewhere, instead of a curve.",
                   {{"value", number("Kp, in unit.").above(0)},
                    {"stderr", number("Its standard error, in unit.").min(0).byDefault(0)},
                    {"unit", choice("Unit of Kp (Eq. 12).", {"s^-0.5", "min^-0.5"})}},
                   {"value", "unit"});
  json experiment = object(
      "One lab experiment: the mill as a scene, and its grinding curve (or its Kp).",
      {{"name", text("Name of the experiment.", 1)},
       {"scene", {{"description", "The lab mill: a scene file's path relative to this file's folder, or the scene itself."},
                  {"oneOf", {text("Path of a scene file.", 1), ref("scene")}}}},
       {"grinding_curve", curve},
       {"kp", kp}},
      {"name", "scene"});
  experiment["allOf"] = all_of({exactly_one({"grinding_curve", "kp"})});
  json body = object(
      "A millopt calibration input (`millopt calibrate`): lab experiments whose grinding curves and DEM runs give Kp(E_W).",
      {{"$schema", schema_reference("calibration")},
       {"form", choice("Form of Kp(E_W): proportional Kp = a E_W (at least 2 experiments), linear Kp = a + b E_W or power_law "
                       "Kp = a E_W^b (at least 3).", {"proportional", "linear", "power_law"}, "proportional")},
       {"fit", choice("How Kp(E_W) is fitted: \"errors_in_variables\" (York's regression on each experiment's Kp and E_W "
                      "standard errors) or \"least_squares\" (the errors ignored).",
                      {"errors_in_variables", "least_squares"}, "errors_in_variables")},
       {"limit_ratio", number("Grinding limit D_l/D_0 [-] (paper: 0.135).").min(0).below(1).byDefault(grinding::paper_limit_ratio)},
       {"fit_limit", flag("Fit D_l per curve instead of taking limit_ratio.", false)},
       {"illustrative", flag("The curves are not measurements: every report says so.", false)},
       {"source", text("Where the data come from.")},
       {"experiments", {{"type", "array"}, {"description", "The lab experiments."}, {"minItems", 2}, {"items", experiment}}}},
      {"experiments"});
  body["allOf"] = all_of({when({{"required", {"form"}}, {"properties", {{"form", {{"enum", {"linear", "power_law"}}}}}}},
                               {{"properties", {{"experiments", {{"minItems", 3}}}}}})});
  json defs = definitions();
  json inline_scene = scene();
  inline_scene["properties"]["$schema"] = schema_reference("scene");
  defs["scene"] = inline_scene;
  return document("millopt calibration input", body, defs);
}

}  // namespace

const std::vector<std::string>& input_schema_kinds() {
  static const std::vector<std::string> kinds = {"scene", "study", "calibration"};
  return kinds;
}

json input_schema(const std::string& kind) {
  if (kind == "scene") return document("millopt scene", scene(), definitions());
  if (kind == "study") return study();
  if (kind == "calibration") return calibration();
  throw std::invalid_argument("no schema for \"" + kind + "\": expected scene, study or calibration");
}

}  // namespace millopt::io
