// The overnight job: NLopt over the free design variables, one DEM evaluation per design, every
// evaluation journaled before the next starts, resumable by replaying the optimiser against the
// journal (NLopt is deterministic given the same answers, so the replay retraces the same path).
#include "cli/optimize_command.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "build_info.h"
#include "cli/design_evaluation.h"
#include "cli/exit_codes.h"
#include "dem/numerical_failure.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/calibration_json.h"
#include "io/journal.h"
#include "io/scene_json.h"
#include "io/study_json.h"
#include "io/summary_json.h"
#include "mill/filling.h"
#include "mill/mill_run.h"
#include "mill/stability.h"
#include "nlopt_driver.h"
#include "study.h"

namespace millopt::cli {

namespace {

struct OptimizeOptions {
  std::string study_file, out;
  bool resume = false;
  int threads = 0;
};

// The optimiser's evaluations: NLopt may ask for a point again (the start after the noise probe,
// constraint calls), answered from memory without a new journal entry.
class Evaluator {
 public:
  Evaluator(const optimizer::Study& study, io::Journal& journal, int total)
      : study_(study), journal_(journal), total_(total), start_(std::chrono::steady_clock::now()) {}

  nlohmann::json evaluate(const std::vector<double>& x, double ball_choice) {
    const auto key = std::make_pair(ball_choice, x);
    if (const auto hit = seen_.find(key); hit != seen_.end()) return hit->second;
    const int replayed_before = journal_.replayed();
    nlohmann::json r = journal_.next({{"x", x}, {"ball_diameter_choice", ball_choice}}, [&] {
      const optimizer::Design d = study_.space.design_of(x, ball_choice);
      return evaluate_design(study_, d, study_.space.scene_of(d));
    });
    if (journal_.replayed() == replayed_before) progress(r);
    seen_.emplace(key, r);
    return r;
  }

 private:
  void progress(const nlohmann::json& rec) {
    if (rec["status"] == "ok" && rec["feasible"] == true && rec["objective"].get<double>() < best_) best_ = rec["objective"];
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int next = journal_.count(), done_now = next - journal_.replayed();
    const double eta = done_now > 0 ? elapsed / done_now * std::max(0, total_ - next) : 0;
    const std::string outcome =
        rec["status"] == "ok"
            ? std::to_string(rec["objective"].get<double>()) + (rec["feasible"] == true ? "" : " (infeasible)")
        : rec["status"] == "no_prediction"
            ? "E_W " + std::to_string(rec["specific_impact_energy"].get<double>()) + ", no prediction: " + rec["reason"].get<std::string>()
            : "failed: " + rec["reason"].get<std::string>();
    char line[512];
    std::snprintf(line, sizeof line, "evaluation %d of at most %d: d %.1f mm, fin %.1f mm, J %.3f, N/Nc %.3f -> %s; best %s; ETA %.0f s",
                  next, total_, rec["design"]["ball_diameter"].get<double>() * 1e3,
                  rec["design"]["fin_height"].get<double>() * 1e3, rec["design"]["fill"].get<double>(),
                  rec["design"]["speed_fraction"].get<double>(), outcome.c_str(),
                  std::isfinite(best_) ? std::to_string(best_).c_str() : "none yet", eta);
    print_progress(line);
  }

