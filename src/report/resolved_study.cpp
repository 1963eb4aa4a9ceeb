#include "report/resolved_study.h"

#include <filesystem>

#include "io/calibration_json.h"
#include "io/json_node.h"

namespace millopt::report {

using nlohmann::json;

namespace {

study::Variable variable_of(const json& v) {
  study::Variable out;
  if (v.is_number()) out.fixed = v.get<double>();
  else if (v.contains("values")) out.values = v["values"].get<std::vector<double>>();
  else {
    out.min = v.at("min").get<double>();
    out.max = v.at("max").get<double>();
  }
  return out;
}

}  // namespace

study::Study study_of_resolved(const json& resolved) {
  study::Study st;
  const json& r = resolved.at("resolved");
  st.name = resolved.contains("input") ? resolved["input"].value("name", std::string()) : std::string();
  if (r.contains("variables")) {
    const json& v = r.at("variables");
    st.space.ball_diameter = variable_of(v.at("ball_diameter"));
    st.space.fin_height = variable_of(v.at("fin_height"));
    st.space.fill = variable_of(v.at("fill"));
    st.space.speed_fraction = variable_of(v.at("speed_fraction"));
  } else if (r.contains("fixed")) {  // a sweep: every design variable fixed, no model
    const json& f = r.at("fixed");
    st.space.ball_diameter.fixed = f.at("ball_diameter").get<double>();
    st.space.fin_height.fixed = f.at("fin_height").get<double>();
    st.space.fill.fixed = f.at("fill").get<double>();
    st.space.speed_fraction.fixed = f.at("speed_fraction").get<double>();
  }
  const std::string objective = r.value("objective", std::string("grinding_time"));
  st.objective = objective == "specific_energy" ? study::ObjectiveKind::specific_energy
                 : objective == "throughput"    ? study::ObjectiveKind::throughput
                 : objective == "pareto"        ? study::ObjectiveKind::pareto
                                                : study::ObjectiveKind::grinding_time;
  st.max_power = r.value("max_power", 0.0);
  st.max_ball_mass = r.value("max_ball_mass", 0.0);
  if (r.contains("optimizer")) st.optimizer.seed = r["optimizer"].value("seed", 1u);
  if (r.contains("explore")) st.explore.name = r["explore"].value("name", std::string("explore"));
  if (r.contains("confirm")) {
    st.confirm = study::Fidelity{};
    st.confirm->name = r["confirm"].value("name", std::string("confirm"));
  }
  st.confirm_designs = r.value("confirm_designs", 0);
  if (r.contains("grinding")) {
    const json& g = r["grinding"];
    st.grinding = {g.value("initial_d50", 0.0), g.value("target_d50", 0.0), g.value("limit_ratio", 0.135)};
  }
  if (r.contains("calibration")) {
    const json& c = r["calibration"];
    st.calibration_illustrative = c.value("illustrative", false);
    st.calibration_file = c.value("file", std::string());
    if (c.contains("relation")) {
      const json doc = {{"relation", c["relation"]}, {"limit_ratio", st.grinding.limit_ratio},
                        {"illustrative", st.calibration_illustrative}};
      st.relation = io::read_calibration(io::JsonNode::parse(doc.dump(), "study.resolved.json: resolved.calibration")).relation;
    }
  }
  return st;
}

bool friction_swept(const json& resolved) {
  if (!resolved.contains("resolved") || !resolved["resolved"].contains("sweep")) return false;
  for (const auto& axis : resolved["resolved"]["sweep"])
    if (axis.value("variable", std::string()) == "friction") return true;
  return false;
}

std::string find_calibration_file(const std::string& file, const std::string& dir) {
  namespace fs = std::filesystem;
  if (file.empty()) return "";
  if (fs::path(file).is_absolute()) return fs::exists(file) ? file : "";
  std::error_code ec;
  for (fs::path start : {fs::current_path(ec), fs::absolute(dir, ec)})
    for (fs::path p = start.lexically_normal(); !p.empty(); p = p.parent_path()) {
      if (fs::exists(p / file, ec)) return (p / file).lexically_normal().string();
      if (p == p.root_path()) break;
    }
  return "";
}

std::string study_name(const json& resolved, const std::string& dir) {
  const std::string name = resolved.contains("input") ? resolved["input"].value("name", std::string()) : std::string();
  if (!name.empty()) return name;
  std::filesystem::path p = std::filesystem::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "DIR/"
  return p.filename().string();
}

}  // namespace millopt::report
