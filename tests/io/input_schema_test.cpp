// The input schemas (io/input_schema.h) against the loaders, so that neither changes without the
// other. On every shipped file, every test input and a few inline documents, each key, type,
// bound and choice is probed: the document is changed in one place and both the schema (through
// a small validator) and the loader judge it.
//   - an unknown key: the loader refuses it and lists the keys it knows, which must be the
//     schema's keys of that object, no more and no fewer;
//   - a key removed, a value of another type, a number on and beyond each bound the schema
//     states, a string outside its choices and each choice: when the schema refuses, the loader
//     must refuse too (a schema stricter than the loader would flag good files in an editor);
//     when the schema accepts, the loader must not refuse at that place, unless the place is in
//     `beyond_the_schema` below with the rule the schema cannot state.
// Every key of every object in each schema must be met in some document, or the test fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "io/calibration_json.h"
#include "io/input_schema.h"
#include "io/schema_validator.h"
#include "io/scene_json.h"
#include "io/study_json.h"

namespace millopt {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Places where the loader refuses values the schema accepts, with the rule the schema cannot say
// (it depends on other values or on files). Matched against the JSON path of the change.
const std::vector<std::pair<std::string, std::string>> beyond_the_schema = {
    {"/mill/fins/(height|width)$", "fins below the pot radius and narrower than their spacing"},
    {"/balls/(count|fill)$", "the charge must fit the pot"},
    {"/powder/target_d50$", "between the grinding limit and D_0"},
    {"/variables/(ball_diameter|fin_height)(/min|/max|/values/[0-9]+)?$", "below D/4, balls within the gap between fins"},
    {"/optimizer/(max_evaluations|initial_designs)$", "the surrogate's budget at least its initial design"},
    {"/run/(target_relative_error|convergence)$", "a convergence table that exists, with a rung that meets the target"},
    {"/run(/time_step)?$", "an explicit or default time step within the scene's stability limit"},
    {"/scene$", "a scene file that exists"},
};

std::set<std::string> beyond_used;  // the patterns that excused a refusal: an unused one is stale

bool beyond(const std::string& path) {
  for (const auto& [pattern, why] : beyond_the_schema)
    if (std::regex_search(path, std::regex(pattern))) {
      beyond_used.insert(pattern);
      return true;
    }
  return false;
}

// What kind of input a document is, from its keys; "" for what no user writes (a fitted
// calibration.json, a convergence table, a resolved study).
std::string kind_of(const json& doc) {
  if (!doc.is_object() || doc.contains("relation") || doc.contains("rungs")) return "";
  if (doc.contains("experiments")) return "calibration";
  if (doc.contains("variables")) return "study";
  if (doc.contains("mill") && doc.contains("balls") && doc.contains("powder")) return "scene";
  return "";
}

struct Sample {
  std::string kind, file;
  json doc;
};

std::vector<Sample> samples_in(const fs::path& dir, bool recursive) {
  std::vector<fs::path> files;
  const auto take = [&](const fs::directory_entry& e) {
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  };
  if (recursive) for (const auto& e : fs::recursive_directory_iterator(dir)) take(e);
  else for (const auto& e : fs::directory_iterator(dir)) take(e);
  std::sort(files.begin(), files.end());
  std::vector<Sample> out;
  for (const auto& f : files) {
    std::ifstream in(f);
    const json doc = json::parse(in);
    if (const std::string kind = kind_of(doc); !kind.empty()) out.push_back({kind, f.string(), doc});
  }
  return out;
}

// Documents that reach what no shipped file or test input holds (relative paths from tests/inputs).
std::vector<Sample> inline_samples() {
  const std::string here = std::string(MILLOPT_TEST_INPUTS_DIR) + "/inline.json";
  const json scene = json::parse(R"({
    "$schema": "scene.schema.json",
    "mill": {"diameter": 0.08, "length": 0.04, "fins": {"count": 0, "height": 0, "width": 0},
             "speed": {"rpm": 100}, "rocking": {"swings_per_minute": 12, "amplitude_deg": 20}},
    "balls": {"diameter": 0.008, "count": 20, "bed_porosity": 0.4, "density": 3000, "youngs_modulus": 5e7,
              "poisson_ratio": 0.25, "friction": 0.5},
    "wall": {"youngs_modulus": 5e7, "poisson_ratio": 0.25, "friction": 0.5},
    "powder": {"mass": 0.05},
    "contact": {"model": "voigt", "damping": {"restitution": 0.5}},
    "run": {"time_step": 1e-5, "settle_time": 0.05, "warmup_revolutions": 0.2, "sample_revolutions": 2, "batches_per_revolution": 4, "seed": 3,
            "threads": 1, "impact_speed": "full_once", "neighbour_skin": 0.001, "law_precision": "single",
            "collision_hold_time": 3e-5, "collision_min_normal_speed": "auto"},
    "output": {"snapshot_times": [0.1, 0.2]}})");
  json sliced = scene;
  sliced["mill"].erase("rocking");
  sliced["mill"]["length"] = 0.1;
  sliced["balls"].erase("count");
  sliced["balls"]["fill"] = 0.3;
  sliced["contact"] = {{"model", "hertz-mindlin"}, {"damping", {{"damping_ratio", 0.5}}}};
  sliced["run"]["periodic_slice"] = 0.06;
  sliced["run"]["end_correction"] = true;
  sliced["mill"]["fins"] = {{"count", 3}, {"height", 0.006}, {"width", 0.006}, {"profile", "trapezoid"}, {"top_width", 0.003}};
  json targeted = sliced;  // the run's fidelity from a convergence table
  targeted["run"] = {{"target_relative_error", 0.05},
                     {"convergence", "../../results/paper-60L-tumbling/convergence-0.8Nc/convergence.json"}};
  const json calibration = {
      {"$schema", "calibration.schema.json"}, {"form", "linear"}, {"limit_ratio", 0.1}, {"fit_limit", false},
      {"illustrative", true}, {"source", "inline test data"},
      {"experiments",
       {{{"name", "curve"}, {"scene", scene},
         {"grinding_curve", {{"time", {0, 10, 30}}, {"d50", {4e-5, 3e-5, 2e-5}}, {"time_unit", "min"}}}},
        {{"name", "stated"}, {"scene", sliced}, {"kp", {{"value", 0.01}, {"stderr", 0.001}, {"unit", "min^-0.5"}}}},
        {{"name", "third"}, {"scene", targeted}, {"kp", {{"value", 0.02}, {"unit", "s^-0.5"}}}}}}};
  const json study = json::parse(R"({
    "$schema": "study.schema.json",
    "name": "inline", "mill": {"volume": 0.0002, "length_to_diameter": 0.8, "fins": {"count": 2, "width": 0.004, "profile": "trapezoid", "top_width": 0.002}},
    "balls": {"density": 3000, "youngs_modulus": 5e7, "poisson_ratio": 0.25, "friction": 0.5, "bed_porosity": 0.4},
    "wall": {"youngs_modulus": 5e7, "poisson_ratio": 0.25, "friction": 0.5},
    "contact": {"model": "voigt", "damping": {"restitution": 0.5}},
    "powder": {"mass_per_volume": 200, "initial_d50": 4e-5, "target_d50": 1e-5, "limit_ratio": 0.1},
    "calibration": "calibration-fitted-tiny.json",
    "variables": {"ball_diameter": {"values": [0.006, 0.008]}, "fin_height": {"min": 0, "max": 0.005},
                  "fill": {"min": 0.2, "max": 0.35}, "speed_fraction": {"min": 0.6, "max": 0.9}},
    "objective": "pareto",
    "constraints": {"max_power": 100, "max_ball_mass": 10},
    "optimizer": {"algorithm": "surrogate", "local_algorithm": "LN_COBYLA", "max_evaluations": 20, "seed": 2,
                  "x_tolerance_relative": 0.01, "initial_designs": 8, "batch_size": 2, "acquisition": "ei",
                  "cost_aware": false, "stop_improvement": 0.1},
    "run": {"time_step": "auto", "settle_time": 0.05, "warmup_revolutions": 0.2, "sample_revolutions": 2,
            "batches_per_revolution": 2, "impact_speed": "normal", "neighbour_skin": 0.0005, "law_precision": "double", "collision_hold_time": "auto",
            "collision_min_normal_speed": 2e-4},
    "fidelity": {"explore": {"run": {"sample_revolutions": 2}, "slice_diameters": 8, "relative_error": 0.1},
                 "confirm": {"run": {"sample_revolutions": 4}, "relative_error": 0.05}, "confirm_designs": 2}})");
  json sized = study;
  sized["mill"] = {{"diameter", 0.08}, {"length", 0.04}, {"fins", {{"count", 0}}}};
  sized["powder"] = {{"mass", 0.05}, {"initial_d50", 4e-5}, {"target_d50", 1e-5}};
  sized["objective"] = "throughput";
  sized["optimizer"] = {{"algorithm", "LN_BOBYQA"}, {"max_evaluations", 8}, {"batch_size", 1}};
  sized.erase("fidelity");
  sized["contact"] = {{"model", "hertz-mindlin"}, {"damping", {{"damping_ratio", 1.0}}}};
  sized["variables"]["ball_diameter"] = {{"min", 0.006}, {"max", 0.008}};
  sized["checkpoint_interval"] = 60;
  return {{"scene", here, scene}, {"scene", here, sliced}, {"scene", here, targeted}, {"calibration", here, calibration},
          {"study", here, study}, {"study", here, sized}};
}

