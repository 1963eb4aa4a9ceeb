#include "io/ew_definition.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/scene_json.h"

namespace millopt::io {

using nlohmann::json;

namespace {

constexpr const char* initial_size_key = "/powder/initial_d50";

// Distinct values of one key over the experiments: the value itself when they agree.
json distinct(const std::vector<json>& values) {
  json out = json::array();
  for (const auto& v : values)
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  return out.size() == 1 ? out.front() : out;
}

// The file holds the settings nested as in a scene ({"contact": {"model": ...}}); the check
// works on their JSON paths ("/contact/model"). Arrays are values, not levels.
json nested(const json& flat) {
  json out = json::object();
  for (const auto& [key, value] : flat.items()) out[json::json_pointer(key)] = value;
  return out;
}

void flatten_into(const json& n, const std::string& prefix, json& out) {
  for (const auto& [key, value] : n.items()) {
    if (value.is_object())
      flatten_into(value, prefix + "/" + key, out);
    else
      out[prefix + "/" + key] = value;
  }
}

json flattened(const json& n) {
  json out = json::object();
  flatten_into(n, "", out);
  return out;
}

bool same(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-6 * std::max(std::abs(x), std::abs(y));
  }
  return a == b;
}

}  // namespace

std::string EwDefinition::hash() const { return text_hash(must_match.dump()); }

json EwDefinition::to_json() const {
  return {{"must_match", nested(must_match)}, {"recorded", nested(recorded)}, {"hash", hash()},
          {"see", "docs/calibration.md: which settings must match the study's, and why"}};
}

EwDefinition ew_definition(const mill::MillScene& s, double initial_d50, double limit_ratio) {
  EwDefinition d;
  json& m = d.must_match;
  m["/contact/model"] = dem::contact_law_name(s.law);
  m["/contact/damping"] = s.damping_ratio;  // zeta, resolved from "critical" or a restitution
  m["/run/impact_speed"] = mill::impact_speed_name(s.run.impact_speed);
  // Its rule is part of the definition: as set, since "auto" follows each design's balls.
  if (s.run.impact_speed == mill::ImpactSpeed::full_once) {
    const auto setting = [](double v) { return v >= 0 ? json(v) : json("auto"); };
    m["/run/collision_hold_time"] = setting(s.run.collision_hold_time);
    m["/run/collision_min_normal_speed"] = setting(s.run.collision_min_normal_speed);
  }
  m["/balls/friction"] = s.balls.friction;
  m["/wall/friction"] = s.wall.friction;
  m["/balls/density"] = s.balls.density;
  m["/balls/youngs_modulus"] = s.balls.material.youngs_modulus;
  m["/balls/poisson_ratio"] = s.balls.material.poisson_ratio;
  m["/wall/youngs_modulus"] = s.wall.material.youngs_modulus;
  m["/wall/poisson_ratio"] = s.wall.material.poisson_ratio;
  if (initial_d50 > 0) m[initial_size_key] = {initial_d50, initial_d50};
  if (limit_ratio >= 0) m["/powder/limit_ratio"] = limit_ratio;
  json& r = d.recorded;
  r["/run/time_step"] = s.run.time_step_auto ? json("auto") : json(s.run.time_step);
  if (s.run.time_step_auto) r["/run/time_step_factor"] = s.run.time_step_factor;
  r["/run/law_precision"] = dem::law_precision_name(s.run.law_precision);
  r["/run/settle_time"] = s.run.settle_time;
  r["/run/warmup_revolutions"] = s.run.warmup_revolutions;
  r["/run/sample_revolutions"] = s.run.sample_revolutions;
  r["/run/periodic_slice"] = s.run.periodic_slice;
  r["/run/end_correction"] = s.run.end_correction;
  return d;
}

EwDefinition merged_definition(const std::vector<EwDefinition>& experiments) {
  EwDefinition d = experiments.front();
  double lo = 0, hi = 0;
  for (const auto& e : experiments)
    if (e.must_match.contains(initial_size_key)) {
      const double a = e.must_match[initial_size_key][0].get<double>(), b = e.must_match[initial_size_key][1].get<double>();
      lo = lo > 0 ? std::min(lo, a) : a;
      hi = std::max(hi, b);
    }
  if (lo > 0) d.must_match[initial_size_key] = {lo, hi};
  for (auto& [key, value] : d.recorded.items()) {
    std::vector<json> values;
    for (const auto& e : experiments)
      if (e.recorded.contains(key)) values.push_back(e.recorded[key]);
    value = distinct(values);
  }
  return d;
}

std::string DefinitionDifference::line(const std::string& here_name) const {
  std::ostringstream s;
  s << key << ": " << here_name << ' ' << here.dump() << ", calibration " << calibration.dump();
  if (key == initial_size_key) s << " (within a factor " << initial_size_tolerance << " of that range)";
  return s.str();
}

std::vector<DefinitionDifference> definition_differences(const EwDefinition& here, const EwDefinition& cal) {
  std::vector<DefinitionDifference> out;
  for (const auto& [key, value] : cal.must_match.items()) {
    if (!here.must_match.contains(key)) continue;
    const json& mine = here.must_match[key];
    if (key == initial_size_key) {
      const double lo = value[0].get<double>() / initial_size_tolerance, hi = value[1].get<double>() * initial_size_tolerance;
      if (mine[0].get<double>() < lo || mine[1].get<double>() > hi)
        out.push_back({key, mine[0] == mine[1] ? mine[0] : mine, value});
    } else if (!same(mine, value)) {
      out.push_back({key, mine, value});
    }
  }
  return out;
}

std::vector<DefinitionDifference> recorded_differences(const EwDefinition& here, const EwDefinition& cal) {
  std::vector<DefinitionDifference> out;
  for (const char* key : {"/run/time_step", "/run/law_precision"}) {
    if (!here.recorded.contains(key) || !cal.recorded.contains(key)) continue;
    const json &a = here.recorded[key], &b = cal.recorded[key];
    // A fixed step against "auto" is a different policy; two fixed steps are a different step.
    const bool differ = a.is_string() != b.is_string() || (a.is_string() ? a != b : !same(a, b));
    if (differ) out.push_back({key, a, b});
  }
  return out;
}

std::optional<EwDefinition> read_ew_definition(const JsonNode& root) {
  const auto d = root.find("ew_definition");
  if (!d) return std::nullopt;
  if (!d->raw().is_object()) d->fail("an object: must_match, recorded, hash");
  EwDefinition def;
  const JsonNode m = d->at("must_match");
  if (!m.raw().is_object()) m.fail("an object of settings that the study must match");
  def.must_match = flattened(m.raw());
  if (const auto r = d->find("recorded")) {
    if (!r->raw().is_object()) r->fail("an object of recorded settings");
    def.recorded = flattened(r->raw());
  }
  if (def.must_match.contains(initial_size_key)) {
    const JsonNode range = m.at("powder").at("initial_d50");
    const auto& v = range.raw();
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() || !(v[0].get<double>() > 0) ||
        v[1].get<double>() < v[0].get<double>())
      range.fail("a range [min, max] of initial median sizes in m, 0 < min <= max");
  }
  // The hash is of the settings as written: a hand-edited setting that left the hash behind is
  // refused, so that the hash names what the calibration measured.
  const JsonNode h = d->at("hash");
  if (!h.is_string() || h.raw().get<std::string>() != def.hash())
    h.fail("the hash of must_match (" + def.hash() + "): the settings were changed after the calibration was made");
  return def;
}

}  // namespace millopt::io
