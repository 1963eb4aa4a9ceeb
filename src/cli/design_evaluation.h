#pragma once
// Journaled DEM evaluations of mill designs, shared by `millopt optimize` and `millopt sweep`:
// the study and its journal opened the same way, one evaluation turned into one journal record
// the same way, interruption and resume handled the same way.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <variant>
#include <string>
#include <vector>

#include "io/journal.h"
#include "mill/mill_scene.h"
#include "study.h"

namespace millopt::cli {

nlohmann::json design_json(const optimizer::Design& d);  // round-trips bit-identically

// A study with its journal in the output directory, checked against the study's identity (the
// study text, its calibration file and the thread count). `threads` > 0 overrides the study;
// `sweep`: the command runs sweep studies (else optimisation studies), and refuses the other kind.
struct OpenStudy {
  optimizer::Study study;
  nlohmann::json input;  // the study file as parsed
  std::string hash;
  std::unique_ptr<io::Journal> journal;
};
// Returns the exit status on failure (the message printed, prefixed by `command`).
std::variant<OpenStudy, int> open_study(const std::string& command, const std::string& study_file, const std::string& out,
                                        bool resume, int threads, bool sweep);

// study.resolved.json of an optimisation or a sweep: the input, then under "resolved" the pot
// from the volume, the grinding target, the calibration and `specific` (the kind's own keys),
// then the provenance.
nlohmann::json resolved_study_json(const OpenStudy& s, nlohmann::json specific, std::uint32_t seed);

// SIGINT/SIGTERM while it lives: the first asks the run to stop before its next evaluation,
// a second leaves at once (the journal is whole after every line).
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  static bool requested();
};
struct Interrupted {};

// Simulates one design and returns its record: the design and scene facts, then status "ok" with
// E_W, power, Kp, time to target, specific energy, collision rates and spectrum;
// "no_prediction" with what the DEM measured (E_W, power, collisions) but no Kp or grinding time,
// and the reason (E_W far outside the calibration, unreachable target); or "failed" with the
// reason (unstable step, too soft, charge does not fit, blow-up). Only "ok" is feasible.
// `snapshot_path` non-empty: the charge at the start of sampling is written there as CSV, in the
// world frame.
nlohmann::json evaluate_design(const optimizer::Study& study, const optimizer::Design& d, mill::MillScene scene,
                               const std::string& snapshot_path = {});

// Evaluations in call order against the journal: evaluation k of a resumed run is answered from
// record k after checking that its key matches; new ones are computed and journaled.
class JournaledEvaluations {
 public:
  explicit JournaledEvaluations(io::Journal& journal) : journal_(journal) {}
  // `key` is merged into the record (with "index"); throws Interrupted before computing when
  // an interrupt was requested, and std::runtime_error when the journal disagrees.
  nlohmann::json next(const nlohmann::json& key, const std::function<nlohmann::json()>& compute);
  int count() const { return next_; }
  int replayed() const { return replayed_; }

 private:
  io::Journal& journal_;
  int next_ = 0, replayed_ = 0;
};

// evaluations.csv: index, status, the `leading` swept variables (from the record's "point"),
// the design and every figure.
std::string evaluations_csv(const std::vector<nlohmann::json>& records, const std::vector<std::string>& leading = {});

// One updating line on a terminal, plain log lines otherwise.
void print_progress(const std::string& line);

}  // namespace millopt::cli
