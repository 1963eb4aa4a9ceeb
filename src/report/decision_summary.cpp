#include "report/decision_summary.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "report/charts.h"
#include "report/resolved_study.h"

namespace millopt::report {

using nlohmann::json;

namespace {

// From the objective's units to the report's (grinding time in hours).
double objective_scale(const study::Study& st) {
  return st.objective == study::ObjectiveKind::grinding_time || st.objective == study::ObjectiveKind::pareto ? 1.0 / 3600 : 1.0;
}

// The objective's 95 % interval in the report's units.
std::string objective_interval(const study::Study& st, const Standing& s, const study::Record& r) {
  return interval_text(s.lower95 * objective_scale(st), s.upper95 * objective_scale(st),
                       error_digits(r.measured ? r.measured->batches : 0));
}

// "grinding time" and "h" of "grinding time [h]".
std::string objective_words(const study::Study& st) {
  const std::string label = objective_label(st);
  return label.substr(0, label.find(" ["));
}
std::string objective_unit_shown(const study::Study& st) {
  const std::string label = objective_label(st);
  return label.substr(label.find('[') + 1, label.find(']') - label.find('[') - 1);
}

// Where the interval is the surrogate's, it lies about the model's mean, not about the record's
// own noisy value: say so, or the interval reads as off-centre.
std::string model_mean_note(const study::Study& st, const Standing& s, const study::Record& r) {
  if (!r.predicted || r.predicted->objective == 0 || std::abs(s.objective / std::abs(r.predicted->objective) - 1) < 1e-3) return "";
  return ", about the model's mean " + number(s.objective * objective_scale(st), 3) + " " + objective_unit_shown(st);
}

std::string percent(double fraction, int significant = 2) { return number(100 * fraction, significant) + " %"; }

const json* find_path(const json& j, std::initializer_list<const char*> path) {
  const json* at = &j;
  for (const char* k : path) {
    if (!at->is_object() || !at->contains(k)) return nullptr;
    at = &(*at)[k];
  }
  return at;
}

// The fidelity a record ran at, in words. `run`: the run settings the study resolved for it
// (journals before records carried their slice give it there).
std::string fidelity_text(const study::Record& r, const json* run) {
  std::string s = "'" + r.fidelity + "': ";
  const double slice = r.periodic_slice > 0 ? r.periodic_slice : run ? run->value("periodic_slice", 0.0) : 0.0;
  s += slice > 0 ? "a periodic slice of " + number(slice * 1e3, 3) + " mm of the " + number(r.pot_length * 1e3, 3) + " mm pot" +
                       (run && run->value("end_correction", false) ? " with the end correction" : "")
                 : "the whole pot";
  if (run && run->contains("sample_revolutions"))
    s += ", " + number(run->value("warmup_revolutions", 0.0), 3) + " + " + number((*run)["sample_revolutions"].get<double>(), 3) +
         " revolutions (warm-up + sampled)";
  if (r.measured && r.measured->batches > 0) s += ", " + std::to_string(r.measured->batches) + " batches";
  if (r.fidelity_relative_error > 0) s += ", chosen for about " + percent(r.fidelity_relative_error) + " error in E_W and power";
  return s;
}

}  // namespace

std::string difference_text(double log_difference, double log_difference_sd) {
  const bool differs = log_difference > 2 * log_difference_sd;
  std::string s = log_difference >= 0 ? "+" : "";
  s += value_pm(100 * log_difference, 100 * log_difference_sd, 1) + " %: " + (differs ? "yes" : "no");
  return s;
}

std::vector<std::string> limits_of(const SummaryInput& in) {
  const study::Study& st = *in.study;
  const json& resolved = *in.resolved;
  const auto& records = *in.records;
  const Decision& d = *in.decision;
  std::vector<std::string> out;
  std::map<int, const study::Record*> at;
  for (const auto& r : records) at[r.index] = &r;
  const study::Record* rec = d.found() ? at.at(d.recommended.index) : nullptr;

  if (in.partial) out.push_back("PARTIAL RUN: the answer is of the " + std::to_string(records.size()) + " evaluations journaled so far.");
  if (st.calibration_illustrative)
    out.push_back("ILLUSTRATIVE calibration (synthetic grinding curves, not measurements): the grinding times, specific "
                  "energies and throughputs show how the tool works, not what this mill will do. The ranking by E_W stands.");

  // The calibration's range.
  const auto& rel = st.relation;
  const std::string range = number(rel.fitted_min, 3) + "-" + number(rel.fitted_max, 3) + " J/(kg s)";
  int predicted = 0, extrapolated = 0, unpredicted = 0, same_extrapolated = 0;
  for (const auto& r : records) {
    if (r.status == study::Status::no_prediction) ++unpredicted;
    if (r.status != study::Status::ok || !r.predicted) continue;
    ++predicted;
    if (r.predicted->extrapolated) ++extrapolated;
  }
  for (const auto& s : d.indistinguishable())
    if (at.at(s.index)->predicted->extrapolated) ++same_extrapolated;
  if (rec && rec->predicted->extrapolated)
    out.push_back("EXTRAPOLATED: the recommended design's E_W, " + shown(*rec, ew_of(*rec)) +
                  " J/(kg s), is outside the calibrated range " + range +
                  ": its Kp and everything computed from it (grinding time, specific energy, throughput) assume the " +
                  grinding::kp_form_name(rel.form) + " relation holds beyond the calibration's data.");
  else if (rec)
    out.push_back("The recommended design's E_W, " + shown(*rec, ew_of(*rec)) +
                  " J/(kg s), is inside the calibrated range " + range + ".");
  if (rec) {
    const auto hours = [](const std::array<double, 2>& v) {
      if (std::isinf(v[1])) return "from " + number(v[0] / 3600, 3) + " h with no upper bound (the interval's Kp reaches 0)";
      return interval_text(v[0] / 3600, v[1] / 3600, 1) + " h";
    };
    const auto& p = *rec->predicted;
    if (!std::isnan(p.grinding_time_mean95[0])) {
      std::string c = "The calibration's error at the recommended design (95 %): the mean relation gives a grinding time of " +
                      hours(p.grinding_time_mean95) + " (its coefficients and the design's E_W error), a new mill " +
                      hours(p.grinding_time_new_mill95);
      if (!rel.scatter_known)
        c += ". The calibration records no scatter of mills about its relation (written before it did), so a new mill's "
             "interval is the mean relation's and too narrow: fit it again with millopt calibrate";
      else if (rel.scatter > 0)
        c += " (the lab's mills scatter about the relation beyond their stated errors; a mill built to this design is "
             "expected within this one)";
      else
        c += " (the experiments scatter no more than their stated errors: no scatter of mills is added)";
      out.push_back(c + ". The intervals above leave the calibration's error out: they rank designs that share one calibration.");
    }
  }
  if (extrapolated > 0 || unpredicted > 0)
    out.push_back(std::to_string(extrapolated) + " of " + std::to_string(predicted) + " evaluations with a prediction lie outside the calibrated range" +
                  (d.indistinguishable().empty() ? std::string()
                                                 : " (" + std::to_string(same_extrapolated) + " of the " +
                                                       std::to_string(d.indistinguishable().size()) + " designs that cannot be told apart)") +
                  (unpredicted > 0 ? "; " + std::to_string(unpredicted) + " so far outside that they have no prediction" : std::string()) + ".");

  // The fidelity.
  if (rec) {
    // The run settings the study resolved for the record's fidelity (a sweep's: its first point's).
    const json* run = find_path(resolved, {"resolved", rec->fidelity.c_str(), "scene_at_start_point", "run"});
    if (!run) run = find_path(resolved, {"resolved", in.sweep ? "scene_at_first_point" : "scene_at_start_point", "run"});
    std::string f = "Fidelity of the answer: " + fidelity_text(*rec, run) + ".";
    if (d.confirmed) f += " Confirmed: the best of " + std::to_string(d.ranking.size()) + " designs re-run at this fidelity after an exploration of " +
                          std::to_string(d.exploration_records) + " evaluations.";
    else if (st.confirm && !in.sweep)
      f += " Not confirmed: the study confirms at '" + st.confirm->name + "', which has not run yet; the numbers are the exploration's.";
    else if (!in.sweep)
      f += " No confirmation at a second fidelity: the numbers are the exploration's.";
    if (rec->measured && rec->measured->batches > 1 && rec->measured->batches < 10)
      f += " Its standard errors come from " + std::to_string(rec->measured->batches) + " batch means and are themselves uncertain by about " +
           percent(1 / std::sqrt(2.0 * (rec->measured->batches - 1)), 2) + ": values are printed to one significant digit of the error.";
    out.push_back(f);
  }

  // A recommended design at the edge of the design space: the model cannot say what lies
  // beyond, so the optimum may be outside the study's ranges.
  if (rec && !in.sweep) {
    std::vector<std::string> at_bound;
    const auto edge = [&](const char* name, const study::Variable& v, double x, double scale, const char* unit) {
      if (v.fixed) return;
      double lo = v.min, hi = v.max;
      if (!v.values.empty()) {
        if (v.values.size() < 2) return;
        lo = *std::min_element(v.values.begin(), v.values.end());
        hi = *std::max_element(v.values.begin(), v.values.end());
      }
      if (!(hi > lo)) return;
      const double tol = v.values.empty() ? 0.02 * (hi - lo) : 1e-9 * hi;
      const std::string span = number(lo * scale, 3) + "-" + number(hi * scale, 3) + unit;
      if (x <= lo + tol) at_bound.push_back(std::string(name) + " " + number(x * scale, 3) + unit + " at the lower end of " + span);
      else if (x >= hi - tol) at_bound.push_back(std::string(name) + " " + number(x * scale, 3) + unit + " at the upper end of " + span);
    };
    const study::Design& x = rec->design;
    edge(st.space.ball_diameter.values.empty() ? "ball diameter" : "ball size", st.space.ball_diameter, x.ball_diameter, 1e3, " mm");
    edge("fin height", st.space.fin_height, x.fin_height, 1e3, " mm");
    edge("fill J", st.space.fill, x.fill, 1, "");
    edge("N/Nc", st.space.speed_fraction, x.speed_fraction, 1, "");
    if (!at_bound.empty()) {
      std::string b = "AT A BOUND: the recommended design's ";
      for (std::size_t k = 0; k < at_bound.size(); ++k) b += (k ? (k + 1 == at_bound.size() ? " and " : ", ") : "") + at_bound[k];
      out.push_back(b + " of the study's range. The best design may lie beyond it: widen that range where the mill allows "
                        "(and the model's other limits hold) and run the study again.");
    }
  }

  // What the study sets that nobody measured.
  std::vector<std::string> assumed;
  const json* input = find_path(resolved, {"input"});
  if (input) {
    const json* fins = find_path(*input, {"mill", "fins"});
    if (fins && fins->value("count", 0) > 0 && fins->contains("width"))
      assumed.push_back("fin width " + number((*fins)["width"].get<double>() * 1e3, 3) + " mm (" + std::to_string((*fins)["count"].get<int>()) +
                        " fins; the paper gives no width)");
    const json* rocking = find_path(*input, {"mill", "rocking"});
    if (rocking && rocking->contains("amplitude_deg"))
      assumed.push_back("rocking amplitude " + number((*rocking)["amplitude_deg"].get<double>(), 3) + " deg at " +
                        number(rocking->value("swings_per_minute", 0.0), 3) + " swings per minute (the paper gives no amplitude)");
    const json* friction = find_path(*input, {"balls", "friction"});
    if (friction && friction->is_number() && !friction_swept(resolved))
      assumed.push_back("ball friction " + number(friction->get<double>(), 3) +
                        " (the paper reports 0.17 for the balls alone, 0.3-0.8 with gibbsite present, and uses 0.8" +
                        (in.sweep ? ")" : "; see Sensitivity)"));
  }
  const json* scene = find_path(resolved, {"resolved", in.sweep ? "scene_at_first_point" : "scene_at_start_point"});
  if (scene) {
    const json* speed = find_path(*scene, {"run", "impact_speed"});
    if (speed && speed->is_string())
      assumed.push_back("E_W counted with the " + speed->get<std::string>() + " impact speed (run.impact_speed" +
                        (in.sweep ? ")" : "; see Sensitivity)"));
  }
  if (!assumed.empty()) {
    std::string a = "Assumed by the study, not measured: ";
    for (std::size_t k = 0; k < assumed.size(); ++k) a += (k ? "; " : "") + assumed[k];
    out.push_back(a + ".");
  }
  // Constraints.
  if (st.max_power > 0 || st.max_ball_mass > 0) {
    int over = 0;
    for (const auto& r : records)
      if (r.status == study::Status::ok && !r.feasible) ++over;
    std::string c = "Constraints: ";
    if (st.max_power > 0) c += "drive power at most " + number(st.max_power, 4) + " W";
    if (st.max_ball_mass > 0) c += std::string(st.max_power > 0 ? ", " : "") + "ball mass at most " + number(st.max_ball_mass, 4) + " kg";
    out.push_back(c + "; " + std::to_string(over) + " evaluated designs are over a limit and do not compete.");
  }
  return out;
}

void add_decision_summary(ReportDocument& doc, const SummaryInput& in) {
  const study::Study& st = *in.study;
  const Decision& d = *in.decision;
  std::map<int, const study::Record*> at;
  for (const auto& r : *in.records) at[r.index] = &r;
  doc.heading(in.sweep ? "Decision summary: the best point of this sweep" : "Decision summary");
  if (!d.found()) {
    doc.warning("No feasible design with a grinding prediction among the " + std::to_string(in.records->size()) +
                " evaluations: nothing to recommend.");
  } else {
    const study::Record& r = *at.at(d.recommended.index);
    const std::string what = in.sweep ? "Best point by " + objective_label(st).substr(0, objective_label(st).find(" [")) : "Recommended";
    doc.paragraph(what + ": " + record_name(r.index) + ", " + design_label(r) + ". Grinding time " + shown(r, grinding_hours(r)) +
                  " h to the target D50 (95 % interval of its " + objective_words(st) + ": " + objective_interval(st, d.recommended, r) + " " +
                  objective_unit_shown(st) + model_mean_note(st, d.recommended, r) + "), specific energy " + shown(r, specific_energy_of(r)) + " kWh/t, throughput " + shown(r, throughput_of(r)) +
                  " kg/h, drive power " + shown(r, power_of(r)) + " W, ball mass " +
                  number(r.ball_mass, 3) + " kg. Chosen by: " + d.basis + ".");
    // The recommended design and those that cannot be told apart from it.
    std::vector<Standing> rows = {d.recommended};
    const auto same = d.indistinguishable();
    const std::size_t shown_same = std::min<std::size_t>(same.size(), 6);
    for (std::size_t k = 0; k < shown_same; ++k) rows.push_back(same[k]);
    std::vector<std::vector<std::string>> table;
    for (const auto& s : rows) {
      const study::Record& x = *at.at(s.index);
      table.push_back({record_name(x.index) + (s.index == d.recommended.index ? " (recommended)" : ""), design_label(x),
                       shown(x, grinding_hours(x)), objective_interval(st, s, x), shown(x, specific_energy_of(x)), shown(x, throughput_of(x)),
                       shown(x, power_of(x)), number(x.ball_mass, 3),
                       s.index == d.recommended.index ? "-" : difference_text(s.log_difference, s.log_difference_sd)});
    }
    doc.table({"record", "design", "grinding time [h]", "95 % interval of the " + objective_label(st), "specific energy [kWh/t]",
               "throughput [kg/h]", "power [W]", "ball mass [kg]", "worse than the recommended (> 2 sd?)"},
              table);
    if (same.empty())
      doc.paragraph("Every other feasible design is worse than the recommended one by more than 2 standard deviations of the difference.");
    else
      doc.paragraph(std::to_string(same.size()) + " other design" + (same.size() > 1 ? "s" : "") +
                    " cannot be told apart from the recommended one (the difference is within 2 standard deviations)" +
                    (same.size() > shown_same ? "; the first " + std::to_string(shown_same) + " are listed" : std::string()) +
                    ": choose among them on what the simulation does not see (cost, wear, noise), or run them longer.");
  }
  doc.paragraph("What limits this answer:");
  doc.bullets(limits_of(in));
}

}  // namespace millopt::report
