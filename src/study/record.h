#pragma once
// One evaluation of a study, as it travels down the design loop once: proposed (optimizer/),
// simulated and predicted (runner/), journaled (io/journal.h, one JSON mapping in
// io/record_json.h), reported (report/). A typed struct, so that a renamed field is a compile
// error and not a silent null in some room that reads it by its string key.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/impact_sink.h"
#include "mill/mill_run.h"
#include "study/design_space.h"

namespace millopt::study {

enum class Status { ok, no_prediction, failed };
const char* status_name(Status s);

// Where a design came from, and from what: a resumed run recomputes the same proposal from
// the same records, and the journal says which records those were.
struct Provenance {
  std::string source;        // "initial", "acquisition", "nlopt", "sweep", "confirm"
  int proposed_from = 0;     // the records with index < proposed_from were complete and used
  std::vector<int> pending;  // indices proposed but not complete, believed at their predicted value
  // The surrogate's view of the design when proposed (NaN where it had none).
  double acquisition = NAN, predicted_objective = NAN, predicted_sd = NAN;
  double predicted_work = NAN;  // predicted particle-steps, the acquisition's cost [-]
};

// The coordinate of a sweep point along one axis, as journaled ("motion" by its label).
struct SweepCoordinate {
  std::string variable;
  double value = 0;
  std::string label;  // non-empty for motion: "tumbling" or "rocking"
};

// What the DEM measured.
struct Measurement {
  mill::Estimate specific_impact_energy;  // [J/(kg s)], with the study's impact speed
  // Every definition, whatever the study's (docs/physics.md, "E_W: which speed Eq. 10 counts"),
  // so that a journal answers "would the ranking change with another one"; NaN in a record
  // journaled before full_once and the dissipation were recorded.
  mill::Estimate specific_impact_energy_normal, specific_impact_energy_full;
  mill::Estimate specific_impact_energy_full_once{NAN, NAN}, specific_dissipation_normal{NAN, NAN};
  mill::Estimate power;                   // [W]
  double swing_power = 0;                 // [W]
  double powder_mass = 0;                 // [kg]
  double sampled_time = 0;                // [s]
  int batches = 0;
  long steps = 0;                         // of the whole run
  int simulated_balls = 0;                // of the slice when the run was sliced
  double max_overlap_ratio = 0, energy_balance_relative_error = 0;
  std::vector<std::string> warnings;
  std::array<double, dem::contact_kind_count> collision_rate{};  // [1/s] by kind
  double collision_rate_total = 0;                                // [1/s]
  std::vector<double> spectrum_lower_edge, spectrum_rate;         // [J], [1/s]: the non-empty bins
};

// What the calibration and Eq. 12 make of the measurement.
struct Prediction {
  double kp = 0, kp_stderr = 0;                        // [s^-0.5]
  double grinding_time = 0, grinding_time_stderr = 0;  // [s]
  // 95 % intervals of the grinding time [s] (study::Objectives): the mean relation's, and a new
  // mill's (the scatter of mills about the relation too). NaN in journals written before them.
  std::array<double, 2> grinding_time_mean95{NAN, NAN}, grinding_time_new_mill95{NAN, NAN};
  double specific_energy = 0;                          // [kWh/t]
  double throughput = 0;                               // [kg/h]
  double objective = 0;                                // the study's objective, minimised
  // Standard deviation of ln(objective) from the DEM's errors alone (E_W and power), not the
  // calibration's: the noise between designs that the surrogate sees.
  double objective_log_noise = 0;
  bool extrapolated = false;  // E_W outside the calibrated range
};

struct Record {
  int index = 0;
  Design design;
  double ball_diameter_choice = NAN;  // NLopt runs: the enumerated ball size the run belongs to
  std::vector<double> x;              // NLopt runs: the vector NLopt asked for
  std::vector<SweepCoordinate> point; // sweeps
  Provenance proposal;
  std::string fidelity = "study";     // the level's name
  double fidelity_relative_error = 0; // its stated relative error (Fidelity::relative_error)
  double periodic_slice = 0;          // [m] as run; 0: the whole pot
  std::uint32_t seed = 0;
  int threads = 0;
  // The design's scene.
  int balls = 0;
  double pot_diameter = 0, pot_length = 0, critical_speed_rpm = 0, ball_mass = 0, friction = 0;
  bool rocking = false;
  double time_step = NAN, stability_limit = NAN, steps_per_contact = NAN;
  Status status = Status::failed;
  std::string reason;  // failed or no_prediction
  bool feasible = false;
  std::optional<Measurement> measured;   // absent when failed
  std::optional<Prediction> predicted;   // present when ok
  double wall_time = 0;                  // [s]
  std::string build;                     // git describe of the program that ran it
};

}  // namespace millopt::study
