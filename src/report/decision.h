#pragma once
// The answer a process engineer takes from a study: the recommended design, how sure it is,
// which designs cannot be told apart from it, and what limits it. Computed from the journal's
// records alone, so that best.json (runner/outputs.h) and the report (report/run_report.h) give
// the same answer from the same records.
//
// Where the study confirms, the answer is the best confirmed design (measured at the
// confirmation fidelity, its interval from the DEM's error); otherwise the exploration's best
// posterior mean among the feasible designs (optimizer/recommendation.h). A sweep has no model:
// each point stands on its own value and noise.
#include <string>
#include <vector>

#include "optimizer/recommendation.h"
#include "study/record.h"
#include "study/study.h"

namespace millopt::report {

// One competing design against the recommended one.
struct Standing {
  int index = -1;            // the record
  double objective = 0;      // in the objective's units (throughput: a positive kg/h)
  double lower95 = 0, upper95 = 0;
  double log_sd = 0;         // relative standard deviation of the objective
  // The difference from the recommended design, relative (positive: worse), and its standard
  // deviation; distinguishable when it exceeds 2 standard deviations.
  double log_difference = 0, log_difference_sd = 0;
  bool distinguishable = false;
};

struct Decision {
  Standing recommended;             // index -1: no feasible design
  std::string basis;                // how the answer was reached, in words
  bool confirmed = false;           // measured at the confirmation fidelity
  std::vector<Standing> ranking;    // the answer's competitors on its own basis, best first (it included)
  optimizer::Recommendation exploration;  // the exploration's model ranking (empty for a sweep without a model)
  int exploration_records = 0, confirmed_records = 0;

  bool found() const { return recommended.index >= 0; }
  // The designs of `ranking` that cannot be told apart from the recommended one.
  std::vector<Standing> indistinguishable() const;
};

// `records` in any order; exploration and confirmation told apart by their proposal's source.
Decision decide(const study::Study& study, const std::vector<study::Record>& records);

// A design against another on their own measurements (the DEM's errors of ln objective).
Standing measured_standing(const study::Study& study, const study::Record& r, const study::Record& against);

// The exploration's ranked design as a Standing.
Standing standing_of(const optimizer::RankedDesign& d);

}  // namespace millopt::report
