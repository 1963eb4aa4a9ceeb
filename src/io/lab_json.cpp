#include "io/lab_json.h"

#include <memory>

#include "io/scene_json.h"

namespace millopt::io {

using nlohmann::json;

namespace {

std::vector<double> positive_list(const JsonNode& n, const std::string& words, const std::function<bool(double)>& valid) {
  std::vector<double> out;
  const auto items = n.elements();
  if (items.empty()) n.fail("a non-empty list of " + words);
  for (const auto& x : items) out.push_back(x.number(words, valid));
  return out;
}

}  // namespace

LabMill load_lab(const std::string& file) { return read_lab(JsonNode::load_file(file)); }

LabMill read_lab(const JsonNode& root) {
  root.expect_object({"mill", "ball_diameters", "speed_fractions", "fills", "powder_mass", "run", "plan_run"});
  LabMill lab;
  lab.file = root.file();
  const JsonNode m = root.at("mill");
  m.expect_object({"diameter", "length", "fins", "rocking"});
  lab.mill = m.raw();
  lab.ball_diameters = positive_list(root.at("ball_diameters"), "ball diameters in m, > 0 and below 0.2",
                                     [](double v) { return v > 0 && v < 0.2; });
  lab.speed_fractions = positive_list(root.at("speed_fractions"), "fractions of the critical speed N/Nc, > 0 and <= 1.5",
                                      [](double v) { return v > 0 && v <= 1.5; });
  lab.fills = positive_list(root.at("fills"), "ball fillings J, > 0 and <= 0.6", [](double v) { return v > 0 && v <= 0.6; });
  const JsonNode p = root.at("powder_mass");
  p.expect_object({"min", "max"});
  lab.powder_min = p.at("min").number("a powder mass in kg, > 0", [](double v) { return v > 0; });
  lab.powder_max = p.at("max").number("a powder mass in kg, at least min", [&](double v) { return v >= lab.powder_min; });
  lab.run = json::object();
  if (const auto r = root.find("run")) {
    if (!r->raw().is_object()) r->fail("an object of run settings, as in a scene");
    lab.run = r->raw();
  }
  if (const auto r = root.find("plan_run")) {
    if (!r->raw().is_object()) r->fail("an object of run settings, as in a scene");
    lab.plan_run = lab.run;
    lab.plan_run.update(r->raw());
  } else {
    lab.plan_run = lab.run;
    lab.plan_run["warmup_revolutions"] = 0.5;
    lab.plan_run["sample_revolutions"] = 2;
  }
  // Every condition must make a valid scene: check the extremes now, with the file's name.
  const mill::MillScene base;
  for (double d : lab.ball_diameters)
    for (double j : lab.fills) lab_scene(lab, base, d, lab.speed_fractions.front(), j, lab.powder_max, true);
  return lab;
}

json lab_scene_json(const LabMill& lab, const mill::MillScene& base, double d, double speed, double fill, double powder,
                    bool plan) {
  // The study's materials, contact law and impact speed, in a scene's own keys.
  json s = scene_to_json(base);
  json mill = lab.mill;
  mill["speed"] = {{"fraction_of_critical", speed}};
  s["mill"] = mill;
  s["balls"].erase("count");
  s["balls"]["diameter"] = d;
  s["balls"]["fill"] = fill;
  s["powder"] = {{"mass", powder}};
  json run = plan ? lab.plan_run : lab.run;
  run["impact_speed"] = mill::impact_speed_name(base.run.impact_speed);
  for (const char* key : {"collision_hold_time", "collision_min_normal_speed"})
    if (s["run"].contains(key) && !run.contains(key)) run[key] = s["run"][key];
  if (!run.contains("time_step")) run["time_step"] = "auto";
  if (!run.contains("law_precision")) run["law_precision"] = dem::law_precision_name(base.run.law_precision);
  s["run"] = run;
  s.erase("output");
  return s;
}

mill::MillScene lab_scene(const LabMill& lab, const mill::MillScene& base, double d, double speed, double fill, double powder,
                          bool plan) {
  const auto doc = std::make_shared<const json>(lab_scene_json(lab, base, d, speed, fill, powder, plan));
  return read_scene(JsonNode(doc, doc.get(), lab.file, ""));
}

}  // namespace millopt::io
