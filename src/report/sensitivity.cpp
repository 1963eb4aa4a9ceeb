#include "report/sensitivity.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "io/journal.h"
#include "io/record_json.h"
#include "mill/impact_ledger.h"
#include "report/charts.h"
#include "report/resolved_study.h"

namespace millopt::report {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct Scored {
  int index = 0;
  double objective = 0;  // minimised (throughput: its negative)
  double log_noise = 0;  // standard deviation of ln(objective) from the DEM's errors
};

// The study's objective of a design whose Kp is `kp`: Eq. 12 through study::objectives_of, with
// a proportional relation that gives exactly that Kp at this E_W.
double objective_at_kp(study::Study& st, double kp, double ew, double power, double powder_mass) {
  st.relation = {};
  st.relation.a = kp / ew;
  return study::objective_value(st, study::objectives_of(st, ew, 0.0, power, powder_mass));
}

Reranking ranked(const study::Study& st, const std::string& condition, std::vector<Scored> s, int recommended) {
  Reranking out;
  out.condition = condition;
  if (s.empty()) return out;
  std::stable_sort(s.begin(), s.end(), [](const Scored& a, const Scored& b) { return a.objective < b.objective; });
  const auto it = std::find_if(s.begin(), s.end(), [&](const Scored& x) { return x.index == recommended; });
  if (it == s.end()) return out;
  const double sign = st.objective == study::ObjectiveKind::throughput ? -1 : 1;
  out.computed = true;
  out.best = s.front().index;
  out.recommended_rank = static_cast<int>(it - s.begin()) + 1;
  out.log_difference = sign * (std::log(std::abs(it->objective)) - std::log(std::abs(s.front().objective)));
  out.log_difference_sd = std::hypot(it->log_noise, s.front().log_noise);
  out.robust = out.recommended_rank == 1 || out.log_difference <= 2 * out.log_difference_sd;
  return out;
}

std::vector<const study::Record*> competitors_of(const SummaryInput& in, std::size_t count) {
  std::map<int, const study::Record*> at;
  for (const auto& r : *in.records) at[r.index] = &r;
  std::vector<const study::Record*> out;
  for (const auto& s : in.decision->ranking)
    if (out.size() < count) out.push_back(at.at(s.index));
  return out;
}

// The friction runs of a design, relative to the run directory (the study: this and ".json").
std::string friction_run(int index) { return "sensitivity/friction-" + std::to_string(index); }

std::string impact_speed_of(const SummaryInput& in) {
  const json& r = (*in.resolved)["resolved"];
  for (const char* key : {"scene_at_start_point", "scene_at_first_point"})
    if (r.contains(key) && r[key].contains("run") && r[key]["run"].contains("impact_speed"))
      return r[key]["run"]["impact_speed"].get<std::string>();
  return "normal";  // a resolved study from before the key was written: normal was the only reading
}

}  // namespace