// The loader's verdict: nothing, or the InputError. Warnings on stderr are swallowed.
std::optional<io::InputError> load(const std::string& kind, const json& doc, const std::string& file) {
  std::ostringstream swallowed;
  std::streambuf* const cerr = std::cerr.rdbuf(swallowed.rdbuf());
  std::optional<io::InputError> error;
  try {
    const io::JsonNode n = io::JsonNode::parse(doc.dump(), file);
    if (kind == "scene") io::read_scene(n);
    else if (kind == "study") io::read_study(n);
    else io::read_calibration_input(n);
  } catch (const io::InputError& e) {
    error = e;
  } catch (...) {
    std::cerr.rdbuf(cerr);
    throw;
  }
  std::cerr.rdbuf(cerr);
  return error;
}

std::string message_of(const io::InputError& e) {
  const std::string what = e.what();
  const std::string lead = e.file() + ": " + (e.path().empty() ? "" : e.path() + ": ");
  return what.rfind(lead, 0) == 0 ? what.substr(lead.size()) : what;
}

class Prober {
 public:
  explicit Prober(const std::string& kind) : kind_(kind), schema_(io::input_schema(kind)), validator_(schema_) {
    declared(schema_, "#");
  }

  void probe(const Sample& s) {
    sample_ = &s;
    const std::size_t before = failures_.size();
    if (const std::string why = validator_.check(s.doc); !why.empty()) fail("the schema refuses the file: " + why);
    if (const auto e = load(kind_, s.doc, s.file)) fail(std::string("the loader refuses the file: ") + e->what());
    if (failures_.size() == before) walk(schema_, "#", json::json_pointer());
  }

