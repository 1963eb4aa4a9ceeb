// A trade-off sweep: every point of the study's sweep evaluated in a fixed order, each journaled
// before the next starts; resumable by index like the optimiser (design_evaluation.h).
#include "cli/sweep_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli/design_evaluation.h"
#include "cli/exit_codes.h"
#include "io/atomic_file.h"
#include "io/scene_json.h"
#include "io/summary_json.h"
#include "sweep.h"

namespace millopt::cli {

namespace {

struct SweepOptions {
  std::string study_file, out;
  bool resume = false;
  int threads = 0;
};

// The point's values by variable name, as journaled (motion by its label).
nlohmann::json point_json(const optimizer::Sweep& sweep, const std::vector<double>& point) {
  nlohmann::json p = nlohmann::json::object();
  for (std::size_t k = 0; k < point.size(); ++k) {
    const auto& axis = sweep.axes[k];
    const char* name = optimizer::sweep_variable_name(axis.variable);
    if (axis.variable == optimizer::SweepVariable::motion) p[name] = axis.label(point[k]);
    else p[name] = point[k];
  }
  return p;
}

nlohmann::json axes_json(const optimizer::Sweep& sweep) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& axis : sweep.axes) {
    nlohmann::json labels = nlohmann::json::array();
    for (double v : axis.values) labels.push_back(axis.label(v));
    a.push_back({{"variable", optimizer::sweep_variable_name(axis.variable)},
                 {"unit", optimizer::sweep_variable_unit(axis.variable)}, {"values", axis.values}, {"labels", labels}});
  }
  return a;
}

// The sweep's own part of study.resolved.json.
nlohmann::json sweep_json(const optimizer::Study& st, std::size_t points) {
  const auto first = optimizer::scene_of_point(st.space, st.fixed, *st.sweep, st.sweep->points().front());
  return {{"kind", "sweep"}, {"sweep", axes_json(*st.sweep)}, {"fixed", design_json(st.fixed)}, {"points", points},
          {"scene_at_first_point", io::scene_to_json(first.scene)}};
}

std::string summary_markdown(const optimizer::Study& st, const std::vector<nlohmann::json>& records, std::size_t total,
                             const std::string& out) {
  std::ostringstream md;
  md << "# Sweep: " << st.name << "\n\n";
  if (st.calibration_illustrative)
    md << "**The calibration is ILLUSTRATIVE (not measured): grinding times only show how the tool works.**\n\n";
  if (records.size() < total)
    md << "**Partial: " << records.size() << " of " << total << " points; resume with --resume.**\n\n";
  md << "| point | ";
  for (const auto& a : st.sweep->axes) md << optimizer::sweep_variable_name(a.variable) << " | ";
  md << "E_W [J/(kg s)] | power [W] | Kp [s^-0.5] | grinding time [s] | specific energy [kWh/t] |\n|---|";
  for (std::size_t k = 0; k < st.sweep->axes.size(); ++k) md << "---|";
  md << "---|---|---|---|---|\n";
  for (const auto& r : records) {
    md << "| " << r["index"] << " | ";
    for (const auto& a : st.sweep->axes) {
      const auto& v = r["point"][optimizer::sweep_variable_name(a.variable)];
      md << (v.is_string() ? v.get<std::string>() : a.label(v.get<double>())) << " | ";
    }
    if (r["status"] == "failed") {
      md << "failed: " << r["reason"].get<std::string>() << " | | | | |\n";
      continue;
    }
    char row[300];
    std::snprintf(row, sizeof row, "%.4g +- %.2g | %.4g +- %.2g | ", r["specific_impact_energy"].get<double>(),
                  r["specific_impact_energy_stderr"].get<double>(), r["power"].get<double>(), r["power_stderr"].get<double>());
    md << row;
    if (r["status"] != "ok") {  // measured, but no grinding prediction
      md << "no prediction: " << r["reason"].get<std::string>() << " | | |\n";
      continue;
    }
    std::snprintf(row, sizeof row, "%.4g +- %.2g | %.4g +- %.2g | %.4g |\n", r["kp"].get<double>(),
                  r["kp_stderr"].get<double>(), r["grinding_time"].get<double>(), r["grinding_time_stderr"].get<double>(),
                  r["specific_energy"].get<double>());
    md << row;
  }
  md << "\nEvery point: evaluations.csv; the journal: journal.jsonl; charge snapshots: points/; "
        "the report with plots: millopt report " << out << "\n";
  return md.str();
}

