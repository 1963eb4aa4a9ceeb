#include "report/run_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "io/atomic_file.h"
#include "io/convergence_json.h"
#include "io/journal.h"
#include "io/record_json.h"
#include "report/charts.h"
#include "report/decision_summary.h"
#include "report/paper_findings.h"
#include "report/report_document.h"
#include "report/resolved_study.h"
#include "report/sensitivity.h"
#include "report/surrogate_maps.h"

namespace millopt::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + " is not valid JSON: " + e.what());
  }
}

bool ok(const json& r) { return r.value("status", "") == "ok"; }
// E_W, power and collisions were measured (status "ok", or "no_prediction": no Kp for them).
bool measured(const json& r) { return ok(r) || r.value("status", "") == "no_prediction"; }
double num(const json& r, const char* key) { return r.contains(key) && r[key].is_number() ? r[key].get<double>() : NAN; }

std::string design_label(const json& r) { return report::design_label(r.get<study::Record>()); }

// The typed records. Journals before records carried their batch count: one batch per revolution
// (tumbling) or per swing (rocking, at the study's swings per minute), from the time sampled; and
// before they carried the grinding time's intervals, which the study's calibration gives again.
std::vector<study::Record> typed(const Records& records, const json& resolved, const study::Study& st) {
  const json input = resolved.value("input", json::object());
  const double swings_per_minute =
      input.contains("mill") && input["mill"].contains("rocking") ? input["mill"]["rocking"].value("swings_per_minute", 0.0) : 0.0;
  std::vector<study::Record> out;
  for (const auto& r : records) {
    study::Record t = r.get<study::Record>();
    if (t.measured && t.measured->batches == 0 && t.measured->sampled_time > 0) {
      const double per_minute = t.rocking ? swings_per_minute : t.design.speed_fraction * t.critical_speed_rpm;
      t.measured->batches = static_cast<int>(std::lround(t.measured->sampled_time * per_minute / 60));
    }
    if (t.predicted && t.measured && std::isnan(t.predicted->grinding_time_mean95[0])) {
      const auto& m = *t.measured;
      try {  // a resolved study too old to carry its relation leaves them unknown
        const study::Objectives o =
            study::objectives_of(st, m.specific_impact_energy.mean, m.specific_impact_energy.stderr_, m.power.mean, m.powder_mass);
        t.predicted->grinding_time_mean95 = o.grinding_time_mean95;
        t.predicted->grinding_time_new_mill95 = o.grinding_time_new_mill95;
      } catch (const std::exception&) {
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

// What every report ends with: the warnings met, the software and the resolved input.
void add_provenance(ReportDocument& doc, const Records& records, const json& provenance, const json& input) {
  std::vector<std::vector<std::string>> warnings;
  for (const auto& r : records) {
    if (!ok(r) && r.contains("reason"))
      warnings.push_back({std::to_string(r["index"].get<int>()),
                          (measured(r) ? "no grinding prediction: " : "failed: ") + r["reason"].get<std::string>()});
    if (r.contains("warnings"))
      for (const auto& w : r["warnings"]) warnings.push_back({std::to_string(r["index"].get<int>()), w.get<std::string>()});
    if (r.value("extrapolated", false))
      warnings.push_back({std::to_string(r["index"].get<int>()), "E_W outside the calibrated range: Kp extrapolated"});
  }
  doc.heading("Warnings");
  if (warnings.empty()) doc.paragraph("None recorded.");
  else doc.table({"evaluation", "warning"}, warnings);
  doc.heading("Software and settings");
  std::vector<std::vector<std::string>> rows;
  for (const auto& [k, v] : provenance.items()) rows.push_back({k, v.is_string() ? v.get<std::string>() : v.dump()});
  // The settings above are the last run's; a resumed run's earlier points may come from other builds.
  std::map<std::string, std::string> by_build;
  for (const auto& r : records) {
    std::string& list = by_build[r.value("build", std::string("not recorded (journaled before builds were)"))];
    list += (list.empty() ? "" : ", ") + std::to_string(r["index"].get<int>());
  }
  for (const auto& [build, indices] : by_build) rows.push_back({"evaluations by build " + build, indices});
  doc.table({"item", "value"}, rows);
  if (!input.is_null()) {
    doc.heading("Study as given");
    doc.preformatted(input.dump(2));
  }
}

// The table of every evaluation, with the time step and its stability margin.
void add_evaluations_table(ReportDocument& doc, const Records& records, const std::vector<study::Record>& typed_records,
                           const std::vector<std::string>& swept) {
  std::vector<std::string> header = {"#"};
  header.insert(header.end(), swept.begin(), swept.end());
  for (const char* h : {"ball [mm]", "fin [mm]", "J", "N/Nc", "balls", "dt [us]", "dt / limit", "E_W [J/(kg s)]", "power [W]",
                        "Kp [s^-0.5]", "grinding time [h]", "specific energy [kWh/t]", "throughput [kg/h]", "collisions [1/s]",
                        "energy balance error", "wall time [s]"})
    header.push_back(h);
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const json& r = records[k];
    const study::Record& t = typed_records[k];
    const int digits = error_digits(t.measured ? t.measured->batches : 0);
    std::vector<std::string> row = {std::to_string(r["index"].get<int>())};
    for (const auto& s : swept) {
      const json& v = r["point"][s];
      row.push_back(v.is_string() ? v.get<std::string>() : number(v.get<double>(), 4));
    }
    const auto& d = r["design"];
    row.insert(row.end(), {number(d["ball_diameter"].get<double>() * 1e3, 3), number(d["fin_height"].get<double>() * 1e3, 3),
                           number(d["fill"].get<double>(), 3), number(d["speed_fraction"].get<double>(), 3),
                           std::to_string(r["balls"].get<int>()),
                           r.contains("time_step") ? number(num(r, "time_step") * 1e6, 3) : "",
                           r.contains("stability_limit") ? number(num(r, "time_step") / num(r, "stability_limit"), 2) : ""});
    if (measured(r)) {
      row.insert(row.end(), {value_pm(num(r, "specific_impact_energy"), num(r, "specific_impact_energy_stderr"), digits),
                             value_pm(num(r, "power"), num(r, "power_stderr"), digits)});
      if (ok(r))
        row.insert(row.end(), {value_pm(num(r, "kp"), num(r, "kp_stderr"), digits), shown(t, grinding_hours(t)),
                               shown(t, specific_energy_of(t)), shown(t, throughput_of(t))});
      else
        row.insert(row.end(), {"no prediction: " + r.value("reason", std::string("?")), "", "", ""});
      row.insert(row.end(), {r.contains("collision_rate_total") ? number(num(r, "collision_rate_total"), 4) : "",
                             r.contains("energy_balance_relative_error") ? number(num(r, "energy_balance_relative_error"), 2) : ""});
    } else {
      row.push_back("failed: " + r.value("reason", std::string("?")));
      row.insert(row.end(), 7, "");
    }
    row.push_back(number(num(r, "wall_time"), 3));
    rows.push_back(std::move(row));
  }
  doc.heading("Every evaluation");
  doc.paragraph("Uncertainties are standard errors from batch means (one batch per revolution or swing period, or run.batches_per_revolution of them), printed to "
                "the digits they support (one significant digit below ten batches, two from ten; a leading 1 keeps two); "
                "Kp, the grinding time, the specific energy and the throughput carry the E_W error and the calibration's "
                "coefficient error, the specific energy the power's as well. dt / limit: the time step over the explicit "
                "integrator's stability limit for the stiffest contact.");
  doc.table(header, rows);
}

// The best designs by the study's objective on their own measurements, each against the best and
// against the one ranked above it, with their D50(t) curves.
void add_best_designs(ReportDocument& doc, Figures& fig, const study::Study& st, std::vector<study::Record> good,
                      std::size_t count, const std::string& what) {
  std::stable_sort(good.begin(), good.end(), [](const auto& a, const auto& b) { return a.predicted->objective < b.predicted->objective; });
  if (good.size() > count) good.resize(count);
  if (good.empty()) return;
  doc.heading("Best " + what + " by " + objective_label(st).substr(0, objective_label(st).find(" [")) + " (each on its own measurement)");
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> names;
  Records curves;
  for (std::size_t k = 0; k < good.size(); ++k) {
    const study::Record& r = good[k];
    names.push_back(record_name(r.index) + ": " + design_label(r));
    curves.push_back(json(r));
    const Standing vs_best = measured_standing(st, r, good.front()), vs_above = measured_standing(st, r, good[k ? k - 1 : 0]);
    rows.push_back({std::to_string(k + 1), names.back(),
                    shown(r, ew_of(r)),
                    shown(r, grinding_hours(r)), shown(r, specific_energy_of(r)), shown(r, throughput_of(r)),
                    shown(r, power_of(r)),
                    k ? difference_text(vs_best.log_difference, vs_best.log_difference_sd) : "-",
                    k ? difference_text(vs_above.log_difference, vs_above.log_difference_sd) : "-"});
  }
  doc.table({"rank", "design", "E_W [J/(kg s)]", "grinding time [h]", "specific energy [kWh/t]", "throughput [kg/h]", "power [W]",
             "worse than the first (> 2 sd?)", "worse than the one above (> 2 sd?)"},
            rows);
  doc.paragraph("Differences are of ln(" + objective_label(st).substr(0, objective_label(st).find(" [")) +
                ") with the DEM's standard errors of both designs (the calibration's error is common to all and left out); "
                "\"yes\" where a difference exceeds 2 standard deviations.");
  doc.figure(fig.draw("grinding_curves", grinding_curves(curves, names, st.grinding.initial_d50, st.grinding.limit_ratio,
                                                         st.grinding.target_d50)),
             "Predicted D50 against grinding time for the best " + what + " (Eq. 12 with the calibrated Kp)");
}

// The trade-off between grinding time and specific energy, and the Kp(E_W) picture.
void add_tradeoff_figures(ReportDocument& doc, Figures& fig, const study::Study& st, const std::vector<study::Record>& records,
                          const Decision& decision, const std::string& dir) {
  std::vector<study::Record> with;
  for (const auto& r : records)
    if (r.status == study::Status::ok && r.predicted) with.push_back(r);
  if (with.empty()) return;
  doc.heading("Trade-off: grinding time against specific energy");
  const std::vector<int> front = optimizer::pareto_front(with);
  std::string names;
  for (int i : front) names += (names.empty() ? "" : ", ") + record_name(i);
  doc.paragraph("Specific energy is drive power x grinding time / powder mass, so designs of one power lie on one line through "
                "the origin; the colour shows the power, and a design off the others' line draws more or less power for its "
                "time. Non-dominated (no other feasible design is both faster and cheaper in energy): " +
                (names.empty() ? std::string("none") : names) + ".");
  doc.figure(fig.draw("time_vs_energy", pareto_plot(with, front)),
             "Specific energy against grinding time, every evaluation with a prediction, coloured by drive power; the Pareto "
             "front ringed and labelled with its records");
  std::vector<std::vector<std::string>> rows;
  for (int i : front) {
    const auto r = std::find_if(with.begin(), with.end(), [&](const auto& x) { return x.index == i; });
    rows.push_back({record_name(i), design_label(*r), shown(*r, grinding_hours(*r)), shown(*r, specific_energy_of(*r)),
                    shown(*r, power_of(*r)), shown(*r, throughput_of(*r))});
  }
  doc.table({"non-dominated", "design", "grinding time [h]", "specific energy [kWh/t]", "power [W]", "throughput [kg/h]"}, rows);

  // Kp(E_W): where the study's designs fall on the calibration.
  const auto& rel = st.relation;
  std::vector<KpPoint> designs, experiments;
  for (const auto& r : records) {
    if (!r.measured) continue;
    const double ew = r.measured->specific_impact_energy.mean;
    const bool chosen = decision.found() && r.index == decision.recommended.index;
    designs.push_back({ew, r.measured->specific_impact_energy.stderr_, r.predicted ? r.predicted->kp : rel.kp(ew),
                       r.predicted ? r.predicted->kp_stderr : 0.0,
                       chosen ? "recommended design (#" + std::to_string(r.index) + ")"
                              : r.predicted && r.predicted->extrapolated ? "designs outside the calibrated range (extrapolated)"
                              : r.predicted ? "designs inside the calibrated range" : "designs with no prediction (far outside)"});
  }
  // The calibration's experiments, from its file where it still holds the relation the run used.
  std::string source = "its experiments are not shown: the calibration file " + st.calibration_file + " is not readable from here";
  if (const std::string file = find_calibration_file(st.calibration_file, dir); !file.empty()) {
    try {
      const json c = read_json(file);
      const json& rc = c.at("relation").at("coefficients");
      if (std::abs(rc.at("a").get<double>() - rel.a) <= 1e-9 * std::abs(rel.a)) {
        for (const auto& e : c.at("experiments"))
          experiments.push_back({e.at("specific_impact_energy").get<double>(), e.value("specific_impact_energy_stderr", 0.0),
                                 e.at("kp").get<double>(), e.value("kp_stderr", 0.0), "calibration experiments"});
        source = "its experiments from " + st.calibration_file;
      } else {
        source = "its experiments are not shown: " + st.calibration_file + " has been refitted since this run";
      }
    } catch (const std::exception&) {
      source = "its experiments are not shown: " + st.calibration_file + " does not read as a calibration";
    }
  }
  doc.heading("Kp(E_W): where the designs fall on the calibration");
  doc.paragraph(std::string("The ") + grinding::kp_form_name(rel.form) + " relation the run used, Kp = " +
                value_pm(rel.a, rel.a_stderr) + (rel.form == grinding::KpForm::proportional ? " x E_W" : " (a), b = " + value_pm(rel.b, rel.b_stderr)) +
                ", with its 95 % confidence band" +
                (rel.scatter > 0 ? " (the mean relation) and a new mill's 95 % prediction band (the scatter of mills about it)" : "") +
                ", fitted over E_W " + number(rel.fitted_min, 3) + "-" + number(rel.fitted_max, 3) +
                " J/(kg s) (shaded); " + source + ".");
  doc.figure(fig.draw("kp_vs_ew", kp_plot(rel, designs, experiments, st.calibration_illustrative)),
             "Grinding rate against specific impact energy: the calibration with its 95 % band, the calibrated range shaded, "
             "and this study's designs at their E_W");
}

void add_spectra(ReportDocument& doc, Figures& fig, const Records& chosen) {
  Records with;
  std::vector<std::string> names;
  for (const auto& r : chosen)
    if (measured(r) && r.contains("collision_spectrum")) {
      with.push_back(r);
      names.push_back("#" + std::to_string(r["index"].get<int>()) + ": " + design_label(r));
    }
  if (with.empty()) return;
  doc.heading("Collision-energy spectra");
  doc.figure(fig.draw("spectra", spectra(with, names)),
             "Collisions per second by impact energy (4 bins per decade; the impact speed the study's run.impact_speed names, full_once by default, counting its collisions)");
}

enum class Calibration { illustrative, measured, not_used };

void status_lines(ReportDocument& doc, bool partial, const std::string& partial_text, Calibration calibration, bool torn,
                  const Figures& fig, const std::string* calibration_mismatch = nullptr) {
  if (partial) doc.warning("PARTIAL RUN: " + partial_text);
  if (torn) doc.warning("The journal's last line was torn (an interrupted write): that evaluation is left out.");
  if (calibration == Calibration::illustrative)
    doc.warning("The calibration is ILLUSTRATIVE (not measured): Kp, grinding times and specific energies only show how the tool works.");
  else if (calibration == Calibration::measured)
    doc.paragraph("Calibration: measured (from the study's calibration file).");
  if (calibration_mismatch && !calibration_mismatch->empty()) doc.warning(*calibration_mismatch);
  if (!fig.enabled())
    doc.warning("gnuplot was not found: the figures are left out. The tables carry the same values (apt install gnuplot-nox).");
}

Calibration calibration_of(const json& resolved) {
  return resolved["resolved"]["calibration"]["illustrative"].get<bool>() ? Calibration::illustrative : Calibration::measured;
}

// The run's calibration mismatch (--allow-calibration-mismatch), or nullptr.
const std::string* calibration_mismatch_of(const json& resolved) {
  const json& c = resolved["resolved"]["calibration"];
  return c.contains("mismatch") ? c["mismatch"].get_ptr<const std::string*>() : nullptr;
}

std::string axis_title(const json& axis, double& scale) {
  const std::string v = axis["variable"], unit = axis["unit"];
  scale = unit == "m" ? 1e3 : 1.0;
  static const std::map<std::string, std::string> words = {
      {"ball_diameter", "ball diameter"}, {"fin_height", "fin height"}, {"fill", "ball filling J"},
      {"speed_fraction", "N/Nc"}, {"friction", "friction coefficient"}, {"motion", "motion (0 tumbling, 1 rocking)"}};
  return words.at(v) + (unit == "m" ? " [mm]" : " [-]");
}

// Journaled as they finished, in an order that depends on the workers' timing: a report goes by index, so the
// same evaluations give the same report whatever the number of workers or ranks.
io::JournalContents journal_by_index(const std::string& dir) {
  io::JournalContents journal = io::read_journal(dir + "/journal.jsonl");
  std::sort(journal.records.begin(), journal.records.end(), [](const json& a, const json& b) { return a["index"] < b["index"]; });
  return journal;
}

ReportResult sweep_report(const std::string& dir, const json& resolved, ReportDocument& doc, Figures& fig) {
  const io::JournalContents journal = journal_by_index(dir);
  const Records& records = journal.records;
  const study::Study st = study_of_resolved(resolved);
  const std::vector<study::Record> typed_records = typed(records, resolved, st);
  const json& axes = resolved["resolved"]["sweep"];
  const std::size_t total = resolved["resolved"]["points"].get<std::size_t>();
  ReportResult result{RunKind::sweep, records.size() < total, fig.enabled(), {}};
  status_lines(doc, result.partial, std::to_string(records.size()) + " of " + std::to_string(total) +
                                        " points evaluated; resume with millopt sweep STUDY --out DIR --resume.",
               calibration_of(resolved), journal.torn, fig, calibration_mismatch_of(resolved));
  const Decision decision = decide(st, typed_records);
  const SummaryInput summary{&st, &resolved, &typed_records, &decision, true, result.partial, dir};
  add_decision_summary(doc, summary);

  double xs = 1;
  const std::string x_name = axes[0]["variable"], x_title = axis_title(axes[0], xs);
  // The series: the second axis, one curve per value; a third and fourth axis make panels (one
  // figure per combination of their values), so that no figure holds more curves than one axis has values.
  const std::string group_name = axes.size() > 1 ? axes[1]["variable"].get<std::string>() : "";
  const auto value_text = [](const json& r, const std::string& name) {
    const json& v = r["point"][name];
    return name + " = " + (v.is_string() ? v.get<std::string>() : number(v.get<double>(), 4));
  };
  const auto x_of = [&](const json& r) {
    const json& v = r["point"][x_name];
    return v.is_string() ? (v == "rocking" ? 1.0 : 0.0) : v.get<double>() * xs;
  };
  const auto group_of = [&](const json& r) { return group_name.empty() ? std::string("E_W") : value_text(r, group_name); };
  const auto panel_of = [&](const json& r) {
    std::string label;
    for (std::size_t a = 2; a < axes.size(); ++a) label += (a > 2 ? ", " : "") + value_text(r, axes[a]["variable"]);
    return label;
  };
  std::vector<std::string> panels;  // in the sweep's order
  for (const auto& r : records)
    if (std::find(panels.begin(), panels.end(), panel_of(r)) == panels.end()) panels.push_back(panel_of(r));
  json fixed = resolved["resolved"]["fixed"];
  for (const auto& a : axes) fixed.erase(a["variable"].get<std::string>());
  doc.heading("The sweep");
  std::string panel_axes;
  for (std::size_t a = 2; a < axes.size(); ++a) panel_axes += (a > 2 ? " and " : "") + axes[a]["variable"].get<std::string>();
  doc.paragraph("Swept: " + x_title + (group_name.empty() ? "" : ", one curve per " + group_name) +
                (panel_axes.empty() ? "" : ", one figure per " + panel_axes + " (" + std::to_string(panels.size()) + ")") +
                ". Fixed: " + fixed.dump() + " (SI units); the rest as in the study below. Run directory: " + dir + ".");
  doc.heading("Specific impact energy and power");
  const auto plot = [&](const std::string& name, const std::string& key, const std::string& err, double scale,
                        const std::string& title, const std::string& y_label) {
    for (std::size_t k = 0; k < panels.size(); ++k) {
      Records in_panel;
      for (const auto& r : records)
        if (panel_of(r) == panels[k]) in_panel.push_back(r);
      io::PlotSpec spec = quantity_plot(in_panel, x_of, group_of, key, err, scale, true);
      const std::string panel_title = title + (panels[k].empty() ? "" : " (" + panels[k] + ")");
      spec.title = panel_title;
      spec.x_label = x_title;
      spec.y_label = y_label;
      doc.figure(fig.draw(panels.size() > 1 ? name + "_" + std::to_string(k + 1) : name, spec), panel_title);
    }
  };
  plot("specific_impact_energy", "specific_impact_energy", "specific_impact_energy_stderr", 1.0,
       "Specific impact energy E_W (Eq. 10) against " + x_title, "E_W [J/(kg s)], error bars: standard error");
  plot("power", "power", "power_stderr", 1.0, "Drive power against " + x_title, "power [W], error bars: standard error");
  add_paper_comparison(doc, st.name, typed_records);
  doc.heading("Grinding time and specific energy");
  plot("grinding_time", "grinding_time", "grinding_time_stderr", 1.0 / 3600, "Grinding time to the target D50 against " + x_title,
       "grinding time [h], error bars: standard error");
  plot("specific_energy", "specific_energy", "", 1.0, "Specific grinding energy against " + x_title,
       "power x grinding time / powder mass [kWh/t]");
  add_tradeoff_figures(doc, fig, st, typed_records, decision, dir);
  std::vector<study::Record> good;
  for (const auto& r : typed_records)
    if (optimizer::competes(r)) good.push_back(r);
  add_best_designs(doc, fig, st, good, 5, "points");
  // Spectra and snapshots of at most six points, spread over the sweep.
  Records chosen;
  const std::size_t step = std::max<std::size_t>(1, (records.size() + 5) / 6);
  for (std::size_t k = 0; k < records.size(); k += step) chosen.push_back(records[k]);
  add_spectra(doc, fig, chosen);
  const json& fin_json = resolved["resolved"]["scene_at_first_point"]["mill"]["fins"];
  const auto fins = [&](const json& r) {
    return FinOutline{fin_json.value("count", 0), r["design"]["fin_height"].get<double>(), fin_json.value("width", 0.0)};
  };
  bool heading = false;
  for (const auto& r : chosen) {
    char file[64];
    std::snprintf(file, sizeof file, "/points/%03d-charge.csv", r["index"].get<int>());
    const std::string name = "charge_" + std::to_string(r["index"].get<int>());
    // The snapshots are not committed with the shipped runs: a picture drawn when they were there is kept.
    const bool drawn_before = !fs::exists(dir + file) && fig.enabled() && fs::exists(dir + "/figures/" + name + ".png");
    if (!measured(r) || (!fs::exists(dir + file) && !drawn_before)) continue;
    if (!heading) {
      doc.heading("Charge snapshots (cross-section, at the start of sampling)");
      heading = true;
    }
    const std::string title = "Charge of #" + std::to_string(r["index"].get<int>()) + ": " + design_label(r) +
                              (r.value("rocking", false) ? ", rocking" : "");
    doc.figure(drawn_before ? "figures/" + name + ".png"
                            : fig.draw(name, cross_section(io::read_snapshot_csv(dir + file), r["pot_diameter"].get<double>(),
                                                           r["design"]["ball_diameter"].get<double>(), fins(r), title)),
               title + " (world frame, gravity down; colour: ball speed)");
  }
  std::vector<std::string> swept;
  for (const auto& a : axes) swept.push_back(a["variable"]);
  add_evaluations_table(doc, records, typed_records, swept);
  add_provenance(doc, records, resolved["provenance"], resolved["input"]);
  return result;
}

ReportResult optimisation_report(const std::string& dir, const json& resolved, ReportDocument& doc, Figures& fig) {
  const io::JournalContents journal = journal_by_index(dir);
  const Records& records = journal.records;
  const study::Study st = study_of_resolved(resolved);
  const std::vector<study::Record> typed_records = typed(records, resolved, st);
  const bool have_best = fs::exists(dir + "/best.json");
  const json best = have_best ? read_json(dir + "/best.json") : json();
  ReportResult result{RunKind::optimisation, !have_best || !best.value("complete", false), fig.enabled(), {}};
  status_lines(doc, result.partial, "the optimisation did not finish (" + std::to_string(records.size()) +
                                        " evaluations journaled); resume with millopt optimize STUDY --out DIR --resume.",
               calibration_of(resolved), journal.torn, fig, calibration_mismatch_of(resolved));
  const bool modelled = resolved["resolved"].contains("variables");
  const Decision decision = modelled ? decide(st, typed_records) : Decision{};
  const SummaryInput summary{&st, &resolved, &typed_records, &decision, false, result.partial, dir};
  add_decision_summary(doc, summary);
  doc.paragraph("Objective: " + resolved["resolved"]["objective"].get<std::string>() + " (minimised; throughput maximised), " +
                resolved["resolved"]["optimizer"]["algorithm"].get<std::string>() + ", free variables " +
                resolved["resolved"]["free_variables"].dump() + "; " + std::to_string(decision.exploration_records) +
                " exploration and " + std::to_string(decision.confirmed_records) + " confirmation evaluations. Run directory: " +
                dir + ".");
  add_tradeoff_figures(doc, fig, st, typed_records, decision, dir);
  if (modelled) {
    add_sensitivity(doc, summary);
    // The friction conditions' runs, as sweep studies beside the report.
    for (const auto& [file, study] : friction_studies(summary)) {
      fs::create_directories(dir + "/sensitivity");
      io::write_file_atomically(dir + "/" + file, study.dump(2) + "\n");
      result.files.push_back(file);
    }
  }
  std::vector<study::Record> good;
  for (const auto& r : typed_records)
    if (optimizer::competes(r)) good.push_back(r);
  add_best_designs(doc, fig, st, good, 5, "designs");
  doc.heading("Optimiser history");
  doc.figure(fig.draw("history", history_plot(st, typed_records)),
             "Objective of each evaluation (" + objective_label(st) + "), one series per ball size, and the best feasible value so far");
  if (modelled) {
    std::vector<study::Record> explored;
    for (const auto& r : typed_records)
      if (r.proposal.source != "confirm") explored.push_back(r);
    add_surrogate_maps(doc, fig, st, explored);
    add_ball_size_tradeoff(doc, fig, st, explored);
  }
  doc.heading("E_W against each free variable, by ball size");
  const auto by_ball = [](const json& r) { return number(r["design"]["ball_diameter"].get<double>() * 1e3, 3) + " mm balls"; };
  for (const auto& v : resolved["resolved"]["free_variables"]) {
    const std::string name = v;
    const double scale = name == "fin_height" || name == "ball_diameter" ? 1e3 : 1.0;
    io::PlotSpec spec = quantity_plot(
        records, [name, scale](const json& r) { return r["design"][name].get<double>() * scale; }, by_ball,
        "specific_impact_energy", "specific_impact_energy_stderr", 1.0, false);
    json axis = {{"variable", name}, {"unit", scale > 1 ? "m" : "-"}};
    double unused = 1;
    spec.title = "E_W of every evaluation against " + axis_title(axis, unused);
    spec.x_label = axis_title(axis, unused);
    spec.y_label = "E_W [J/(kg s)], error bars: standard error";
    doc.figure(fig.draw("ew_vs_" + name, spec), spec.title + ", by ball size");
  }
  Records spectra_of;
  std::stable_sort(good.begin(), good.end(), [](const auto& a, const auto& b) { return a.predicted->objective < b.predicted->objective; });
  for (std::size_t k = 0; k < good.size() && k < 3; ++k) spectra_of.push_back(json(good[k]));
  add_spectra(doc, fig, spectra_of);
  add_evaluations_table(doc, records, typed_records, {});
  add_provenance(doc, records, resolved["provenance"], resolved["input"]);
  return result;
}

ReportResult convergence_report(const std::string& dir, ReportDocument& doc, Figures& fig) {
  const json c = read_json(dir + "/convergence.json");
  ReportResult result{RunKind::convergence, !c.value("complete", false), fig.enabled(), {}};
  status_lines(doc, result.partial, "not every rung of the ladder has run.", Calibration::not_used, false, fig);
  if (c.contains("note")) doc.paragraph(c["note"].get<std::string>());
  std::vector<std::vector<std::string>> rows;
  for (const auto& g : c["rungs"]) {
    const double slice = g.value("periodic_slice", 0.0);
    rows.push_back({g["axis"].get<std::string>(), number(num(g, "time_step") * 1e6, 3),
                    slice > 0 ? number(slice * 1e3, 3) : "whole", g.value("law_precision", "double"),
                    number(num(g, "warmup_revolutions"), 3),
                    number(num(g, "sample_revolutions"), 3),
                    value_pm(num(g, "specific_impact_energy"), num(g, "specific_impact_energy_stderr")),
                    value_pm(num(g, "power"), num(g, "power_stderr")), number(num(g, "energy_relative_error"), 2),
                    number(num(g, "power_relative_error"), 2), number(num(g, "wall_time"), 4),
                    g["reference"].get<bool>() ? "reference" : ""});
  }
  const auto rungs = io::read_rungs(io::JsonNode::parse(c["rungs"].dump(), dir + "/convergence.json"));
  doc.figure(fig.draw("error_vs_wall_time", error_against_wall_time(rungs)), "Relative error of E_W and power against the wall time of each rung");
  doc.heading("The ladder");
  doc.table({"axis", "dt [us]", "slice [mm]", "law", "warm-up [rev]", "sampled [rev]", "E_W [J/(kg s)]", "power [W]", "E_W error", "power error",
             "wall time [s]", ""},
            rows);
  doc.heading("Cheapest rung by target error (run.target_relative_error)");
  if (c.contains("fidelity_by_target") && !c["fidelity_by_target"].empty()) doc.preformatted(c["fidelity_by_target"].dump(2));
  else doc.paragraph("None listed (the ladder is partial, or no rung met the listed targets).");
  add_provenance(doc, {}, c.value("provenance", json::object()), c.value("scene", json()));
  return result;
}

}  // namespace

RunKind detect_run(const std::string& dir) {
  if (!fs::is_directory(dir)) throw NoRun(dir + " is not a directory");
  if (fs::exists(dir + "/convergence.json")) return RunKind::convergence;
  if (fs::exists(dir + "/journal.jsonl") && fs::exists(dir + "/study.resolved.json")) {
    const json resolved = read_json(dir + "/study.resolved.json");
    return resolved.contains("resolved") && resolved["resolved"].value("kind", "") == "sweep" ? RunKind::sweep
                                                                                              : RunKind::optimisation;
  }
  throw NoRun(dir + " holds no millopt run: expected journal.jsonl and study.resolved.json (millopt sweep or optimize) "
                    "or convergence.json (millopt convergence)");
}

ReportResult write_report(const std::string& dir) {
  const RunKind kind = detect_run(dir);
  const json resolved = kind == RunKind::convergence ? json() : read_json(dir + "/study.resolved.json");
  const std::string name = kind == RunKind::convergence ? "Error against run time: " + fs::path(dir).filename().string()
                           : kind == RunKind::sweep     ? "Sweep: " + study_name(resolved, dir)
                                                        : "Optimisation: " + study_name(resolved, dir);
  ReportDocument doc(name);
  Figures fig(dir);
  ReportResult result = kind == RunKind::sweep          ? sweep_report(dir, resolved, doc, fig)
                        : kind == RunKind::optimisation ? optimisation_report(dir, resolved, doc, fig)
                                                        : convergence_report(dir, doc, fig);
  if (fig.enabled())
    for (const auto& e : fs::directory_iterator(dir + "/figures")) result.files.push_back("figures/" + e.path().filename().string());
  io::write_file_atomically(dir + "/report.md", doc.markdown(dir));
  io::write_file_atomically(dir + "/report.html", doc.html(dir));
  result.files.push_back("report.md");
  result.files.push_back("report.html");
  return result;
}

}  // namespace millopt::report
