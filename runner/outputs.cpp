#include "outputs.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "io/calibration_json.h"
#include "io/record_json.h"
#include "io/summary_json.h"
#include "optimizer/recommendation.h"
#include "report/charts.h"
#include "report/decision.h"

namespace millopt::runner {

using nlohmann::json;

namespace {

std::vector<study::Record> by_index(std::vector<study::Record> r) {
  std::sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  return r;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

json ranked_json(const report::Standing& d, const study::Record& r) {
  return {{"index", d.index}, {"design", r.design}, {"fidelity", r.fidelity}, {"objective", d.objective},
          {"interval95", {d.lower95, d.upper95}}, {"log_sd", d.log_sd}, {"log_difference", d.log_difference},
          {"log_difference_sd", d.log_difference_sd}, {"distinguishable", d.distinguishable},
          {"grinding_time", r.predicted->grinding_time}, {"grinding_time_stderr", r.predicted->grinding_time_stderr},
          {"grinding_time_mean95", study::interval_json(r.predicted->grinding_time_mean95)},
          {"grinding_time_new_mill95", study::interval_json(r.predicted->grinding_time_new_mill95)},
          {"specific_energy", r.predicted->specific_energy}, {"throughput", r.predicted->throughput},
          {"power", r.measured->power.mean}, {"ball_mass", r.ball_mass}, {"extrapolated", r.predicted->extrapolated}};
}

}  // namespace

std::string evaluations_csv(const std::vector<study::Record>& unsorted, const std::vector<std::string>& leading) {
  std::ostringstream c;
  c.precision(10);
  c << "index,status";
  for (const auto& k : leading) c << ",sweep_" << k;
  c << ",ball_diameter_m,fin_height_m,fill,speed_fraction,friction,rocking,balls,time_step_s,"
       "specific_impact_energy_J_per_kg_s,specific_impact_energy_stderr,power_W,power_stderr,kp_per_root_s,kp_stderr,"
       "grinding_time_s,grinding_time_stderr,specific_energy_kWh_per_t,throughput_kg_per_h,collision_rate_per_s,"
       "feasible,wall_time_s,fidelity,periodic_slice_m,threads,grinding_time_mean95_low_s,grinding_time_mean95_high_s,"
       "grinding_time_new_mill95_low_s,grinding_time_new_mill95_high_s,"
       "specific_impact_energy_normal,specific_impact_energy_normal_stderr,specific_impact_energy_full,"
       "specific_impact_energy_full_stderr,specific_impact_energy_full_once,specific_impact_energy_full_once_stderr,"
       "specific_dissipation_normal,specific_dissipation_normal_stderr\n";
  for (const auto& r : by_index(unsorted)) {
    c << r.index << ',' << study::status_name(r.status);
    for (const auto& k : leading) {
      std::string v;
      for (const auto& p : r.point)
        if (p.variable == k) v = p.label.empty() ? num(p.value) : p.label;
      c << ',' << v;
    }
    const auto& d = r.design;
    c << ',' << num(d.ball_diameter) << ',' << num(d.fin_height) << ',' << num(d.fill) << ',' << num(d.speed_fraction) << ','
      << num(r.friction) << ',' << (r.rocking ? "true" : "false") << ',' << r.balls << ',' << num(r.time_step);
    const auto& m = r.measured;
    const auto& p = r.predicted;
    c << ',' << (m ? num(m->specific_impact_energy.mean) : "") << ',' << (m ? num(m->specific_impact_energy.stderr_) : "")
      << ',' << (m ? num(m->power.mean) : "") << ',' << (m ? num(m->power.stderr_) : "") << ',' << (p ? num(p->kp) : "")
      << ',' << (p ? num(p->kp_stderr) : "") << ',' << (p ? num(p->grinding_time) : "") << ','
      << (p ? num(p->grinding_time_stderr) : "") << ',' << (p ? num(p->specific_energy) : "") << ','
      << (p ? num(p->throughput) : "") << ',' << (m ? num(m->collision_rate_total) : "") << ','
      << (r.feasible ? "true" : "false") << ',' << num(r.wall_time) << ',' << r.fidelity << ',' << num(r.periodic_slice) << ','
      << r.threads;
    // An unbounded end reads as "inf" (num() leaves unknowns empty).
    const auto end = [](double x) { return std::isinf(x) ? std::string("inf") : num(x); };
    for (const auto* v : {p ? &p->grinding_time_mean95 : nullptr, p ? &p->grinding_time_new_mill95 : nullptr})
      c << ',' << (v ? end((*v)[0]) : "") << ',' << (v ? end((*v)[1]) : "");
    // Every E_W definition and the normal dissipation [J/(kg s)], whatever the study's.
    for (const auto* e : {m ? &m->specific_impact_energy_normal : nullptr, m ? &m->specific_impact_energy_full : nullptr,
                          m ? &m->specific_impact_energy_full_once : nullptr, m ? &m->specific_dissipation_normal : nullptr})
      c << ',' << (e ? num(e->mean) : "") << ',' << (e ? num(e->stderr_) : "");
    c << '\n';
  }
  return c.str();
}

json best_json(const study::Study& st, const std::vector<study::Record>& unsorted, bool complete) {
  const std::vector<study::Record> records = by_index(unsorted);
  std::map<int, const study::Record*> at;
  for (const auto& r : records) at[r.index] = &r;
  std::vector<study::Record> explored, confirmed;
  for (const auto& r : records) (r.proposal.source == "confirm" ? confirmed : explored).push_back(r);
  json best = {{"study", st.name}, {"objective_kind", study::objective_name(st.objective)},
               {"objective_unit", study::objective_unit(st.objective)}, {"complete", complete},
               {"evaluations", records.size()}, {"calibration_illustrative", st.calibration_illustrative},
               {"provenance", io::provenance_json(st.space.base.run.threads, st.optimizer.seed)}};
  if (!st.calibration_mismatches.empty())
    best["calibration_mismatch"] = io::calibration_mismatch_note(st.calibration_file, st.calibration_mismatches);

  // The exploration's view (a Gaussian process over its records) and the answer: the best
  // confirmed design where the study confirms, else the exploration's (report/decision.h).
  const report::Decision decision = report::decide(st, records);
  const optimizer::Recommendation& rec = decision.exploration;
  json ranking = json::array(), per_size = json::object(), top = json::array();
  for (const auto& d : rec.ranking) {
    const study::Record& r = *at.at(d.index);
    if (ranking.size() < 10) ranking.push_back(ranked_json(report::standing_of(d), r));
    const std::string size = std::to_string(r.design.ball_diameter);
    if (!per_size.contains(size)) per_size[size] = r;
    if (top.size() < 5) top.push_back(r);
  }
  best["exploration"] = {{"records", explored.size()}, {"fidelity", st.explore.name}, {"ranking", ranking},
                         {"basis", "posterior mean of a Gaussian process of ln(objective) over the exploration's records"}};
  best["best_per_ball_diameter"] = per_size;
  best["top_designs"] = top;
  if (!confirmed.empty()) {
    json list = json::array();  // the competing ones, best first
    if (decision.confirmed)
      for (const auto& s : decision.ranking) list.push_back(*at.at(s.index));
    best["confirmed"] = list;
  }
  if (decision.found()) {
    const study::Record& answer = *at.at(decision.recommended.index);
    json recommended = ranked_json(decision.recommended, answer);
    recommended["basis"] = decision.basis;
    json same = json::array();
    for (const auto& s : decision.indistinguishable()) same.push_back(ranked_json(s, *at.at(s.index)));
    recommended["indistinguishable"] = same;
    if (decision.confirmed && rec.found)
      recommended["exploration_choice"] = {{"index", rec.best()->index}, {"design", at.at(rec.best()->index)->design},
                                           {"objective", rec.best()->objective}};
    best.update(json(answer));  // the recommended record's own fields, flat, as before
    best["recommended"] = recommended;
  }
  if (st.objective == study::ObjectiveKind::pareto) {
    json front = json::array();
    for (int i : optimizer::pareto_front(explored)) front.push_back(*at.at(i));
    best["pareto_front"] = front;
  }
  return best;
}

std::string optimisation_summary(const study::Study& st, const json& best, bool complete) {
  std::ostringstream md;
  md << "# Optimisation: " << st.name << "\n\n";
  if (st.calibration_illustrative)
    md << "**The calibration is ILLUSTRATIVE (not measured): grinding times only show how the tool works.**\n\n";
  if (!st.calibration_mismatches.empty())
    md << "**" << io::calibration_mismatch_note(st.calibration_file, st.calibration_mismatches) << "**\n\n";
  if (!complete) md << "**Partial: the study was interrupted; resume it with --resume.**\n\n";
  md << "Objective: " << study::objective_name(st.objective) << " [" << study::objective_unit(st.objective)
     << "]; evaluations: " << best["evaluations"] << ".\n\n";
  if (best.contains("recommended")) {
    const json& r = best["recommended"];
    char line[600];
    std::snprintf(line, sizeof line,
                  "**Recommended:** ball %.1f mm, fin %.1f mm, J %.3f, N/Nc %.3f: objective %.4g %s (95 %% interval %.4g-%.4g), "
                  "grinding time %.3g h, specific energy %.3g kWh/t, power %.3g W, ball mass %.3g kg (%s).\n\n",
                  r["design"]["ball_diameter"].get<double>() * 1e3, r["design"]["fin_height"].get<double>() * 1e3,
                  r["design"]["fill"].get<double>(), r["design"]["speed_fraction"].get<double>(), r["objective"].get<double>(),
                  study::objective_unit(st.objective), r["interval95"][0].get<double>(), r["interval95"][1].get<double>(),
                  r["grinding_time"].get<double>() / 3600, r["specific_energy"].get<double>(), r["power"].get<double>(),
                  r["ball_mass"].get<double>(), r["basis"].get<std::string>().c_str());
    md << line;
    md << r["indistinguishable"].size() << " other design(s) cannot be told apart from it (within 2 standard deviations).\n\n";
  }
  md << "## Exploration ranking (posterior mean)\n\n| rank | record | ball [mm] | fin [mm] | J | N/Nc | objective [" << study::objective_unit(st.objective)
     << "] | 95 % interval | grinding time [h] | specific energy [kWh/t] | power [W] | throughput [kg/h] | differs from the best |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int rank = 1;
  for (const auto& r : best["exploration"]["ranking"]) {
    char row[500];
    const bool first = rank == 1;
    std::snprintf(row, sizeof row, "| %d | %d | %.1f | %.1f | %.3f | %.3f | %.4g | %.4g-%.4g | %.3g | %.3g | %.3g | %.3g | %s |\n", rank,
                  r["index"].get<int>(), r["design"]["ball_diameter"].get<double>() * 1e3,
                  r["design"]["fin_height"].get<double>() * 1e3, r["design"]["fill"].get<double>(),
                  r["design"]["speed_fraction"].get<double>(), r["objective"].get<double>(), r["interval95"][0].get<double>(),
                  r["interval95"][1].get<double>(), r["grinding_time"].get<double>() / 3600, r["specific_energy"].get<double>(),
                  r["power"].get<double>(), r["throughput"].get<double>(),
                  first ? "-" : r["distinguishable"].get<bool>() ? "yes (> 2 sd)" : "no");
    md << row;
    ++rank;
  }
  if (best.contains("confirmed")) {
    md << "\n## Confirmed\n\n| record | ball [mm] | fin [mm] | J | N/Nc | E_W [J/(kg s)] | grinding time [h] | specific energy [kWh/t] | "
          "throughput [kg/h] | power [W] |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& j : best["confirmed"]) {
      const study::Record r = j.get<study::Record>();
      char row[200];
      std::snprintf(row, sizeof row, "| %d | %.1f | %.1f | %.3f | %.3f | ", r.index, r.design.ball_diameter * 1e3, r.design.fin_height * 1e3,
                    r.design.fill, r.design.speed_fraction);
      md << row << report::shown(r, report::ew_of(r)) << " | "
         << report::shown(r, report::grinding_hours(r)) << " | " << report::shown(r, report::specific_energy_of(r)) << " | "
         << report::shown(r, report::throughput_of(r)) << " | " << report::shown(r, report::power_of(r))
         << " |\n";
    }
  }
  md << "\nEvery evaluation: evaluations.csv; the journal: journal.jsonl; the resolved study: study.resolved.json.\n";
  return md.str();
}

json sweep_axes_json(const study::Sweep& sweep) {
  json a = json::array();
  for (const auto& axis : sweep.axes) {
    json labels = json::array();
    for (double v : axis.values) labels.push_back(axis.label(v));
    a.push_back({{"variable", study::sweep_variable_name(axis.variable)}, {"unit", study::sweep_variable_unit(axis.variable)},
                 {"values", axis.values}, {"labels", labels}});
  }
  return a;
}

std::string sweep_summary(const study::Study& st, const std::vector<study::Record>& unsorted, std::size_t total,
                          const std::string& out) {
  const auto records = by_index(unsorted);
  std::ostringstream md;
  md << "# Sweep: " << st.name << "\n\n";
  if (st.calibration_illustrative)
    md << "**The calibration is ILLUSTRATIVE (not measured): grinding times only show how the tool works.**\n\n";
  if (!st.calibration_mismatches.empty())
    md << "**" << io::calibration_mismatch_note(st.calibration_file, st.calibration_mismatches) << "**\n\n";
  if (records.size() < total) md << "**Partial: " << records.size() << " of " << total << " points; resume with --resume.**\n\n";
  md << "| point | ";
  for (const auto& a : st.sweep->axes) md << study::sweep_variable_name(a.variable) << " | ";
  md << "E_W [J/(kg s)] | power [W] | Kp [s^-0.5] | grinding time [h] | specific energy [kWh/t] | throughput [kg/h] |\n|---|";
  for (std::size_t k = 0; k < st.sweep->axes.size(); ++k) md << "---|";
  md << "---|---|---|---|---|---|\n";
  for (const auto& r : records) {
    md << "| " << r.index << " | ";
    for (const auto& p : r.point) md << (p.label.empty() ? num(p.value) : p.label) << " | ";
    if (r.status == study::Status::failed) {
      md << "failed: " << r.reason << " | | | | | |\n";
      continue;
    }
    md << report::shown(r, report::ew_of(r)) << " | "
       << report::shown(r, report::power_of(r)) << " | ";
    if (r.status != study::Status::ok) {
      md << "no prediction: " << r.reason << " | | | |\n";
      continue;
    }
    md << report::shown(r, {r.predicted->kp, r.predicted->kp_stderr}) << " | " << report::shown(r, report::grinding_hours(r)) << " | "
       << report::shown(r, report::specific_energy_of(r)) << " | " << report::shown(r, report::throughput_of(r)) << " |\n";
  }
  md << "\nEvery point: evaluations.csv; the journal: journal.jsonl; charge snapshots: points/; "
        "the report with plots: millopt report "
     << out << "\n";
  return md.str();
}

json sweep_state_json(const study::Study& st, std::size_t done, std::size_t total) {
  return {{"study", st.name}, {"kind", "sweep"}, {"complete", done == total}, {"points", total}, {"points_done", done},
          {"axes", sweep_axes_json(*st.sweep)},
          {"provenance", io::provenance_json(st.space.base.run.threads, st.space.base.run.seed)}};
}

}  // namespace millopt::runner