std::vector<Reranking> rerankings(const SummaryInput& in) {
  const Decision& d = *in.decision;
  std::vector<Reranking> out;
  if (!d.found()) return out;
  const std::vector<const study::Record*> competitors = competitors_of(in, 10);
  const int recommended = d.recommended.index;
  study::Study st = *in.study;
  const grinding::KpRelation relation = st.relation;

  // The calibration at either edge of its 95 % band.
  const double factor = relation.quantile95();
  for (const double side : {-1.0, 1.0}) {
    std::vector<Scored> s;
    bool reachable = true;
    for (const auto* r : competitors) {
      const double ew = r->measured->specific_impact_energy.mean;
      const double kp = relation.kp(ew) + side * factor * relation.kp_fit_stderr(ew);
      if (!(kp > 0)) {
        reachable = false;
        continue;
      }
      try {
        s.push_back({r->index, objective_at_kp(st, kp, ew, r->measured->power.mean, r->measured->powder_mass), r->predicted->objective_log_noise});
      } catch (const grinding::UnreachableTarget&) {
        reachable = false;
      }
    }
    Reranking x = ranked(st, std::string("calibration at the ") + (side < 0 ? "lower" : "upper") + " edge of its 95 % band", s, recommended);
    if (relation.form == grinding::KpForm::proportional)
      x.note = "one factor on every Kp (proportional form): the ranking cannot change, only the times";
    else if (!reachable)
      x.note = "some designs reach no grinding at this edge";
    out.push_back(x);
  }

  // The other readings of the impact speed: every definition a record carries.
  st.relation = relation;
  const std::string used = impact_speed_of(in);
  const auto reading = [](const study::Measurement& m, mill::ImpactSpeed speed) -> const mill::Estimate& {
    switch (speed) {
      case mill::ImpactSpeed::full: return m.specific_impact_energy_full;
      case mill::ImpactSpeed::full_once: return m.specific_impact_energy_full_once;
      case mill::ImpactSpeed::normal: break;
    }
    return m.specific_impact_energy_normal;
  };
  for (const mill::ImpactSpeed speed : {mill::ImpactSpeed::normal, mill::ImpactSpeed::full, mill::ImpactSpeed::full_once}) {
    const std::string other = mill::impact_speed_name(speed);
    if (other == used) continue;
    Reranking x;
    x.condition = "E_W with the " + other + " impact speed (the study used the " + used + " one)";
    std::vector<Scored> s;
    int missing = 0;
    for (const auto* r : competitors) {
      const mill::Estimate& e = reading(*r->measured, speed);
      if (!(e.mean > 0) || !std::isfinite(e.mean)) {
        ++missing;
        continue;
      }
      try {
        s.push_back({r->index, study::objective_value(st, study::objectives_of(st, e.mean, e.stderr_, r->measured->power.mean, r->measured->powder_mass)),
                     study::objective_log_noise(st, e.mean, e.stderr_, r->measured->power.mean, r->measured->power.stderr_,
                                                r->measured->powder_mass)});
      } catch (const grinding::UnreachableTarget&) {
        ++missing;
      }
    }
    if (relation.form != grinding::KpForm::proportional) {
      x.note = "needs the calibration refitted with the " + other + " reading of its lab runs (millopt calibrate with run.impact_speed \"" +
               other + "\"): a " + grinding::kp_form_name(relation.form) + " relation does not rank the same under a rescaled E_W";
    } else if (missing > 0) {
      x.note = "needs new runs: " + std::to_string(missing) + " of the competing designs have no " + other +
               " reading journaled (run before it was recorded)";
    } else {
      x = ranked(st, x.condition, s, recommended);
      x.note = "a proportional calibration refitted to the other reading rescales every Kp by one factor, so the ranking "
               "needs no new run";
    }
    out.push_back(x);
  }

  // Friction +- 0.1: new runs, read where they have been made.
  if (!friction_swept(*in.resolved)) {
    const double mu = competitors.front()->friction;
    const auto studies = friction_studies(in);
    std::string designs;
    for (std::size_t k = 0; k < competitors.size() && k < 3; ++k) designs += (k ? ", " : "") + record_name(competitors[k]->index);
    for (const double delta : {-0.1, 0.1}) {
      if (!(mu + delta > 0)) continue;  // no friction below zero: the upper condition alone
      Reranking x;
      x.condition = "ball and wall friction " + number(mu + delta, 3) + " (the study: " + number(mu, 3) + ")";
      std::vector<Scored> s;
      for (std::size_t k = 0; k < competitors.size() && k < 3 && !in.dir.empty(); ++k) {
        const std::string journal = in.dir + "/" + friction_run(competitors[k]->index) + "/journal.jsonl";
        if (!fs::exists(journal)) continue;
        for (const auto& j : io::read_journal(journal).records) {
          const study::Record r = j.get<study::Record>();
          if (r.status == study::Status::ok && r.predicted && std::abs(r.friction - (mu + delta)) < 1e-6)
            s.push_back({competitors[k]->index, r.predicted->objective, r.predicted->objective_log_noise});
        }
      }
      if (!s.empty() && s.size() == std::min<std::size_t>(3, competitors.size())) {
        x = ranked(st, x.condition, s, recommended);
        x.note = "from the runs in sensitivity/ (" + designs + " only, at the fidelity of their records)";
      } else {
        x.note = "needs new runs: " + designs + " at friction " + number(mu + delta, 3) + ", at the fidelity of their records ('" +
                 competitors.front()->fidelity + "')";
        x.runs_written = !studies.empty();
      }
      out.push_back(x);
    }
  }
  return out;
}

