#include "io/study_json.h"

#include <cmath>
#include <numbers>

#include "io/calibration_json.h"
#include "io/plausibility.h"
#include "io/scene_json.h"
#include "mill/pot_slice.h"
#include "mill/stability.h"

namespace millopt::io {

using study::SweepAxis;
using study::SweepVariable;
using study::Variable;

namespace {

// What a design or sweep variable may be: its words in messages, its bound, and the likely slip
// beyond the bound (may be empty).
struct Rule {
  const char* name;
  std::string words;
  std::function<bool(double)> valid;
  std::function<std::string(double)> slip;
};

// A variable is a number (fixed), {"min", "max"}, or for ball_diameter also {"values": [...]}.
Variable read_variable(const JsonNode& n, const Rule& rule, bool allow_values) {
  const std::string& unit_words = rule.words;
  const auto& valid = rule.valid;
  Variable v;
  if (n.is_number()) {
    v.fixed = n.number(unit_words, valid, rule.slip);
    return v;
  }
  if (allow_values) n.expect_object({"min", "max", "values"});
  else n.expect_object({"min", "max"});
  if (allow_values && *n.one_of({"values", "min"}, true) == "values") {
    if (n.has("max")) n.at("max").fail("no \"max\" beside \"values\"");
    const auto e = n.at("values").elements();
    if (e.empty()) n.at("values").fail("at least one value");
    double previous = -INFINITY;
    for (const auto& x : e) {
      v.values.push_back(x.number(unit_words + ", listed in increasing order", [&](double d) { return valid(d) && d > previous; },
                                  rule.slip));
      previous = v.values.back();
    }
    return v;
  }
  v.min = n.at("min").number(unit_words, valid, rule.slip);
  v.max = n.at("max").number(unit_words + ", larger than min (" + std::to_string(v.min) + ")",
                             [&](double d) { return valid(d) && d > v.min; }, rule.slip);
  return v;
}

double largest(const Variable& v) {
  if (v.fixed) return *v.fixed;
  if (!v.values.empty()) return v.values.back();
  return v.max;
}

const SweepAxis* swept(const study::Sweep& s, const std::string& name) {
  for (const auto& a : s.axes)
    if (name == study::sweep_variable_name(a.variable)) return &a;
  return nullptr;
}

// "sweep": [{"variable": name, "values": [...]}, ...]: one to four axes (a full factorial), values
// increasing; the first axis is the plots' x, the others their series.
study::Sweep read_sweep(const JsonNode& n, const std::vector<Rule>& rules, bool has_rocking) {
  const auto axes = n.elements();
  if (axes.empty() || axes.size() > 4) n.fail("one to four sweep axes, [{\"variable\": ..., \"values\": [...]}, ...]");
  study::Sweep sweep;
  for (const auto& a : axes) {
    a.expect_object({"variable", "values"});
    const std::string name = a.at("variable").string(
        {"ball_diameter", "fin_height", "fill", "speed_fraction", "friction", "motion"});
    int k = 0;
    while (name != rules[k].name) ++k;
    if (swept(sweep, name)) a.at("variable").fail("a variable not swept twice");
    SweepAxis axis{static_cast<SweepVariable>(k), {}};
    const auto values = a.at("values").elements();
    if (values.empty()) a.at("values").fail("at least one value");
    double previous = -INFINITY;
    for (const auto& x : values) {
      if (axis.variable == SweepVariable::motion) {
        const std::string m = x.string({"tumbling", "rocking"});
        if (m == "rocking" && !has_rocking) x.fail("\"tumbling\" only: the study's mill has no \"rocking\" section");
        axis.values.push_back(m == "rocking" ? 1.0 : 0.0);
      } else {
        axis.values.push_back(x.number(rules[k].words + ", listed in increasing order",
                                       [&](double d) { return rules[k].valid(d) && d > previous; }, rules[k].slip));
      }
      if (axis.values.back() <= previous) x.fail("values listed once each, in increasing order");
      previous = axis.values.back();
    }
    sweep.axes.push_back(axis);
  }
  return sweep;
}

// One fidelity level: {"run": {run keys, over the study's}, "slice_diameters": n, "relative_error": e}.
study::Fidelity read_fidelity(const JsonNode& n, const mill::MillScene& base, const std::string& name) {
  n.expect_object({"run", "slice_diameters", "relative_error"});
  mill::MillScene s = base;
  if (const auto r = n.find("run")) read_run(*r, s);
  study::Fidelity f;
  f.name = name;
  f.run = s.run;
  if (s.run.periodic_slice_diameters > 0) {
    f.slice_diameters = s.run.periodic_slice_diameters;  // a slice picked by target error: in ball diameters
    f.run.periodic_slice = 0;
  }
  f.slice_diameters = number_or(n, "slice_diameters", f.slice_diameters, "a periodic slice of this many ball diameters, >= 7 and <= 1000",
                                [](double x) { return x >= mill::min_slice_diameters && x <= 1000; });
  if (f.slice_diameters > 0 && base.rocking)
    n.at("slice_diameters").fail("no periodic slice for a rocking mill (its axis swings): leave slice_diameters out");
  if (f.slice_diameters > 0 && f.run.periodic_slice > 0)
    n.at("slice_diameters").fail("either slice_diameters or run.periodic_slice, not both");
  f.relative_error = number_or(n, "relative_error", s.run.predicted_relative_error,
                               "the relative error of E_W and power at this fidelity, from 0 to 0.5",
                               [](double x) { return x >= 0 && x <= 0.5; });
  return f;
}

void read_optimizer(const JsonNode& o, study::Study& st) {
  o.expect_object({"algorithm", "local_algorithm", "max_evaluations", "seed", "x_tolerance_relative", "initial_designs",
                   "batch_size", "acquisition", "cost_aware", "stop_improvement"});
  auto& opt = st.optimizer;
  const auto algorithm = [](const JsonNode& a, bool surrogate_allowed) {
    const std::string name = a.is_string() ? a.raw().get<std::string>() : std::string();
    if (!(surrogate_allowed && name == "surrogate") && !study::nlopt_algorithm_known(name))
      a.fail(std::string(surrogate_allowed ? "\"surrogate\" (the default), or " : "") +
             "an NLopt algorithm name such as \"LN_BOBYQA\", \"LN_COBYLA\", \"LN_NELDERMEAD\", \"LN_SBPLX\", "
             "\"GN_DIRECT_L\", \"GN_CRS2_LM\" or \"G_MLSL_LDS\"");
    return name;
  };
  if (const auto a = o.find("algorithm")) opt.algorithm = algorithm(*a, true);
  if (const auto a = o.find("local_algorithm")) opt.local_algorithm = algorithm(*a, false);
  opt.seed = static_cast<std::uint32_t>(integer_or(o, "seed", opt.seed, "a seed from 0 to 4294967295",
                                                   [](long x) { return x >= 0 && x <= 4294967295L; }));
  opt.x_tolerance_relative = number_or(o, "x_tolerance_relative", opt.x_tolerance_relative,
                                       "a relative tolerance in (0, 1)", [](double x) { return x > 0 && x < 1; });
  const int d = st.space.surrogate_dimensions();
  if (!opt.is_surrogate()) {
    for (const char* key : {"initial_designs", "acquisition", "cost_aware", "stop_improvement"})
      if (const auto k = o.find(key)) k->fail(std::string("no ") + key + " with an NLopt algorithm (a surrogate setting)");
  }
  opt.initial_designs = static_cast<int>(integer_or(o, "initial_designs", 0, "an initial design of 2 to 1000 designs",
                                                    [](long x) { return x >= 2 && x <= 1000; }));
  const int initial = opt.initial_designs > 0 ? opt.initial_designs : 2 * (d + 1);
  opt.max_evaluations = static_cast<int>(integer_or(
      o, "max_evaluations", opt.max_evaluations,
      opt.is_surrogate() ? "an evaluation budget from the initial design's " + std::to_string(initial) +
                               " designs (2 (d + 1) for d = " + std::to_string(d) +
                               " design dimensions, or optimizer.initial_designs) to 100000"
                         : std::string("an evaluation budget from 1 to 100000"),
      [&](long x) { return x >= (opt.is_surrogate() ? initial : 1) && x <= 100000; }));
  if (opt.is_surrogate() && opt.max_evaluations < initial)  // the default budget against a larger initial design
    o.at("initial_designs").fail("an initial design no larger than the budget, " + std::to_string(opt.max_evaluations));
  opt.batch_size = static_cast<int>(integer_or(
      o, "batch_size", 1, opt.is_surrogate() ? "a batch of 1 to 256 designs" : "1 (NLopt proposes one design at a time)",
      [&](long x) { return x >= 1 && x <= (opt.is_surrogate() ? 256 : 1); }));
  if (const auto a = o.find("acquisition")) opt.acquisition = a->string({"ei", "aei", "eqi", "nei"});
  if (const auto c = o.find("cost_aware")) opt.cost_aware = c->boolean();
  opt.stop_improvement = number_or(o, "stop_improvement", opt.stop_improvement,
                                   "a fraction of the noise standard deviation from 0 (never stop early) to 1",
                                   [](double x) { return x >= 0 && x <= 1; });
}

}  // namespace

study::Study read_study(const JsonNode& n) {
  n.expect_object({"$schema", "name", "mill", "balls", "wall", "contact", "powder", "calibration", "variables", "objective",
                   "constraints", "optimizer", "sweep", "run", "fidelity", "checkpoint_interval"});
  n.check_schema_reference();
  study::Study st;
  mill::MillScene& base = st.space.base;
  const JsonNode name = n.at("name");
  if (!name.is_string() || name.raw().get<std::string>().empty()) name.fail("a non-empty study name");
  st.name = name.raw().get<std::string>();
  st.file = n.file();

  // The pot: volume and L/D, or diameter and length.
  const JsonNode m = n.at("mill");
  m.expect_object({"volume", "length_to_diameter", "diameter", "length", "fins", "rocking"});
  if (*m.one_of({"volume", "diameter"}, true) == "volume") {
    if (m.has("length")) m.at("length").fail("no \"length\" beside \"volume\" (give \"length_to_diameter\")");
    st.space.volume = m.at("volume").number("a pot volume in m^3, > 0 and <= " + std::to_string(static_cast<int>(largest_pot_volume)),
                                            [](double v) { return v > 0 && v <= largest_pot_volume; }, pot_volume_slip);
    warn_large_pot_volume(m.at("volume"), st.space.volume);
    st.space.length_to_diameter = number_or(m, "length_to_diameter", 2.0, "a length-to-diameter ratio from 0.1 to 20",
                                            [](double v) { return v >= 0.1 && v <= 20; });
  } else {
    if (m.has("length_to_diameter")) m.at("length_to_diameter").fail("no \"length_to_diameter\" beside \"diameter\"");
    const double D = m.at("diameter").number("an inner diameter in m, > 0 and <= 20", [](double v) { return v > 0 && v <= 20; },
                                             pot_length_slip);
    const double L = m.at("length").number("an inner length in m, > 0 and <= 50", [](double v) { return v > 0 && v <= 50; },
                                           pot_length_slip);
    check_pot_size(m, D, L);
    st.space.volume = std::numbers::pi / 4 * D * D * L;
    st.space.length_to_diameter = L / D;
  }
  const double D = st.space.pot_diameter();
  if (const auto f = m.find("fins")) {
    f->expect_object({"count", "width", "profile", "top_width"});
    base.pot.fins.count = static_cast<int>(f->at("count").integer("a fin count from 0 to 64", [](long v) { return v >= 0 && v <= 64; }));
    const double slot = base.pot.fins.count > 0 ? std::numbers::pi * D / base.pot.fins.count : 0;
    base.pot.fins.width = base.pot.fins.count > 0
                              ? f->at("width").number("a fin width in m, > 0 and narrower than the spacing between fins",
                                                      [slot](double v) { return v > 0 && v < slot; })
                              : number_or(*f, "width", 0.0, "a fin width in m, >= 0", [](double v) { return v >= 0; });
    read_fin_profile(*f, base.pot.fins);
  }
  if (const auto r = m.find("rocking")) base.rocking = read_rocking(*r);

  // Materials, contact law and run settings, as in a scene.
  if (const auto b = n.find("balls")) {
    b->expect_object({"density", "youngs_modulus", "poisson_ratio", "friction", "bed_porosity"});
    base.balls.density = number_or(*b, "density", base.balls.density, "a density in kg/m^3, > 0 and <= 30000",
                                   [](double v) { return v > 0 && v <= 3e4; });
    base.balls.material = read_material(*b, base.balls.material);
    base.balls.friction = read_friction(*b, base.balls.friction);
    base.balls.bed_porosity = number_or(*b, "bed_porosity", base.balls.bed_porosity, "a bed porosity from 0.2 to 0.7",
                                        [](double v) { return v >= 0.2 && v <= 0.7; });
  }
  base.wall.material = base.balls.material;
  base.wall.friction = base.balls.friction;
  if (const auto w = n.find("wall")) {
    w->expect_object({"youngs_modulus", "poisson_ratio", "friction"});
    base.wall.material = read_material(*w, base.balls.material);
    base.wall.friction = read_friction(*w, base.balls.friction);
  }
  if (const auto c = n.find("contact")) read_contact(*c, base);

  // Variables: ranges for an optimisation; fixed numbers, beside the swept ones, for a sweep.
  const std::vector<Rule> rules = {
      {"ball_diameter", "a ball diameter in m, > 0 and below D/4", [D](double x) { return x > 0 && x < D / 4; }, nullptr},
      {"fin_height", "a fin height in m, >= 0 and below D/4", [D](double x) { return x >= 0 && x < D / 4; }, nullptr},
      {"fill", "a ball filling J, > 0 and <= 0.6", [](double x) { return x > 0 && x <= 0.6; }, nullptr},
      {"speed_fraction", "a fraction of the critical speed N/Nc, > 0 and <= 1.5",
       [](double x) { return x > 0 && x <= largest_design_speed_fraction; }, speed_fraction_slip},
      {"friction", "a friction coefficient >= 0 and <= 10", [](double x) { return x >= 0 && x <= 10; }, nullptr},
      {"motion", "", nullptr, nullptr}};
  if (const auto sw = n.find("sweep")) {
    if (n.has("optimizer")) n.at("optimizer").fail("no \"optimizer\" section in a sweep study (run it with millopt sweep)");
    st.sweep = read_sweep(*sw, rules, base.rocking.has_value());
  }
  const JsonNode v = n.at("variables");
  v.expect_object({"ball_diameter", "fin_height", "fill", "speed_fraction"});
  const auto design_variable = [&](int k, Variable study::DesignSpace::*slot, double study::Design::*field) {
    const Rule& r = rules[k];
    Variable& var = st.space.*slot;
    if (st.sweep) {
      if (const SweepAxis* axis = swept(*st.sweep, r.name)) {
        if (v.has(r.name)) v.at(r.name).fail("no value here: \"" + std::string(r.name) + "\" is swept in /sweep");
        var.values = axis->values;  // for the bounds checks below
        st.fixed.*field = axis->values.front();
        return;
      }
      var.fixed = v.at(r.name).number(r.words + " (a sweep study fixes every variable it does not sweep)", r.valid, r.slip);
    } else {
      var = read_variable(v.at(r.name), r, k == 0);
    }
    if (var.fixed) st.fixed.*field = *var.fixed;
  };
  design_variable(0, &study::DesignSpace::ball_diameter, &study::Design::ball_diameter);
  design_variable(1, &study::DesignSpace::fin_height, &study::Design::fin_height);
  design_variable(2, &study::DesignSpace::fill, &study::Design::fill);
  design_variable(3, &study::DesignSpace::speed_fraction, &study::Design::speed_fraction);
  if (base.pot.fins.count > 0) {
    const double gap = std::numbers::pi * (D - 2 * largest(st.space.fin_height)) / base.pot.fins.count - base.pot.fins.width;
    if (largest(st.space.ball_diameter) >= gap)
      (v.has("ball_diameter") ? v.at("ball_diameter") : n.at("sweep"))
          .fail("ball diameters smaller than the gap between fins at the largest fin height (" + std::to_string(gap) + " m)");
  }
  base.balls.diameter = largest(st.space.ball_diameter);  // for the run settings' skin bound
  if (const auto r = n.find("run")) read_run(*r, base);
  st.explore.run = base.run;
  st.explore.relative_error = base.run.predicted_relative_error;
  if (base.run.periodic_slice_diameters > 0) {  // a slice picked by target error: in ball diameters
    st.explore.slice_diameters = base.run.periodic_slice_diameters;
    st.explore.run.periodic_slice = 0;
  }
  if (const auto f = n.find("fidelity")) {
    if (n.has("sweep")) f->fail("no \"fidelity\" section in a sweep study (its points run at the study's own run settings)");
    f->expect_object({"explore", "confirm", "confirm_designs"});
    st.explore = read_fidelity(f->at("explore"), base, "explore");
    if (const auto c = f->find("confirm")) {
      st.confirm = read_fidelity(*c, base, "confirm");
      st.confirm_designs = static_cast<int>(integer_or(*f, "confirm_designs", st.confirm_designs,
                                                       "a number of designs to confirm from 1 to 20",
                                                       [](long x) { return x >= 1 && x <= 20; }));
    } else if (f->has("confirm_designs")) {
      f->at("confirm_designs").fail("no \"confirm_designs\" without a \"confirm\" fidelity");
    }
  }

  // Powder and grinding target.
  const JsonNode p = n.at("powder");
  p.expect_object({"mass", "mass_per_volume", "initial_d50", "target_d50", "limit_ratio"});
  if (*p.one_of({"mass", "mass_per_volume"}, true) == "mass") {
    base.powder_mass = p.at("mass").number("a powder mass in kg, > 0", [](double x) { return x > 0; });
  } else {
    st.space.powder_mass_per_volume = p.at("mass_per_volume").number("a powder mass per pot volume in kg/m^3, > 0",
                                                                     [](double x) { return x > 0; });
  }
  st.grinding.initial_d50 = p.at("initial_d50").number("an initial median size D_0 in m, > 0 and < 0.1",
                                                       [](double x) { return x > 0 && x < largest_median_size; }, median_size_slip);

  // Calibration, relative to the study file.
  const std::string cal_path = resolve_input_path(n.at("calibration"), "a calibration file");
  const Calibration c = load_calibration(cal_path);
  st.relation = c.relation;
  st.calibration_illustrative = c.illustrative;
  st.calibration_file = cal_path;
  st.grinding.limit_ratio = number_or(p, "limit_ratio", c.limit_ratio, "a grinding limit ratio D_l/D_0 in [0, 1)",
                                      [](double x) { return x >= 0 && x < 1; });
  const double limit = st.grinding.limit_ratio * st.grinding.initial_d50;
  st.grinding.target_d50 = p.at("target_d50").number(
      "a target D50 in m between the grinding limit D_l = " + std::to_string(limit) + " m and D_0 = " +
          std::to_string(st.grinding.initial_d50) + " m (Eq. 12 reaches D_l only as t -> infinity)",
      [&](double x) { return x > limit && x < st.grinding.initial_d50; }, median_size_slip);
  {  // Does the calibration measure E_W as this study does? (the runner refuses a mismatch)
    const CalibrationMatch match = match_study_calibration(c, st);
    st.calibration_definition_known = match.definition_known;
    st.calibration_mismatches = match.mismatches;
    st.calibration_notes = match.notes;
  }

  // Objective, constraints, optimiser.
  if (const auto o = n.find("objective")) {
    const std::string k = o->string({"grinding_time", "specific_energy", "throughput", "pareto"});
    st.objective = k == "grinding_time" ? study::ObjectiveKind::grinding_time
                   : k == "specific_energy" ? study::ObjectiveKind::specific_energy
                   : k == "throughput"      ? study::ObjectiveKind::throughput
                                            : study::ObjectiveKind::pareto;
  }
  if (const auto c2 = n.find("constraints")) {
    c2->expect_object({"max_power", "max_ball_mass"});
    st.max_power = number_or(*c2, "max_power", 0.0, "a power limit in W, > 0", [](double x) { return x > 0; });
    st.max_ball_mass = number_or(*c2, "max_ball_mass", 0.0, "a ball-mass limit in kg, > 0", [](double x) { return x > 0; });
  }
  if (const auto o = n.find("optimizer")) read_optimizer(*o, st);
  st.checkpoint_interval = number_or(n, "checkpoint_interval", st.checkpoint_interval,
                                     "a wall time in s between two checkpoints of a running evaluation, >= 0 (0: none)",
                                     [](double x) { return x >= 0 && x <= 1e7; });
  if (st.objective == study::ObjectiveKind::pareto && !st.optimizer.is_surrogate())
    n.at("objective").fail("\"grinding_time\", \"specific_energy\" or \"throughput\" with an NLopt algorithm "
                           "(\"pareto\" needs \"algorithm\": \"surrogate\")");
  if (!st.sweep && st.space.free_names().empty() && st.space.ball_diameter_choices().size() < 2)
    v.fail("at least one variable to vary (a {\"min\", \"max\"} range, or several ball_diameter values)");
  return st;
}

study::Study load_study_file(const std::string& file) { return read_study(JsonNode::load_file(file)); }

}  // namespace millopt::io
