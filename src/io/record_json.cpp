#include "io/record_json.h"

#include <cmath>

#include "mill/impact_ledger.h"

namespace millopt::study {

using nlohmann::json;

namespace {

// NaN as null, both ways.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_at(const json& j, const char* key, double fallback = NAN) {
  const auto it = j.find(key);
  return it == j.end() || it->is_null() ? fallback : it->get<double>();
}
// interval_json's null ends read back as +inf; absent (older journals): NaN.
std::array<double, 2> interval_at(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_array() || it->size() != 2) return {NAN, NAN};
  const auto end = [](const json& e) { return e.is_null() ? INFINITY : e.get<double>(); };
  return {end((*it)[0]), end((*it)[1])};
}
template <class T>
T value_at(const json& j, const char* key, T fallback) {
  const auto it = j.find(key);
  return it == j.end() || it->is_null() ? fallback : it->get<T>();
}

Status status_of(const std::string& s) {
  if (s == "ok") return Status::ok;
  if (s == "no_prediction") return Status::no_prediction;
  return Status::failed;
}

}  // namespace

json interval_json(const std::array<double, 2>& v) { return json::array({number(v[0]), number(v[1])}); }

void to_json(json& j, const Design& d) {
  j = {{"ball_diameter", d.ball_diameter}, {"fin_height", d.fin_height}, {"fill", d.fill},
       {"speed_fraction", d.speed_fraction}};
}

void from_json(const json& j, Design& d) {
  d.ball_diameter = j.at("ball_diameter").get<double>();
  d.fin_height = j.at("fin_height").get<double>();
  d.fill = j.at("fill").get<double>();
  d.speed_fraction = j.at("speed_fraction").get<double>();
}

void to_json(json& j, const Record& r) {
  j = json::object();
  j["index"] = r.index;
  j["design"] = r.design;
  if (std::isfinite(r.ball_diameter_choice)) j["ball_diameter_choice"] = r.ball_diameter_choice;
  if (!r.x.empty() || std::isfinite(r.ball_diameter_choice)) j["x"] = r.x;
  if (!r.point.empty()) {
    json p = json::object();
    for (const auto& c : r.point) p[c.variable] = c.label.empty() ? json(c.value) : json(c.label);
    j["point"] = p;
  }
  const auto& pr = r.proposal;
  j["proposal"] = {{"source", pr.source}, {"proposed_from", pr.proposed_from}, {"pending", pr.pending},
                   {"acquisition", number(pr.acquisition)}, {"predicted_objective", number(pr.predicted_objective)},
                   {"predicted_log_sd", number(pr.predicted_sd)}, {"predicted_work", number(pr.predicted_work)}};
  j["fidelity"] = r.fidelity;
  j["fidelity_relative_error"] = r.fidelity_relative_error;
  j["periodic_slice"] = r.periodic_slice;
  j["seed"] = r.seed;
  j["threads"] = r.threads;
  j.update({{"balls", r.balls}, {"pot_diameter", r.pot_diameter}, {"pot_length", r.pot_length},
            {"critical_speed_rpm", r.critical_speed_rpm}, {"ball_mass", r.ball_mass}, {"friction", r.friction},
            {"rocking", r.rocking}, {"time_step", number(r.time_step)}, {"stability_limit", number(r.stability_limit)},
            {"steps_per_contact", number(r.steps_per_contact)}});
  j["status"] = status_name(r.status);
  if (!r.reason.empty()) j["reason"] = r.reason;
  j["feasible"] = r.feasible;
  if (const auto& m = r.measured) {
    j.update({{"specific_impact_energy", m->specific_impact_energy.mean},
              {"specific_impact_energy_stderr", m->specific_impact_energy.stderr_},
              {"specific_impact_energy_normal", m->specific_impact_energy_normal.mean},
              {"specific_impact_energy_normal_stderr", m->specific_impact_energy_normal.stderr_},
              {"specific_impact_energy_full", m->specific_impact_energy_full.mean},
              {"specific_impact_energy_full_stderr", m->specific_impact_energy_full.stderr_},
              {"power", m->power.mean}, {"power_stderr", m->power.stderr_}, {"swing_power", m->swing_power},
              {"powder_mass", m->powder_mass}, {"sampled_time", m->sampled_time}, {"batches", m->batches},
              {"steps", m->steps}, {"simulated_balls", m->simulated_balls}, {"max_overlap_ratio", m->max_overlap_ratio},
              {"energy_balance_relative_error", m->energy_balance_relative_error}, {"warnings", m->warnings},
              {"collision_rate_total", m->collision_rate_total}});
    // Not for records read from journals written before these were recorded.
    for (const auto& [key, e] : {std::pair{"specific_impact_energy_full_once", &m->specific_impact_energy_full_once},
                                 std::pair{"specific_dissipation_normal", &m->specific_dissipation_normal}})
      if (std::isfinite(e->mean)) {
        j[key] = e->mean;
        j[std::string(key) + "_stderr"] = number(e->stderr_);
      }
    json rate = json::object();
    for (int k = 0; k < dem::contact_kind_count; ++k)
      rate[dem::contact_kind_name(static_cast<dem::ContactKind>(k))] = m->collision_rate[k];
    j["collision_rate"] = rate;
    j["collision_spectrum"] = {{"lower_edge_J", m->spectrum_lower_edge}, {"rate_per_s", m->spectrum_rate},
                               {"bins_per_decade", mill::SpectrumBins::per_decade}};
  }
  if (const auto& p = r.predicted) {
    j.update({{"kp", p->kp}, {"kp_stderr", p->kp_stderr}, {"grinding_time", p->grinding_time},
              {"grinding_time_stderr", p->grinding_time_stderr}, {"specific_energy", p->specific_energy},
              {"throughput", p->throughput}, {"objective", p->objective},
              {"objective_log_noise", p->objective_log_noise}, {"extrapolated", p->extrapolated}});
    if (std::isfinite(p->grinding_time_mean95[0])) {  // not for records read from older journals
      j["grinding_time_mean95"] = interval_json(p->grinding_time_mean95);
      j["grinding_time_new_mill95"] = interval_json(p->grinding_time_new_mill95);
    }
  }
  j["wall_time"] = r.wall_time;
  j["build"] = r.build;
}

