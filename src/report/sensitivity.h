#pragma once
// Is the choice robust? The recommendation's competitors re-ranked on their own measurements
// under what the study could not pin down: the calibration at either edge of its 95 % band
// (each record carries E_W, and the calibration gives Kp with its band: no new runs), E_W read
// with the other impact speed (each record carries both readings: no new runs for a
// proportional calibration), and the ball friction +- 0.1 (new runs, which the report lists).
#include <string>
#include <vector>

#include "report/decision_summary.h"

namespace millopt::report {

struct Reranking {
  std::string condition;            // "calibration at the lower edge of its 95 % band"
  bool computed = false;            // false: needs what `note` says
  int best = -1;                    // the record ranked first under the condition
  int recommended_rank = 0;         // 1-based rank of the recommended record
  double log_difference = 0, log_difference_sd = 0;  // recommended against `best`, relative
  bool robust = false;              // first, or within 2 standard deviations of the first
  std::string note;
  bool runs_written = false;        // needs runs that the report wrote as studies (friction_studies)
};

// The competitors: the recommended design and the next of its ranking (at most 10); the
// friction conditions from the runs of friction_studies where they have been made.
std::vector<Reranking> rerankings(const SummaryInput& in);

// The runs the friction conditions need, as sweep studies to run with millopt sweep: one per
// design (the first three competitors), the study as given with that design fixed and the
// friction swept over the study's value +- 0.1, at the fidelity of the design's record. By file
// name: sensitivity/friction-<record>.json, its output in sensitivity/friction-<record>/.
std::vector<std::pair<std::string, nlohmann::json>> friction_studies(const SummaryInput& in);

void add_sensitivity(ReportDocument& doc, const SummaryInput& in);

}  // namespace millopt::report
