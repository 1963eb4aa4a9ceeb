#pragma once
// The study runner: the design loop's schedule-evaluate-journal stages around a proposer
// (optimizer/). It opens the study and its journal, plans tasks (plan.h), hands them to a backend
// (local workers or MPI ranks), turns each simulated record into a prediction, journals it (the
// journal is the single source of truth, written by this process alone) and writes the outputs
// the reports read. `millopt optimize` and `millopt sweep` are this, with their arguments.
#include <string>

namespace millopt::runner {

struct RunOptions {
  std::string command = "optimize";  // "optimize" or "sweep": the kind of study it runs
  std::string study_file, out;
  bool resume = false;
  bool estimate = false;  // print and write the predicted cost, then stop: no journal
  // > 0, with estimate: every ball size priced at this rate [particle-steps/s] instead of probed
  // (a probe of the 300 L rocking mill's 10 mm charge takes about an hour on 2 cores).
  double rate = 0;
  int threads = 0;        // > 0: OpenMP threads per evaluation, over the study's run.threads
  int workers = 0;        // evaluations at once on this machine; 0: the cores over the threads
  // Run although the calibration measured E_W with other settings (every output then says so).
  bool allow_calibration_mismatch = false;
};

// Runs (or resumes) the study; returns the exit status (cli/exit_codes.h). Under mpirun with
// more than one rank, rank 0 coordinates and the others evaluate.
int run_study(const RunOptions& options);

}  // namespace millopt::runner
