#include "io/convergence_json.h"

#include <string>

#include "io/scene_json.h"

namespace millopt::io {

nlohmann::json rungs_json(const std::vector<mill::Rung>& rungs) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& g : rungs)
    a.push_back({{"axis", g.axis}, {"time_step", g.time_step}, {"time_step_factor", g.time_step_factor},
                 {"warmup_revolutions", g.warmup_revolutions}, {"sample_revolutions", g.sample_revolutions},
                 {"specific_impact_energy", g.specific_impact_energy.mean},
                 {"specific_impact_energy_stderr", g.specific_impact_energy.stderr_}, {"power", g.power.mean},
                 {"power_stderr", g.power.stderr_}, {"wall_time", g.wall_time}, {"energy_deviation", g.energy_deviation},
                 {"power_deviation", g.power_deviation}, {"energy_relative_error", g.energy_relative_error},
                 {"power_relative_error", g.power_relative_error}, {"reference", g.reference},
                 {"periodic_slice", g.periodic_slice}, {"law_precision", dem::law_precision_name(g.law_precision)}});
  return a;
}

std::vector<mill::Rung> read_rungs(const JsonNode& rungs) {
  std::vector<mill::Rung> out;
  for (const JsonNode& g : rungs.elements()) try {
    const auto& j = g.raw();
    mill::Rung rung;
    rung.axis = j.at("axis").get<std::string>();
    rung.time_step = j.at("time_step").get<double>();
    rung.time_step_factor = j.at("time_step_factor").get<double>();
    rung.warmup_revolutions = j.at("warmup_revolutions").get<int>();
    rung.sample_revolutions = j.at("sample_revolutions").get<int>();
    rung.specific_impact_energy = {j.at("specific_impact_energy").get<double>(), j.at("specific_impact_energy_stderr").get<double>()};
    rung.power = {j.at("power").get<double>(), j.at("power_stderr").get<double>()};
    rung.wall_time = j.at("wall_time").get<double>();
    rung.energy_deviation = j.at("energy_deviation").get<double>();
    rung.power_deviation = j.at("power_deviation").get<double>();
    rung.energy_relative_error = j.at("energy_relative_error").get<double>();
    rung.power_relative_error = j.at("power_relative_error").get<double>();
    rung.reference = j.at("reference").get<bool>();
    rung.periodic_slice = j.value("periodic_slice", 0.0);  // tables written before the slice axis have none
    // Tables written before the precision axis ran the law in double.
    if (const auto lp = g.find("law_precision")) rung.law_precision = read_law_precision(*lp);
    out.push_back(rung);
  } catch (const nlohmann::json::exception& e) {
    g.fail(std::string("a rung as millopt convergence writes it (") + e.what() + ")");
  }
  return out;
}

}  // namespace millopt::io
