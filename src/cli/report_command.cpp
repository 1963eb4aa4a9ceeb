#include "cli/report_command.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "report/run_report.h"
#include "runner/exit_codes.h"
#include "runner/study_runner.h"

namespace millopt::cli {

namespace {

struct ReportOptions {
  std::string dir;
  bool run_sensitivity = false;
  int workers = 0;
};

// The sweeps the report wrote for its sensitivity section (sensitivity/<name>.json), each run or
// resumed into sensitivity/<name>/ with the calibration kept although it was fitted at another
// friction (that is what the condition asks). Returns the first non-zero exit status, or 0.
int run_sensitivity_sweeps(const ReportOptions& o, const report::ReportResult& written) {
  for (const auto& file : written.files) {
    if (file.rfind("sensitivity/", 0) != 0 || !file.ends_with(".json")) continue;
    runner::RunOptions run;
    run.command = "sweep";
    run.study_file = o.dir + "/" + file;
    run.out = o.dir + "/" + file.substr(0, file.size() - 5);
    run.resume = std::filesystem::exists(run.out + "/journal.jsonl");
    run.workers = o.workers;
    run.allow_calibration_mismatch = true;
    std::printf("sensitivity: millopt sweep %s --out %s%s\n", run.study_file.c_str(), run.out.c_str(), run.resume ? " --resume" : "");
    std::fflush(stdout);
    if (const int rc = runner::run_study(run); rc != exit_ok) return rc;
  }
  return exit_ok;
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand("report", "Write report.html and report.md for a sweep, optimisation or convergence run");
  cmd->add_option("dir", o->dir, "Output directory of millopt sweep, optimize or convergence")->required();
  cmd->add_flag("--run-sensitivity", o->run_sensitivity,
                "Run (or resume) the DEM runs the sensitivity section needs (DIR/sensitivity/*.json, sweeps of the friction "
                "at the fidelity of the designs' records), then write the report again with them");
  cmd->add_option("--workers", o->workers, "With --run-sensitivity: evaluations at once (default: the cores over the threads)")
      ->check(CLI::Range(1, 4096));
  cmd->callback([o] {
    try {
      report::ReportResult r = report::write_report(o->dir);
      if (o->run_sensitivity) {
        if (const int rc = run_sensitivity_sweeps(*o, r); rc != exit_ok) throw CLI::RuntimeError(rc);
        r = report::write_report(o->dir);
      }
      std::printf("wrote %s/report.html and report.md (%zu files)%s%s\n", o->dir.c_str(), r.files.size(),
                  r.partial ? "; the run is PARTIAL" : "", r.plotted ? "" : "; gnuplot not found: tables only");
      throw CLI::RuntimeError(exit_ok);
    } catch (const report::NoRun& e) {
      std::cerr << "millopt report: " << e.what() << '\n';
      throw CLI::RuntimeError(exit_invalid_input);
    }
  });
}

}  // namespace millopt::cli