  const optimizer::Study& study_;
  JournaledEvaluations journal_;
  int total_;
  double best_ = INFINITY;
  std::chrono::steady_clock::time_point start_;
  std::map<std::pair<double, std::vector<double>>, nlohmann::json> seen_;
};

// The optimisation's own part of study.resolved.json.
nlohmann::json optimisation_json(const optimizer::Study& st, int per_choice) {
  const auto& sp = st.space;
  nlohmann::json vars = nlohmann::json::object();
  const auto var = [](const optimizer::Variable& v) {
    if (v.fixed) return nlohmann::json(*v.fixed);
    if (!v.values.empty()) return nlohmann::json{{"values", v.values}};
    return nlohmann::json{{"min", v.min}, {"max", v.max}};
  };
  vars["ball_diameter"] = var(sp.ball_diameter);
  vars["fin_height"] = var(sp.fin_height);
  vars["fill"] = var(sp.fill);
  vars["speed_fraction"] = var(sp.speed_fraction);
  mill::MillScene example = sp.scene_of(sp.design_of(sp.start(), sp.ball_diameter_choices().front()));
  return {{"variables", vars}, {"free_variables", sp.free_names()}, {"evaluations_per_ball_diameter", per_choice},
          {"objective", optimizer::objective_name(st.objective)}, {"max_power", st.max_power},
          {"max_ball_mass", st.max_ball_mass},
          {"optimizer", {{"algorithm", st.optimizer.algorithm}, {"local_algorithm", st.optimizer.local_algorithm},
                         {"max_evaluations", st.optimizer.max_evaluations}, {"seed", st.optimizer.seed},
                         {"x_tolerance_relative", st.optimizer.x_tolerance_relative}}},
          {"scene_at_start_point", io::scene_to_json(example)}};
}

// A short timed probe of the start design: particle-steps per second, times the steps of a
// full evaluation, gives the cost of one and of the whole study (printed, not journaled).
void estimate_cost(const optimizer::Study& st, int total) {
  mill::MillScene s = st.space.scene_of(st.space.design_of(st.space.start(), st.space.ball_diameter_choices().front()));
  mill::resolve_auto_time_step(s);
  const double full_steps = (s.run.settle_time + (s.run.warmup_revolutions + s.run.sample_revolutions) *
                                                     s.revolution_period()) / s.run.time_step;
  mill::MillScene probe = s;
  probe.run.settle_time = 200 * s.run.time_step;
  probe.run.warmup_revolutions = 0;
  probe.run.batch_revolutions = 100 * s.run.time_step / s.revolution_period();
  probe.run.sample_revolutions = 2;
  if (probe.rocking) probe.run.batch_revolutions = 100 * s.run.time_step * probe.rocking->frequency;
  try {
    const mill::MillResult r = mill::run_mill(probe);
    const double one = full_steps * s.balls.count / r.particle_steps_per_second;
    std::printf("estimate: %.3g s per evaluation (%d balls, %.3g steps, %.3g particle-steps/s), %.2g h for %d evaluations\n",
                one, s.balls.count, full_steps, r.particle_steps_per_second, one * total / 3600, total);
  } catch (const std::exception& e) {
    std::printf("estimate: the probe of the start design failed (%s)\n", e.what());
  }
}

// The human-readable twin of best.json.
std::string summary_markdown(const optimizer::Study& st, const nlohmann::json& best, bool complete) {
  std::ostringstream md;
  md << "# Optimisation: " << st.name << "\n\n";
  if (st.calibration_illustrative)
    md << "**The calibration is ILLUSTRATIVE (not measured): grinding times only show how the tool works.**\n\n";
  if (!complete) md << "**Partial: the study was interrupted; resume it with --resume.**\n\n";
  md << "Objective: " << optimizer::objective_name(st.objective) << "; evaluations: " << best["evaluations"] << ".\n\n";
  md << "| rank | ball [mm] | fin [mm] | J | N/Nc | E_W [J/(kg s)] | Kp [s^-0.5] | grinding time [s] | power [W] | specific energy [kWh/t] |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  int rank = 1;
  for (const auto& r : best["top_designs"]) {
    char row[400];
    std::snprintf(row, sizeof row, "| %d | %.1f | %.1f | %.3f | %.3f | %.4g +- %.2g | %.4g +- %.2g | %.4g +- %.2g | %.4g +- %.2g | %.4g |\n",
                  rank++, r["design"]["ball_diameter"].get<double>() * 1e3, r["design"]["fin_height"].get<double>() * 1e3,
                  r["design"]["fill"].get<double>(), r["design"]["speed_fraction"].get<double>(),
                  r["specific_impact_energy"].get<double>(), r["specific_impact_energy_stderr"].get<double>(),
                  r["kp"].get<double>(), r["kp_stderr"].get<double>(), r["grinding_time"].get<double>(),
                  r["grinding_time_stderr"].get<double>(), r["power"].get<double>(), r["power_stderr"].get<double>(),
                  r["specific_energy"].get<double>());
    md << row;
  }
  md << "\nEvery evaluation: evaluations.csv; the journal: journal.jsonl; the resolved study: study.resolved.json.\n";
  return md.str();
}

int optimize(const OptimizeOptions& o) {
  auto opened = open_study("optimize", o.study_file, o.out, o.resume, o.threads, false);
  if (const int* code = std::get_if<int>(&opened)) return *code;
  OpenStudy& open = std::get<OpenStudy>(opened);
  // Named references, not a structured binding: the lambdas below capture them, which C++20 allows
  // but clang before 16 (Debian 12 has 14) refuses.
  const optimizer::Study& study = open.study;
  const std::string& hash = open.hash;
  const auto& journal = open.journal;

  const auto choices = study.space.ball_diameter_choices();
  const int per_choice = std::max(1, study.optimizer.max_evaluations / static_cast<int>(choices.size()));
  const bool continuous = !study.space.free_names().empty();
  const int total = continuous ? per_choice * static_cast<int>(choices.size()) : static_cast<int>(choices.size());
  std::printf("millopt optimize %s: study \"%s\" (%s), %s over %zu ball size%s x {%s}: at most %d evaluations%s\n",
              o.study_file.c_str(), study.name.c_str(), hash.c_str(), study.optimizer.algorithm.c_str(), choices.size(),
              choices.size() == 1 ? "" : "s", [&] {
                std::string s;
                for (const auto& n : study.space.free_names()) s += (s.empty() ? "" : ", ") + n;
                return s;
              }().c_str(), total, study.calibration_illustrative ? " (ILLUSTRATIVE calibration)" : "");
  if (!journal->records().empty()) std::printf("resuming: %zu evaluations in the journal are replayed\n", journal->records().size());
  io::write_file_atomically(o.out + "/study.resolved.json", resolved_study_json(open, optimisation_json(study, per_choice), study.optimizer.seed).dump(2) + "\n");
  estimate_cost(study, total);
  std::fflush(stdout);

  Evaluator evaluator(study, *journal, total);
  int code = exit_ok;
  try {
    const InterruptScope interrupts;
    for (double choice : choices) {
      if (!continuous) {
        evaluator.evaluate({}, choice);
        continue;
      }
      double worst = 0;  // failed designs score worse than every design seen so far
      optimizer::OptimizerSettings settings = study.optimizer;
      settings.max_evaluations = per_choice;
      // The start point first: its standard error sets the stopping tolerance above the noise.
      const nlohmann::json first = evaluator.evaluate(study.space.start(), choice);
      if (first["status"] == "ok") {
        const double relative = first["grinding_time_stderr"].get<double>() / first["grinding_time"].get<double>();
        settings.f_tolerance_absolute = 2.0 * relative * std::abs(first["objective"].get<double>());
      }
      // Constraints go to NLopt where the algorithm takes them, and are a penalty otherwise.
      const bool native = optimizer::algorithm_takes_constraints(settings.algorithm);
      std::vector<optimizer::Constraint> constraints;
      const auto limit = [&](const char* key, double bound) {
        return [&, key, bound](const std::vector<double>& x) {
          const nlohmann::json r = evaluator.evaluate(x, choice);  // answered from memory
          return r["status"] == "ok" && r.contains(key) ? r[key].get<double>() - bound : std::abs(bound);
        };
      };
      if (native && study.max_power > 0) constraints.push_back({"max_power", limit("power", study.max_power), 0.0});
      if (native && study.max_ball_mass > 0) constraints.push_back({"max_ball_mass", limit("ball_mass", study.max_ball_mass), 0.0});
      optimizer::minimize(
          [&](const std::vector<double>& x) {
            const nlohmann::json r = evaluator.evaluate(x, choice);
            if (r["status"] != "ok") return worst > 0 ? 2 * worst : 1e12;
            const double v = r["objective"].get<double>();
            const double penalised = r["feasible"] == true || native ? v : v + std::abs(v);
            worst = std::max(worst, std::abs(penalised));
            return penalised;
          },
          study.space.lower(), study.space.upper(), study.space.start(), settings, constraints);
    }
  } catch (const Interrupted&) {
    std::printf("interrupted after %zu evaluations; the journal is consistent. Resume with:\n  millopt optimize %s --out %s --resume\n",
                journal->records().size(), o.study_file.c_str(), o.out.c_str());
    code = 130;
  }
  if (::isatty(1)) std::printf("\n");

  // Results from the journal: best overall, best per ball size, the top designs.
  std::vector<nlohmann::json> ok;
  for (const auto& r : journal->records())
    if (r["status"] == "ok" && r["feasible"] == true) ok.push_back(r);
  std::sort(ok.begin(), ok.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a["objective"].get<double>() < b["objective"].get<double>();
  });
  nlohmann::json per_size = nlohmann::json::object();
  for (const auto& r : ok) {
    const std::string key = std::to_string(r["design"]["ball_diameter"].get<double>());
    if (!per_size.contains(key)) per_size[key] = r;
  }
  nlohmann::json top = nlohmann::json::array();
  for (const auto& r : ok) {
    bool distinct = true;
    for (const auto& t : top)
      distinct = distinct && (std::abs(t["design"]["fill"].get<double>() - r["design"]["fill"].get<double>()) > 0.01 ||
                              std::abs(t["design"]["speed_fraction"].get<double>() - r["design"]["speed_fraction"].get<double>()) > 0.01 ||
                              std::abs(t["design"]["fin_height"].get<double>() - r["design"]["fin_height"].get<double>()) > 1e-3 ||
                              t["design"]["ball_diameter"] != r["design"]["ball_diameter"]);
    if (distinct && top.size() < 5) top.push_back(r);
  }
  io::write_file_atomically(o.out + "/evaluations.csv", evaluations_csv(journal->records()));
  nlohmann::json best = {{"study", study.name}, {"objective_kind", optimizer::objective_name(study.objective)},
                         {"complete", code == exit_ok}, {"evaluations", journal->records().size()},
                         {"calibration_illustrative", study.calibration_illustrative},
                         {"best_per_ball_diameter", per_size}, {"top_designs", top},
                         {"provenance", io::provenance_json(study.space.base.run.threads, study.optimizer.seed)}};
  if (!ok.empty()) {
    best.update(ok.front());
    best["design"] = ok.front()["design"];
  }
  io::write_file_atomically(o.out + "/best.json", best.dump(2) + "\n");
  io::write_file_atomically(o.out + "/summary.md", summary_markdown(study, best, code == exit_ok));
  if (ok.empty()) {
    std::printf("no feasible design among %zu evaluations\n", journal->records().size());
    return code == exit_ok ? exit_numerical_failure : code;
  }
  const auto& b = ok.front();
  std::printf("best design: ball %.1f mm, fin %.1f mm, J %.3f, N/Nc %.3f: E_W %.4g +- %.2g J/(kg s), Kp %.4g s^-0.5, "
              "grinding time %.4g +- %.2g s, power %.4g W\nwrote %s/best.json, evaluations.csv, journal.jsonl\n",
              b["design"]["ball_diameter"].get<double>() * 1e3, b["design"]["fin_height"].get<double>() * 1e3,
              b["design"]["fill"].get<double>(), b["design"]["speed_fraction"].get<double>(),
              b["specific_impact_energy"].get<double>(), b["specific_impact_energy_stderr"].get<double>(),
              b["kp"].get<double>(), b["grinding_time"].get<double>(), b["grinding_time_stderr"].get<double>(),
              b["power"].get<double>(), o.out.c_str());
  return code;
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  auto o = std::make_shared<OptimizeOptions>();
  CLI::App* cmd = app.add_subcommand("optimize", "Find the best mill designs for a study (NLopt over DEM evaluations)");
  cmd->add_option("study", o->study_file, "Study file (JSON)")->required();
  cmd->add_option("--out", o->out, "Output directory: journal.jsonl, best.json, evaluations.csv")->required();
  cmd->add_flag("--resume", o->resume, "Continue the study journaled in --out");
  cmd->add_option("--threads", o->threads, "Threads per evaluation (part of the study's identity)")->check(CLI::Range(1, 256));
  cmd->callback([o] { throw CLI::RuntimeError(optimize(*o)); });
}

}  // namespace millopt::cli
