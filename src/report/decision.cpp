#include "report/decision.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace millopt::report {

std::vector<Standing> Decision::indistinguishable() const {
  std::vector<Standing> out;
  for (const auto& s : ranking)
    if (s.index != recommended.index && !s.distinguishable) out.push_back(s);
  return out;
}

Standing standing_of(const optimizer::RankedDesign& d) {
  return {d.index, d.objective, d.lower95, d.upper95, d.log_sd, d.log_difference, d.log_difference_sd, d.distinguishable};
}

Standing measured_standing(const study::Study& st, const study::Record& r, const study::Record& against) {
  const double sign = st.objective == study::ObjectiveKind::throughput ? -1 : 1;
  const double obj = std::abs(r.predicted->objective), s = r.predicted->objective_log_noise;
  Standing d{r.index, obj, obj * std::exp(-1.96 * s), obj * std::exp(1.96 * s), s, 0, 0, false};
  if (&r != &against) {
    d.log_difference = sign * (std::log(obj) - std::log(std::abs(against.predicted->objective)));
    d.log_difference_sd = std::hypot(s, against.predicted->objective_log_noise);
    d.distinguishable = d.log_difference > 2 * d.log_difference_sd;
  }
  return d;
}

Decision decide(const study::Study& st, const std::vector<study::Record>& records) {
  Decision out;
  std::vector<study::Record> explored;
  std::vector<const study::Record*> confirmed;
  for (const auto& r : records) {
    if (r.proposal.source == "confirm") {
      ++out.confirmed_records;
      if (optimizer::competes(r)) confirmed.push_back(&r);
    } else {
      explored.push_back(r);
    }
  }
  out.exploration_records = static_cast<int>(explored.size());
  std::sort(explored.begin(), explored.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  out.exploration = optimizer::recommend(st, explored, st.optimizer.seed);
  if (out.exploration.found) {
    for (const auto& d : out.exploration.ranking) out.ranking.push_back(standing_of(d));
    out.recommended = out.ranking.front();
    out.basis = "posterior mean of a Gaussian process of ln(objective) over the exploration's records";
    const auto observed = std::count_if(explored.begin(), explored.end(), [](const auto& r) {
      return r.status == study::Status::ok && r.predicted;
    });
    if (st.space.surrogate_dimensions() == 0 || observed < 3) out.basis = "each design's own value and DEM error (no model)";
  }
  if (confirmed.empty()) return out;

  // The confirmed designs on their own measurements: the objective minimised (throughput's is its
  // negative), the differences on ln(objective) with the DEM's errors.
  std::stable_sort(confirmed.begin(), confirmed.end(), [](const auto* a, const auto* b) {
    return std::tie(a->predicted->objective, a->index) < std::tie(b->predicted->objective, b->index);
  });
  const study::Record& b = *confirmed.front();
  out.ranking.clear();
  for (const auto* r : confirmed) out.ranking.push_back(measured_standing(st, *r, b));
  out.recommended = out.ranking.front();
  out.confirmed = true;
  out.basis = "measured at the confirmation fidelity (" + b.fidelity + "), the best of " + std::to_string(confirmed.size()) +
              " confirmed designs; interval from the DEM's error";
  return out;
}

}  // namespace millopt::report