  std::vector<std::string> uncovered() const {
    std::vector<std::string> out;
    for (const auto& at : declared_)
      if (!covered_.count(at)) out.push_back(at);
    return out;
  }
  const std::vector<std::string>& failures() const { return failures_; }
  int probes() const { return probes_; }

 private:
  // Every key of every closed object in the schema ("additionalProperties": false).
  void declared(const json& s, const std::string& at) {
    if (s.is_object()) {
      if (s.contains("properties") && s.value("additionalProperties", json(true)) == json(false))
        for (const auto& [k, _] : s["properties"].items()) declared_.insert(at + "/properties/" + k);
      for (const auto& [k, x] : s.items()) declared(x, at + "/" + k);
    } else if (s.is_array()) {
      for (std::size_t i = 0; i < s.size(); ++i) declared(s[i], at + "/" + std::to_string(i));
    }
  }

  static bool has_type(const json& branch, const json& v) {
    if (!branch.contains("type")) return false;
    const std::string t = branch["type"];
    return (t == "object" && v.is_object()) || (t == "array" && v.is_array()) || (t == "string" && v.is_string()) ||
           (t == "boolean" && v.is_boolean()) || (t == "number" && v.is_number()) ||
           (t == "integer" && v.is_number());
  }

  // The schema that describes v: $refs followed, and of a choice of types the branch of v's type.
  std::pair<const json*, std::string> describe(const json* s, std::string at, const json& v) const {
    for (;;) {
      if (s->contains("$ref")) {
        at = (*s)["$ref"].get<std::string>();
        s = &validator_.resolve(at);
        continue;
      }
      if (s->contains("oneOf") && !s->contains("type")) {
        const json& branches = (*s)["oneOf"];
        bool found = false;
        for (std::size_t i = 0; i < branches.size() && !found; ++i) {
          const json* b = &branches[i];
          std::string b_at = at + "/oneOf/" + std::to_string(i);
          if (b->contains("$ref")) {
            b_at = (*b)["$ref"].get<std::string>();
            b = &validator_.resolve(b_at);
          }
          if (has_type(*b, v)) {
            s = b;
            at = b_at;
            found = true;
          }
        }
        if (found) continue;
      }
      return {s, at};
    }
  }

