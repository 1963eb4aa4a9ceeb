#include "cli/convergence_command.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <span>
#include <sstream>

#include "build_info.h"
#include "runner/exit_codes.h"
#include "runner/parallel_for.h"
#include "dem/numerical_failure.h"
#include "io/atomic_file.h"
#include "io/convergence_json.h"
#include "io/input_error.h"
#include "io/plot.h"
#include "io/scene_json.h"
#include "io/summary_json.h"
#include "mill/convergence.h"
#include "mill/filling.h"
#include "mill/stability.h"
#include "report/charts.h"

namespace millopt::cli {

namespace {

struct ConvergenceOptions {
  std::string scene_file;
  std::string out_dir;
  int threads = 0;
  int workers = 0;  // runs at once; 0: the cores over the threads
};

constexpr double target_errors[] = {0.01, 0.02, 0.05, 0.1};

std::string csv(const std::vector<mill::Rung>& rungs) {
  std::ostringstream o;
  o.precision(10);
  o << "axis,time_step_s,time_step_factor,periodic_slice_m,law_precision,warmup_revolutions,sample_revolutions,specific_impact_energy_J_per_kg_s,"
       "specific_impact_energy_stderr,power_W,power_stderr,wall_time_s,energy_deviation,power_deviation,"
       "energy_relative_error,power_relative_error,reference\n";
  for (const auto& g : rungs)
    o << g.axis << ',' << g.time_step << ',' << g.time_step_factor << ',' << g.periodic_slice << ','
      << dem::law_precision_name(g.law_precision) << ',' << g.warmup_revolutions << ',' << g.sample_revolutions << ',' << g.specific_impact_energy.mean << ',' << g.specific_impact_energy.stderr_ << ','
      << g.power.mean << ',' << g.power.stderr_ << ',' << g.wall_time << ',' << g.energy_deviation << ','
      << g.power_deviation << ',' << g.energy_relative_error << ',' << g.power_relative_error << ','
      << (g.reference ? 1 : 0) << '\n';
  return o.str();
}

std::string markdown(const std::string& scene_file, const mill::MillScene& scene, const std::vector<mill::Rung>& rungs,
                     bool complete, bool plotted) {
  std::ostringstream o;
  char line[512];
  o << "# Error against run time: " << scene_file << "\n\n";
  if (!complete) o << "**Partial: the slice, precision and time-step runs have not finished.**\n\n";
  std::snprintf(line, sizeof line, "%d balls, %.1f rpm, %d thread(s); millopt %s (%s).\n\n", scene.balls.count,
                scene.speed_rpm, scene.run.threads, build_info::version, build_info::git_describe);
  o << line;
  o << "Deviation: from the reference rung of the same axis (sampling: 2 warm-up + 8 sampled revolutions at the auto "
       "step; time step: auto/4; slice: the whole pot at 1 warm-up + 2 samples, auto step; law precision: the law in "
       "double at 1 warm-up + 2 samples, auto step). Relative error: the larger of |deviation| and the standard error, over the "
       "reference value. One sampled revolution has no standard error. Wall time: stepping only, settling included; "
       "sampling rungs are cut from one run and cost the settling plus the revolutions they use.\n\n";
  o << (plotted ? "![error against wall time](error_vs_wall_time.png)\n\n" : "*(gnuplot not available: plot omitted)*\n\n");
  o << "| axis | dt [us] | slice [mm] | law | warm-up | samples | E_W [J/(kg s)] | dev. | power [W] | dev. | rel. error E_W | rel. error power | wall [s] |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : rungs) {
    const std::string slice = g.periodic_slice > 0 ? std::to_string(static_cast<int>(std::lround(g.periodic_slice * 1e3))) : "whole";
    std::snprintf(line, sizeof line, "| %s%s | %.3g | %s | %s | %d | %d | %.4g +- %.2g | %+.3g | %.4g +- %.2g | %+.3g | %.2f %% | %.2f %% | %.0f |\n",
                  g.axis.c_str(), g.reference ? " (ref.)" : "", g.time_step * 1e6, slice.c_str(),
                  dem::law_precision_name(g.law_precision), g.warmup_revolutions,
                  g.sample_revolutions, g.specific_impact_energy.mean, g.specific_impact_energy.stderr_, g.energy_deviation,
                  g.power.mean, g.power.stderr_, g.power_deviation, 100 * g.energy_relative_error,
                  100 * g.power_relative_error, g.wall_time);
    o << line;
  }
  if (complete) {
    o << "\n## Cheapest fidelity by target error (`run.target_relative_error`)\n\n"
         "| target | dt factor | slice [mm] | law | warm-up | samples | predicted error | predicted wall [s] |\n|---|---|---|---|---|---|---|---|\n";
    for (double t : target_errors) {
      const auto f = mill::cheapest_meeting(rungs, t);
      if (!f) {
        std::snprintf(line, sizeof line, "| %.0f %% | none of the rungs meets it | | | | | | |\n", 100 * t);
      } else {
        std::snprintf(line, sizeof line, "| %.0f %% | %.3g | %s | %s | %d | %d | %.2f %% | %.0f |\n", 100 * t, f->time_step_factor,
                      f->periodic_slice > 0 ? std::to_string(std::lround(f->periodic_slice * 1e3)).c_str() : "whole",
                      dem::law_precision_name(f->law_precision), f->warmup_revolutions, f->sample_revolutions, 100 * f->relative_error, f->wall_time);
      }
      o << line;
    }
  }
  o << "\nSlices: periodic along the axis, no end plates; they hold their share of the balls and powder, and "
       "their power is scaled to the whole pot (docs/reference/scene.md, run.periodic_slice). Law precision: the contact law's arithmetic "
       "(docs/reference/scene.md, run.law_precision); a single pair of runs, so its deviation is mostly the two runs' own scatter.\n";
  return o.str();
}

void write_outputs(const ConvergenceOptions& o, const mill::MillScene& scene, const std::vector<mill::Rung>& rungs,
                   bool complete) {
  const bool plotted = io::plot_png(report::error_against_wall_time(rungs), o.out_dir + "/error_vs_wall_time.png");
  nlohmann::json choices = nlohmann::json::array();
  for (double t : target_errors) {
    const auto f = mill::cheapest_meeting(rungs, t);
    if (complete && f)
      choices.push_back({{"target_relative_error", t}, {"time_step_factor", f->time_step_factor},
                         {"warmup_revolutions", f->warmup_revolutions}, {"sample_revolutions", f->sample_revolutions},
                         {"periodic_slice", f->periodic_slice}, {"law_precision", dem::law_precision_name(f->law_precision)},
                         {"relative_error", f->relative_error}, {"wall_time", f->wall_time}});
  }
  io::write_file_atomically(o.out_dir + "/convergence.csv", csv(rungs));
  io::write_file_atomically(o.out_dir + "/convergence.md", markdown(o.scene_file, scene, rungs, complete, plotted));
  io::write_file_atomically(
      o.out_dir + "/convergence.json",
      nlohmann::json{{"complete", complete}, {"rungs", io::rungs_json(rungs)}, {"fidelity_by_target", choices},
                     {"scene", io::scene_to_json(scene)}, {"provenance", io::provenance_json(scene.run.threads, scene.run.seed)}}
              .dump(2) + "\n");
}

int convergence(ConvergenceOptions o) {
  mill::MillScene scene;
  try {
    scene = io::load_scene_file(o.scene_file, {});
  } catch (const io::InputError& e) {
    std::cerr << "millopt convergence: invalid scene: " << e.what() << '\n';
    return exit_invalid_input;
  }
  if (o.threads > 0) scene.run.threads = o.threads;
  if (o.out_dir.empty()) o.out_dir = "results/runs/" + std::filesystem::path(o.scene_file).stem().string() + "-convergence";
  const double auto_dt = mill::analyse_stability(scene).auto_time_step;
  io::prepare_output_directory(o.out_dir);
  try {
    // The ladder's runs are independent: the sampling run (10 revolutions), the slices, the other
    // precision and the finer steps, `--workers` at once. Tables are written after each run once
    // the sampling run, which every axis needs, is in.
    const std::span<const double> finer(mill::ladder_time_step_factors + 1, std::size(mill::ladder_time_step_factors) - 1);
    const std::vector<double> slices = mill::ladder_slices(scene);
    std::vector<mill::MillScene> runs = {mill::sampling_run_scene(scene, auto_dt)};
    std::vector<std::string> what = {"sampling run (10 revolutions)"};
    for (double length : slices) {
      runs.push_back(mill::slice_run_scene(scene, auto_dt, length));
      what.push_back("periodic slice run, " + std::to_string(length) + " m");
    }
    runs.push_back(mill::precision_run_scene(scene, auto_dt));
    what.push_back(std::string("contact law in ") + dem::law_precision_name(runs.back().run.law_precision) + " precision");
    for (double f : finer) {  // the auto rung itself is cut from the sampling run
      runs.push_back(mill::time_step_run_scene(scene, f * auto_dt));
      what.push_back("time-step run at " + std::to_string(f * auto_dt) + " s");
    }
    const int workers = o.workers > 0 ? o.workers : runner::default_workers(scene.run.threads);
    std::printf("millopt convergence %s: auto step %.3g s; %zu runs, %d at once\n", o.scene_file.c_str(), auto_dt, runs.size(),
                std::min<int>(workers, static_cast<int>(runs.size())));
    std::fflush(stdout);
    std::vector<std::optional<mill::MillResult>> results(runs.size());
    const std::size_t first_slice = 1, precision = 1 + slices.size(), first_step = precision + 1;
    const auto write = [&] {
      if (!results[0]) return;
      std::vector<std::pair<double, mill::MillResult>> step_runs, slice_runs;
      for (std::size_t k = 0; k < slices.size(); ++k)
        if (results[first_slice + k]) slice_runs.emplace_back(slices[k], *results[first_slice + k]);
      for (std::size_t k = 0; k < finer.size(); ++k)
        if (results[first_step + k]) step_runs.emplace_back(finer[k] * auto_dt, *results[first_step + k]);
      bool all = true;
      for (const auto& r : results) all = all && r.has_value();
      write_outputs(o, scene, mill::ladder(*results[0], auto_dt, step_runs, slice_runs, scene.run.law_precision,
                                           results[precision] ? &*results[precision] : nullptr), all);
    };
    runner::parallel_for(
        static_cast<int>(runs.size()), workers, [&](int k) { results[k] = mill::run_mill(runs[k]); },
        [&](int k) {
          std::printf("done: %s\n", what[k].c_str());
          std::fflush(stdout);
          write();
        });
  } catch (const mill::ChargeDoesNotFit& e) {
    std::cerr << "millopt convergence: invalid scene: " << o.scene_file << ": /balls: " << e.what() << '\n';
    return exit_invalid_input;
  } catch (const dem::NumericalFailure& e) {
    std::cerr << "millopt convergence: " << e.what() << '\n';
    return exit_numerical_failure;
  }
  std::printf("wrote %s/convergence.{csv,md,json}\n", o.out_dir.c_str());
  return exit_ok;
}

}  // namespace

void add_convergence_command(CLI::App& app) {
  auto o = std::make_shared<ConvergenceOptions>();
  CLI::App* cmd = app.add_subcommand("convergence", "Error of E_W and power against run time over a ladder of fidelities");
  cmd->add_option("scene", o->scene_file, "Scene file (JSON), as for simulate")->required();
  cmd->add_option("--out", o->out_dir, "Output directory (default results/runs/<scene name>-convergence)");
  cmd->add_option("--threads", o->threads, "Threads (overrides run.threads)")->check(CLI::Range(1, 256));
  cmd->add_option("--workers", o->workers, "Runs of the ladder at once (default: the cores over the threads)")->check(CLI::Range(1, 4096));
  cmd->callback([o] { throw CLI::RuntimeError(convergence(*o)); });
}

}  // namespace millopt::cli