void from_json(const json& j, Record& r) {
  r = Record{};
  r.index = j.at("index").get<int>();
  r.design = j.at("design").get<Design>();
  r.ball_diameter_choice = number_at(j, "ball_diameter_choice");
  r.x = value_at<std::vector<double>>(j, "x", {});
  if (const auto p = j.find("point"); p != j.end())
    for (const auto& [k, v] : p->items())
      r.point.push_back(v.is_string() ? SweepCoordinate{k, v.get<std::string>() == "rocking" ? 1.0 : 0.0, v.get<std::string>()}
                                      : SweepCoordinate{k, v.get<double>(), ""});
  if (const auto p = j.find("proposal"); p != j.end()) {
    r.proposal.source = value_at<std::string>(*p, "source", "");
    r.proposal.proposed_from = value_at<int>(*p, "proposed_from", 0);
    r.proposal.pending = value_at<std::vector<int>>(*p, "pending", {});
    r.proposal.acquisition = number_at(*p, "acquisition");
    r.proposal.predicted_objective = number_at(*p, "predicted_objective");
    r.proposal.predicted_sd = number_at(*p, "predicted_log_sd");
    r.proposal.predicted_work = number_at(*p, "predicted_work");
  }
  r.fidelity = value_at<std::string>(j, "fidelity", "study");
  r.fidelity_relative_error = number_at(j, "fidelity_relative_error", 0.0);
  r.periodic_slice = number_at(j, "periodic_slice", 0.0);
  r.seed = value_at<std::uint32_t>(j, "seed", 0);
  r.threads = value_at<int>(j, "threads", 0);
  r.balls = value_at<int>(j, "balls", 0);
  r.pot_diameter = number_at(j, "pot_diameter", 0.0);
  r.pot_length = number_at(j, "pot_length", 0.0);
  r.critical_speed_rpm = number_at(j, "critical_speed_rpm", 0.0);
  r.ball_mass = number_at(j, "ball_mass", 0.0);
  r.friction = number_at(j, "friction", 0.0);
  r.rocking = value_at<bool>(j, "rocking", false);
  r.time_step = number_at(j, "time_step");
  r.stability_limit = number_at(j, "stability_limit");
  r.steps_per_contact = number_at(j, "steps_per_contact");
  r.status = status_of(j.at("status").get<std::string>());
  r.reason = value_at<std::string>(j, "reason", "");
  r.feasible = value_at<bool>(j, "feasible", false);
  if (j.contains("specific_impact_energy") && !j["specific_impact_energy"].is_null()) {
    Measurement m;
    m.specific_impact_energy = {number_at(j, "specific_impact_energy"), number_at(j, "specific_impact_energy_stderr", 0.0)};
    m.specific_impact_energy_normal = {number_at(j, "specific_impact_energy_normal"),
                                       number_at(j, "specific_impact_energy_normal_stderr", 0.0)};
    m.specific_impact_energy_full = {number_at(j, "specific_impact_energy_full"),
                                     number_at(j, "specific_impact_energy_full_stderr", 0.0)};
    m.specific_impact_energy_full_once = {number_at(j, "specific_impact_energy_full_once"),
                                          number_at(j, "specific_impact_energy_full_once_stderr")};
    m.specific_dissipation_normal = {number_at(j, "specific_dissipation_normal"),
                                     number_at(j, "specific_dissipation_normal_stderr")};
    m.power = {number_at(j, "power"), number_at(j, "power_stderr", 0.0)};
    m.swing_power = number_at(j, "swing_power", 0.0);
    m.powder_mass = number_at(j, "powder_mass", 0.0);
    m.sampled_time = number_at(j, "sampled_time", 0.0);
    m.batches = value_at<int>(j, "batches", 0);
    m.steps = value_at<long>(j, "steps", 0);
    m.simulated_balls = value_at<int>(j, "simulated_balls", r.balls);
    m.max_overlap_ratio = number_at(j, "max_overlap_ratio", 0.0);
    m.energy_balance_relative_error = number_at(j, "energy_balance_relative_error", 0.0);
    m.warnings = value_at<std::vector<std::string>>(j, "warnings", {});
    m.collision_rate_total = number_at(j, "collision_rate_total", 0.0);
    if (const auto c = j.find("collision_rate"); c != j.end())
      for (int k = 0; k < dem::contact_kind_count; ++k)
        m.collision_rate[k] = number_at(*c, dem::contact_kind_name(static_cast<dem::ContactKind>(k)), 0.0);
    if (const auto s = j.find("collision_spectrum"); s != j.end()) {
      m.spectrum_lower_edge = value_at<std::vector<double>>(*s, "lower_edge_J", {});
      m.spectrum_rate = value_at<std::vector<double>>(*s, "rate_per_s", {});
    }
    r.measured = m;
  }
  if (r.status == Status::ok) {
    Prediction p;
    p.kp = number_at(j, "kp");
    p.kp_stderr = number_at(j, "kp_stderr", 0.0);
    p.grinding_time = number_at(j, "grinding_time");
    p.grinding_time_stderr = number_at(j, "grinding_time_stderr", 0.0);
    p.grinding_time_mean95 = interval_at(j, "grinding_time_mean95");
    p.grinding_time_new_mill95 = interval_at(j, "grinding_time_new_mill95");
    p.specific_energy = number_at(j, "specific_energy");
    p.throughput = number_at(j, "throughput");
    p.objective = number_at(j, "objective");
    // Journals before the field: the time's relative error (it then includes the calibration's).
    p.objective_log_noise = number_at(j, "objective_log_noise", p.grinding_time > 0 ? p.grinding_time_stderr / p.grinding_time : 0.0);
    p.extrapolated = value_at<bool>(j, "extrapolated", false);
    r.predicted = p;
  }
  r.wall_time = number_at(j, "wall_time", 0.0);
  r.build = value_at<std::string>(j, "build", "");
}

}  // namespace millopt::study