std::vector<std::pair<std::string, json>> friction_studies(const SummaryInput& in) {
  std::vector<std::pair<std::string, json>> out;
  const json& resolved = *in.resolved;
  if (!in.decision->found() || !resolved.contains("input") || friction_swept(resolved)) return out;
  const json& input = resolved["input"];
  const json& r = resolved["resolved"];
  // Without the calibration file the runs would measure nothing the report can use.
  const std::string calibration = find_calibration_file(in.study->calibration_file, in.dir);
  if (calibration.empty()) return out;
  for (const auto* rec : competitors_of(in, 3)) {
    json s = input;
    for (const char* k : {"$schema", "optimizer", "fidelity", "objective", "constraints", "sweep"}) s.erase(k);
    s["name"] = input.value("name", std::string("study")) + " sensitivity: friction at #" + std::to_string(rec->index);
    s["variables"] = {{"ball_diameter", rec->design.ball_diameter}, {"fin_height", rec->design.fin_height},
                      {"fill", rec->design.fill}, {"speed_fraction", rec->design.speed_fraction}};
    const auto rounded = [](double v) { return std::round(v * 1e6) / 1e6; };  // 0.7, not 0.7000000000000001
    json values = json::array();
    for (const double delta : {-0.1, 0.1})
      if (rec->friction + delta > 0) values.push_back(rounded(rec->friction + delta));
    s["sweep"] = json::array({{{"variable", "friction"}, {"values", values}}});
    // The calibration the run used, relative to the study's folder (studies resolve their paths
    // so), or absolute where there is no run directory.
    const fs::path file = calibration;
    s["calibration"] = in.dir.empty() ? file.string() : file.lexically_relative(fs::absolute(in.dir + "/sensitivity").lexically_normal()).string();
    // The run settings of the record's fidelity: the study's, the fidelity's over them, the
    // revolutions it resolved to, and the record's own slice.
    json run = input.value("run", json::object());
    if (input.contains("fidelity") && input["fidelity"].contains(rec->fidelity) && input["fidelity"][rec->fidelity].contains("run"))
      run.update(input["fidelity"][rec->fidelity]["run"]);
    for (const char* k : {"convergence", "target_relative_error", "periodic_slice", "periodic_slice_diameters"}) run.erase(k);
    if (r.contains(rec->fidelity) && r[rec->fidelity].contains("scene_at_start_point")) {
      const json& fr = r[rec->fidelity]["scene_at_start_point"]["run"];
      for (const char* k : {"warmup_revolutions", "sample_revolutions", "end_correction"})
        if (fr.contains(k)) run[k] = fr[k];
    }
    if (rec->periodic_slice > 0) run["periodic_slice"] = rec->periodic_slice;
    s["run"] = run;
    out.emplace_back(friction_run(rec->index) + ".json", s);
  }
  return out;
}

void add_sensitivity(ReportDocument& doc, const SummaryInput& in) {
  const auto list = rerankings(in);
  if (list.empty()) return;
  doc.heading("Sensitivity: is the choice robust?");
  doc.paragraph("The recommended design and the next of its ranking (at most 10) re-ranked on their own measurements under what "
                "the study could not pin down. Robust: still first, or within 2 standard deviations (the DEM's errors) of the "
                "first.");
  std::vector<std::vector<std::string>> rows;
  for (const auto& x : list) {
    if (!x.computed) {
      rows.push_back({x.condition, "", "", "", "not computed", x.note});
      continue;
    }
    rows.push_back({x.condition, record_name(x.best), std::to_string(x.recommended_rank),
                    x.recommended_rank == 1 ? "-" : difference_text(x.log_difference, x.log_difference_sd), x.robust ? "yes" : "NO",
                    x.note});
  }
  doc.table({"condition", "first under it", "rank of the recommended", "recommended against the first (> 2 sd?)", "robust", "note"}, rows);
  int computed = 0, robust = 0;
  for (const auto& x : list) {
    computed += x.computed;
    robust += x.computed && x.robust;
  }
  std::size_t runs = 0;
  for (const auto& [file, study] : friction_studies(in)) runs += study["sweep"][0]["values"].size();
  if (std::any_of(list.begin(), list.end(), [](const Reranking& x) { return x.runs_written; }))
    doc.paragraph("The friction conditions need " + std::to_string(runs) + " DEM runs, written as sweep studies in " +
                  (in.dir.empty() ? std::string("DIR") : in.dir) +
                  "/sensitivity/ (friction-<record>.json): millopt report DIR --run-sensitivity runs them and writes this report "
                  "again with them. They keep the calibration's Kp(E_W) although it was fitted at the study's friction: the "
                  "question is how the designs' E_W move, not the calibration.");
  const std::string rest = computed == static_cast<int>(list.size()) ? "" : "; the others need what their notes name";
  doc.paragraph(computed == robust ? "Robust under every condition computed here (" + std::to_string(computed) + " of " +
                                         std::to_string(list.size()) + ")" + rest + "."
                                   : "NOT robust under " + std::to_string(computed - robust) + " of the " + std::to_string(computed) +
                                         " conditions computed: the choice depends on what the study assumed.");
}

}  // namespace millopt::report
