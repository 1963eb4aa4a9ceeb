// `millopt optimize` and `millopt sweep`: their arguments, then the study runner (runner/).
#include <CLI/CLI.hpp>
#include <memory>

#include "cli/optimize_command.h"
#include "cli/sweep_command.h"
#include "runner/study_runner.h"

namespace millopt::cli {

namespace {

void add_study_command(CLI::App& app, const char* name, const char* what, const char* outputs) {
  auto o = std::make_shared<runner::RunOptions>();
  o->command = name;
  CLI::App* cmd = app.add_subcommand(name, what);
  cmd->add_option("study", o->study_file, "Study file (JSON)")->required();
  cmd->add_option("--out", o->out, outputs)->required();
  cmd->add_flag("--resume", o->resume, "Continue the study journaled in --out (on any number of workers, ranks or threads)");
  CLI::Option* estimate = cmd->add_flag("--estimate", o->estimate,
                                        "Probe each ball size, print the predicted wall time and write --out/estimate.json; runs nothing");
  cmd->add_option("--rate", o->rate,
                  "With --estimate: price every ball size at this many particle-steps per second instead of probing it "
                  "(the work of each size is exact; measured rates: bench/README.md)")
      ->check(CLI::PositiveNumber)
      ->needs(estimate);
  cmd->add_option("--threads", o->threads, "OpenMP threads per evaluation (default: the study's run.threads)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--workers", o->workers,
                  "Evaluations at once on this machine (default: the cores over the threads; under mpirun: the ranks)")
      ->check(CLI::Range(1, 4096));
  cmd->add_flag("--allow-calibration-mismatch", o->allow_calibration_mismatch,
                "Run although the calibration measured E_W with other settings than the study (docs/calibration.md); "
                "every output then says so");
  cmd->callback([o] { throw CLI::RuntimeError(runner::run_study(*o)); });
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  add_study_command(app, "optimize", "Find the best mill designs for a study (surrogate or NLopt over DEM evaluations)",
                    "Output directory: journal.jsonl, best.json, summary.md, evaluations.csv");
}

void add_sweep_command(CLI::App& app) {
  add_study_command(app, "sweep", "Evaluate a study's sweep of up to four variables (a trade-off table)",
                    "Output directory: journal.jsonl, evaluations.csv, summary.md, sweep.json, points/");
}

}  // namespace millopt::cli
