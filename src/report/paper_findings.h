#pragma once
// The paper's findings for the figures its sweeps reproduce (the paper's own words, Results 1-3
// and 6), each with a check that our sweep's E_W, with its errors, either shows it
// ("reproduced"), shows the opposite beyond 2 standard deviations ("not reproduced"), or cannot
// tell ("within noise").
//
// The findings are a table keyed by the study's name (its part before " ("), not a field of the
// study JSON: the study is the run's input, and its text enters the journal's study hash (a new
// field would make every committed sweep refuse to resume) and the strict study schema; the
// finding is the paper's, fixed, and belongs beside the other quotations of the paper in the code.
#include <string>
#include <vector>

#include "report/report_document.h"
#include "study/record.h"

namespace millopt::report {

enum class Verdict { reproduced, not_reproduced, within_noise };
const char* verdict_name(Verdict v);

// One point of a sweep: its coordinates by variable (labels as the journal writes them: numbers
// printed to 4 digits, "tumbling"/"rocking" for motion) and its E_W.
struct SweepPoint {
  std::vector<std::pair<std::string, std::string>> at;
  double x = 0;  // the coordinate along the claim's axis
  double ew = 0, ew_error = 0;
};

enum class Claim {
  rises,          // E_W rises along the axis, first to last, with no significant step down
  falls,          // the same, falling
  flat,           // every point within `tolerance` of the curve's mean ("substantially the same")
  maximum_at,     // the largest E_W at axis value `value`
  above_first,    // every point after the first above it (fins against none)
  equal_between,  // two curves agree within `tolerance` at axis value `value`
  spread_larger,  // the curve's spread along the axis exceeds every other curve's
};

struct Finding {
  std::string figure;  // "Fig. 11"
  std::string quote;   // the paper's words, verbatim
  std::string reading; // how a quote about another quantity is read as one about E_W ("" none)
  Claim claim;
  std::string axis;    // the swept variable the claim runs along
  // The curve the claim is about: the other swept variables' labels ("speed_fraction" = "0.8");
  // for equal_between, the second curve's in `versus`.
  std::vector<std::pair<std::string, std::string>> curve, versus;
  double value = 0;          // maximum_at, equal_between
  double tolerance = 0.10;   // flat, equal_between: relative to the mean
  double above = -1;         // flat: only the points with an axis value above this
};

// The findings for a study ("paper-60L-fin-height (Fig. 11)"); empty for studies the table lacks.
std::vector<Finding> paper_findings(const std::string& study_name);

struct Assessment {
  Verdict verdict = Verdict::within_noise;
  std::string ours;  // what our points show, with their errors
};
Assessment assess(const Finding& f, const std::vector<SweepPoint>& points);

// The side-by-side section: the paper's finding and ours, with the verdict, for a sweep's records.
void add_paper_comparison(ReportDocument& doc, const std::string& study_name, const std::vector<study::Record>& records);

}  // namespace millopt::report
