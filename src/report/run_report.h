#pragma once
// `millopt report DIR`: a report of the run that DIR holds — a sweep, an optimisation or a
// convergence ladder, finished or not — as report.html (self-contained) and report.md with the
// figures in DIR/figures. Without gnuplot the figures are left out and the report says so; the
// tables carry the same values.
#include <stdexcept>
#include <string>
#include <vector>

namespace millopt::report {

enum class RunKind { sweep, optimisation, convergence };

class NoRun : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Which run `dir` holds; NoRun naming what was looked for when it holds none.
RunKind detect_run(const std::string& dir);

struct ReportResult {
  RunKind kind;
  bool partial = false;
  bool plotted = false;            // gnuplot was there
  std::vector<std::string> files;  // written, relative to dir
};

// Writes the report (atomically, file by file). Throws NoRun, or std::runtime_error for a
// damaged run directory (a journal that does not parse, a missing resolved study).
ReportResult write_report(const std::string& dir);

}  // namespace millopt::report