int sweep(const SweepOptions& o) {
  auto opened = open_study("sweep", o.study_file, o.out, o.resume, o.threads, true);
  if (const int* code = std::get_if<int>(&opened)) return *code;
  OpenStudy& open = std::get<OpenStudy>(opened);
  // Named references, not a structured binding: the lambdas below capture them, which C++20 allows
  // but clang before 16 (Debian 12 has 14) refuses.
  const optimizer::Study& study = open.study;
  const std::string& hash = open.hash;
  const auto& journal = open.journal;
  const auto points = study.sweep->points();
  std::printf("millopt sweep %s: study \"%s\" (%s), %zu points%s\n", o.study_file.c_str(), study.name.c_str(), hash.c_str(),
              points.size(), study.calibration_illustrative ? " (ILLUSTRATIVE calibration)" : "");
  if (!journal->records().empty()) std::printf("resuming: %zu points in the journal\n", journal->records().size());
  io::write_file_atomically(o.out + "/study.resolved.json", resolved_study_json(open, sweep_json(study, points.size()), study.space.base.run.seed).dump(2) + "\n");
  std::filesystem::create_directories(o.out + "/points");

  JournaledEvaluations evaluations(*journal);
  int code = exit_ok;
  const auto start = std::chrono::steady_clock::now();
  try {
    const InterruptScope interrupts;
    for (const auto& point : points) {
      const nlohmann::json key = {{"point", point_json(*study.sweep, point)}};
      const int index = evaluations.count();
      const nlohmann::json r = evaluations.next(key, [&] {
        const auto p = optimizer::scene_of_point(study.space, study.fixed, *study.sweep, point);
        char snapshot[64];
        std::snprintf(snapshot, sizeof snapshot, "/points/%03d-charge.csv", index);
        return evaluate_design(study, p.design, p.scene, o.out + snapshot);
      });
      if (evaluations.replayed() > index) continue;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const int done_now = evaluations.count() - evaluations.replayed();
      std::string outcome = r["status"] == "failed"
                                ? "failed: " + r["reason"].get<std::string>()
                                : "E_W " + std::to_string(r["specific_impact_energy"].get<double>()) + " J/(kg s)";
      if (r["status"] == "no_prediction") outcome += "; no prediction: " + r["reason"].get<std::string>();
      char line[512];
      std::snprintf(line, sizeof line, "point %d of %zu: %s -> %s; ETA %.0f s", index + 1, points.size(), key["point"].dump().c_str(),
                    outcome.c_str(), elapsed / done_now * static_cast<double>(points.size() - evaluations.count()));
      print_progress(line);
    }
  } catch (const Interrupted&) {
    std::printf("\ninterrupted after %zu points; the journal is consistent. Resume with:\n  millopt sweep %s --out %s --resume\n",
                journal->records().size(), o.study_file.c_str(), o.out.c_str());
    code = 130;
  }
  std::printf("\n");
  std::vector<std::string> leading;
  for (const auto& a : study.sweep->axes) leading.push_back(optimizer::sweep_variable_name(a.variable));
  io::write_file_atomically(o.out + "/evaluations.csv", evaluations_csv(journal->records(), leading));
  io::write_file_atomically(o.out + "/summary.md", summary_markdown(study, journal->records(), points.size(), o.out));
  const nlohmann::json state = {{"study", study.name}, {"kind", "sweep"}, {"complete", journal->records().size() == points.size()},
                                {"points", points.size()}, {"points_done", journal->records().size()},
                                {"axes", axes_json(*study.sweep)},
                                {"provenance", io::provenance_json(study.space.base.run.threads, study.space.base.run.seed)}};
  io::write_file_atomically(o.out + "/sweep.json", state.dump(2) + "\n");
  std::printf("wrote %s/evaluations.csv, summary.md, sweep.json; make the report with: millopt report %s\n", o.out.c_str(),
              o.out.c_str());
  return code;
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Evaluate a study's sweep of one or two variables (a trade-off table)");
  cmd->add_option("study", o->study_file, "Study file with a \"sweep\" section (JSON)")->required();
  cmd->add_option("--out", o->out, "Output directory: journal.jsonl, evaluations.csv, sweep.json, points/")->required();
  cmd->add_flag("--resume", o->resume, "Continue the sweep journaled in --out");
  cmd->add_option("--threads", o->threads, "Threads per evaluation (part of the study's identity)")->check(CLI::Range(1, 256));
  cmd->callback([o] { throw CLI::RuntimeError(sweep(*o)); });
}

}  // namespace millopt::cli