  void walk(const json& schema, const std::string& schema_at, const json::json_pointer& where) {
    const json& v = sample_->doc.at(where);
    const auto [s, at] = describe(&schema, schema_at, v);
    probe_value(*s, at, where, v);
    if (v.is_object() && s->contains("properties")) {
      probe_object(*s, where, v);
      for (const auto& [k, x] : v.items()) {
        if (!(*s)["properties"].contains(k)) continue;
        covered_.insert(at + "/properties/" + k);
        walk((*s)["properties"][k], at + "/properties/" + k, where / k);
      }
    }
    if (v.is_array() && s->contains("items")) {
      const json& items = (*s)["items"];
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (!items.is_array()) walk(items, at + "/items", where / i);
        else if (i < items.size()) walk(items[i], at + "/items/" + std::to_string(i), where / i);
        else if (s->contains("additionalItems")) walk((*s)["additionalItems"], at + "/additionalItems", where / i);
      }
    }
  }

  void probe_object(const json& s, const json::json_pointer& where, const json& v) {
    // An unknown key: the loader's list of keys is the schema's.
    json doc = sample_->doc;
    doc[where]["__probe__"] = 1;
    const auto e = load(kind_, doc, sample_->file);
    const std::string path = where.to_string() + "/__probe__";
    ++probes_;
    if (validator_.check(doc).empty()) fail(path + ": the schema accepts an unknown key");
    if (!e || e->path() != path) {
      fail(path + ": the loader does not refuse an unknown key" + (e ? std::string(" there: ") + e->what() : std::string()));
    } else {
      const std::string m = message_of(*e), lead = "expected one of: ";
      std::set<std::string> loader_keys, schema_keys;
      std::stringstream list(m.substr(m.find(lead) == std::string::npos ? m.size() : m.find(lead) + lead.size()));
      for (std::string k; std::getline(list, k, ',');) loader_keys.insert(k.substr(k.find_first_not_of(' ')));
      for (const auto& [k, _] : s["properties"].items()) schema_keys.insert(k);
      if (loader_keys != schema_keys)
        fail(where.to_string() + ": the loader takes " + json(loader_keys).dump() + ", the schema " + json(schema_keys).dump());
    }
    // Each key removed.
    for (const auto& [k, _] : v.items()) {
      json less = sample_->doc;
      less[where].erase(k);
      judge(less, where / k, "removed");
    }
  }

  void probe_value(const json& s, const std::string& at, const json::json_pointer& where, const json& v) {
    const auto set = [&](const json& value) {
      json doc = sample_->doc;
      doc[where] = value;
      judge(doc, where, value.dump());
    };
    for (const json& other : {json(true), json("probe"), json(2.5), json::array(), json::object(), json(nullptr)})
      if (other.type() != v.type() || (other.is_number() && s.value("type", "") == "integer")) set(other);
    const bool whole = s.value("type", "") == "integer";
    const auto near = [&](double b, double sign) {
      const double step = whole ? 1.0 : 1e-6 * std::max(1.0, std::abs(b));
      return whole ? json(static_cast<long long>(b + sign * step)) : json(b + sign * step);
    };
    for (const auto& [key, sign] : {std::pair{"minimum", -1.0}, std::pair{"maximum", 1.0}, std::pair{"exclusiveMinimum", 1.0},
                                    std::pair{"exclusiveMaximum", -1.0}}) {
      if (!s.contains(key)) continue;
      const double b = s[key].get<double>();
      const json on = whole ? json(static_cast<long long>(b)) : json(b);
      set(on);
      const double outward = std::string(key).find("aximum") != std::string::npos ? 1.0 : -1.0;
      const double far = b + outward * 10 * std::max(1.0, std::abs(b));
      verify(where, at + "#" + key, key[0] == 'e' ? on : near(b, outward), whole ? json(static_cast<long long>(far)) : json(far));
      // Beyond an inclusive bound, within an exclusive one; not just above an exclusive 0, where
      // a tiny length asks the loader to count the lattice sites of a pot of tiny balls.
      if (!(b == 0 && std::string(key) == "exclusiveMinimum")) set(near(b, sign));
      if (key[0] != 'e') continue;
      set(near(b, -sign));         // beyond an exclusive bound
    }
    if (s.contains("enum")) {
      set("__probe__");
      for (const auto& choice : s["enum"]) set(choice);
    }
  }

  // Is the schema's bound the loader's? Just beyond it the loader must refuse at this place for the
  // reason it gives far beyond it (the words of the message up to any hint), not for another rule
  // that happens to be stricter there (a filling that no lattice holds).
  void verify(const json::json_pointer& where, const std::string& bound, const json& beyond, const json& far) {
    if (const auto it = bounds_.find(bound); it != bounds_.end() && it->second.empty()) return;
    const auto reason = [&](const json& value) -> std::string {
      json doc = sample_->doc;
      doc[where] = value;
      const auto e = load(kind_, doc, sample_->file);
      if (!e) return "accepted";
      if (e->path() != where.to_string()) return std::string("refused at ") + e->path();
      const std::string m = message_of(*e);
      const std::size_t from = m.find("expected ");
      return from == std::string::npos ? m : m.substr(from, m.find("; ", from) - from);
    };
    const std::string just = reason(beyond), far_off = reason(far);
    if (just == far_off && just != "accepted") bounds_[bound] = "";
    else if (!bounds_.count(bound)) bounds_[bound] = where.to_string() + " = " + beyond.dump() + ": " + just + "; at " + far.dump() + ": " + far_off;
  }

 public:
  // The schema bounds the probes could not tie to the loader's own check (empty when all were).
  std::vector<std::string> unverified_bounds() const {
    std::vector<std::string> out;
    for (const auto& [bound, why] : bounds_)
      if (!why.empty()) out.push_back(bound + " (" + why + ")");
    return out;
  }

 private:
  // The verdicts on a document changed at `where`.
  void judge(const json& doc, const json::json_pointer& where, const std::string& change) {
    const std::string at = where.to_string();
    if (!seen_.insert(std::regex_replace(at, std::regex("/[0-9]+"), "/#") + " = " + change).second) return;
    ++probes_;
    const std::string schema_says = validator_.check(doc);
    const auto loader_says = load(kind_, doc, sample_->file);
    if (!schema_says.empty() && !loader_says) {
      fail(at + " = " + change + ": the schema refuses (" + schema_says + "), the loader accepts");
      return;
    }
    if (schema_says.empty() && loader_says) {
      const std::string p = loader_says->path(), parent = at.substr(0, at.rfind('/'));
      const bool here = p == at || p.rfind(at + "/", 0) == 0 || p == parent;
      if (here && !beyond(at)) fail(at + " = " + change + ": the schema accepts, the loader refuses: " + loader_says->what());
    }
  }

  void fail(const std::string& what) { failures_.push_back(kind_ + " " + sample_->file + ": " + what); }

  std::string kind_;
  json schema_;
  testing::SchemaValidator validator_;
  const Sample* sample_ = nullptr;
  std::set<std::string> declared_, covered_, seen_;
  std::map<std::string, std::string> bounds_;  // schema bound -> "" when verified, else what the loader did
  std::vector<std::string> failures_;
  int probes_ = 0;
};

