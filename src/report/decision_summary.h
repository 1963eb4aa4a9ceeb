#pragma once
// The top of an optimisation's or a sweep's report, on one screen: the recommended design with
// its grinding time and interval, specific energy, throughput, power and ball mass; the designs
// that cannot be told apart from it; and what limits the answer (the calibration's range and
// kind, the fidelity explored and confirmed, the parameters the study assumes, a partial run).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "report/decision.h"
#include "report/report_document.h"

namespace millopt::report {

struct SummaryInput {
  const study::Study* study = nullptr;
  const nlohmann::json* resolved = nullptr;  // study.resolved.json
  const std::vector<study::Record>* records = nullptr;
  const Decision* decision = nullptr;
  bool sweep = false, partial = false;
  std::string dir;  // the run directory (where the sensitivity's own runs go); "" in tests
};

// What limits the answer, one sentence each, most serious first.
std::vector<std::string> limits_of(const SummaryInput& in);

void add_decision_summary(ReportDocument& doc, const SummaryInput& in);

// A ranking's column: how a design differs from the one it is compared with ("+4.1 % ± 1.3 %,
// yes" where the difference exceeds 2 standard deviations, "no" where it does not).
std::string difference_text(double log_difference, double log_difference_sd);

}  // namespace millopt::report