TEST(InputSchema, AgreesWithTheLoadersKeyByKeyAndBoundByBound) {
  // The inline documents first: a change is tried on the first document that has its place, and
  // theirs are small (a 20 m pot around a few balls, not around a filling of them).
  std::vector<Sample> samples = inline_samples();
  for (auto& s : samples_in(MILLOPT_STUDIES_DIR, true)) samples.push_back(std::move(s));
  for (auto& s : samples_in(MILLOPT_TEST_INPUTS_DIR, false)) samples.push_back(std::move(s));
  for (const std::string& kind : io::input_schema_kinds()) {
    Prober prober(kind);
    int documents = 0;
    for (const auto& s : samples)
      if (s.kind == kind) {
        prober.probe(s);
        ++documents;
      }
    EXPECT_GE(documents, 2) << kind;
    for (const auto& f : prober.failures()) ADD_FAILURE() << f;
    for (const auto& at : prober.uncovered()) ADD_FAILURE() << kind << ": no document holds " << at;
    for (const auto& b : prober.unverified_bounds()) ADD_FAILURE() << kind << ": the loader does not show this bound: " << b;
    std::printf("%s: %d documents, %d probes\n", kind.c_str(), documents, prober.probes());
  }
  for (const auto& [pattern, why] : beyond_the_schema)
    if (!beyond_used.count(pattern)) ADD_FAILURE() << "beyond_the_schema: " << pattern << " (" << why << ") excuses nothing: remove it";
}

TEST(InputSchema, KindsAreScenesStudiesAndCalibrations) {
  for (const std::string& kind : io::input_schema_kinds()) {
    const json s = io::input_schema(kind);
    EXPECT_EQ(s["$schema"], "http://json-schema.org/draft-07/schema#") << kind;
    EXPECT_EQ(s["additionalProperties"], false) << kind;
    EXPECT_TRUE(s["properties"].contains("$schema")) << kind;
  }
  EXPECT_THROW(io::input_schema("summary"), std::invalid_argument);
}

}  // namespace
}  // namespace millopt
