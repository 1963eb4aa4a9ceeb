#pragma once
// A study: the design space, the grinding target and calibration, the objective and
// constraints, the fidelities and the optimiser's settings. Plain structs with units and
// defaults; read and checked by src/io/study_json.cpp, proposed from by optimizer/, run by
// runner/.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "grinding/kinetics.h"
#include "grinding/kp_relation.h"
#include "study/design_space.h"
#include "study/sweep.h"

namespace millopt::study {

// pareto: grinding time against specific energy, both minimised; the answer is the
// non-dominated set.
enum class ObjectiveKind { grinding_time, specific_energy, throughput, pareto };
const char* objective_name(ObjectiveKind k);
const char* objective_unit(ObjectiveKind k);  // of the number minimised ("s", "kWh/t", "kg/h")

// How the optimiser proposes designs.
struct OptimizerSettings {
  // "surrogate" (a Gaussian process over every design variable, optimizer/surrogate.h), or an
  // NLopt algorithm name without the NLOPT_ prefix (one run per listed ball diameter, the
  // budget shared between them, one evaluation at a time).
  std::string algorithm = "surrogate";
  std::string local_algorithm = "LN_BOBYQA";  // NLopt: MLSL's and AUGLAG's local search
  int max_evaluations = 60;                   // exploration budget, initial design included
  std::uint32_t seed = 1;                     // of every random choice the optimiser makes
  double x_tolerance_relative = 1e-3;         // NLopt: stop when steps are smaller than this fraction
  // Surrogate only.
  int initial_designs = 0;      // space-filling start (Latin hypercube); 0: 2 (d + 1), d = dimensions
  int batch_size = 1;           // designs proposed before the results of the previous ones (in flight)
  std::string acquisition = "nei";  // "ei", "aei", "eqi" or "nei" (optimizer/acquisition.h)
  bool cost_aware = true;       // expected improvement per predicted unit of work (cost cooling)
  // Stop exploring when the largest expected improvement is below this fraction of the noise
  // standard deviation (0: run the whole budget).
  double stop_improvement = 0.02;
  bool is_surrogate() const { return algorithm == "surrogate"; }
};
// True when NLopt knows the name (e.g. "LN_BOBYQA", "GN_DIRECT_L", "G_MLSL_LDS").
bool nlopt_algorithm_known(const std::string& name);

// One fidelity of the DEM: the run settings every design is simulated with at that level.
struct Fidelity {
  std::string name = "study";  // "explore", "confirm", or "study" (single fidelity)
  mill::RunSettings run;
  // A periodic slice of this many ball diameters (0: run.periodic_slice as given); capped at the
  // pot length, where the whole pot is run.
  double slice_diameters = 0.0;
  // Relative error of E_W and power this fidelity was chosen for (from a convergence table;
  // 0: not stated). The surrogate adds it to each record's noise.
  double relative_error = 0.0;
};

struct GrindingTarget {
  double initial_d50 = 0;  // D_0 [m]
  double target_d50 = 0;   // [m]
  double limit_ratio = 0.135;
};

struct Study {
  std::string name;
  std::string file;  // the study file, as given
  DesignSpace space;
  GrindingTarget grinding;
  grinding::KpRelation relation;  // from the calibration file
  bool calibration_illustrative = false;
  std::string calibration_file;
  // The calibration against the E_W this study measures (io::match_study_calibration): whether
  // it records its definition, each differing setting with both values (the runner refuses
  // them unless --allow-calibration-mismatch, and then every output says so), and notes.
  bool calibration_definition_known = false;
  std::vector<std::string> calibration_mismatches, calibration_notes;
  ObjectiveKind objective = ObjectiveKind::grinding_time;
  double max_power = 0;       // [W]; 0: no constraint
  double max_ball_mass = 0;   // [kg]; 0: no constraint
  OptimizerSettings optimizer;
  // Explore at one fidelity; with `confirm`, re-evaluate the best `confirm_designs` designs at
  // the other before they are reported.
  Fidelity explore;
  std::optional<Fidelity> confirm;
  int confirm_designs = 3;
  // [s] of wall time between two checkpoints of a running evaluation (runner/checkpoint.h), so
  // that a run stopped mid-way continues it on --resume; 0: none. Not part of the study's
  // identity: a resume may change it.
  double checkpoint_interval = 600;
  // A sweep study (millopt sweep) instead of an optimisation: the swept variables, and the
  // others' fixed values (the swept ones in `fixed` hold their first value).
  std::optional<Sweep> sweep;
  Design fixed;
};

// What one evaluation gives, from E_W (with its standard error) and the power.
struct Objectives {
  double kp = 0, kp_stderr = 0;              // [s^-0.5]
  double grinding_time = 0, grinding_time_stderr = 0;  // to the target D50 [s]
  // 95 % intervals of the grinding time [s], KpPrediction's two through Eq. 12: the mean relation
  // at this design (the calibration's coefficients and the design's E_W error) and a new mill
  // (also the scatter of single mills about the relation). Upper end +inf where the interval's
  // Kp reaches 0.
  std::array<double, 2> grinding_time_mean95{0, 0}, grinding_time_new_mill95{0, 0};
  double specific_energy = 0;                // power x time / powder mass [kWh/t]
  double throughput = 0;                     // powder mass / grinding time [kg/h]
};

// Kp from the calibration, then Eq. 12 to the target. Throws grinding::UnreachableTarget when
// Kp <= 0 or the target cannot be reached.
Objectives objectives_of(const Study& study, double specific_impact_energy, double specific_impact_energy_stderr,
                         double power, double powder_mass);
// The number the optimiser minimises (throughput is maximised: its negative; pareto: the time).
double objective_value(const Study& study, const Objectives& o);
// Standard deviation of ln(objective) that the DEM's standard errors of E_W and power give
// (the calibration's own error left out: it is common to every design).
double objective_log_noise(const Study& study, double specific_impact_energy, double specific_impact_energy_stderr,
                           double power, double power_stderr, double powder_mass);
// The scene of a design at a fidelity: the design space's scene with the fidelity's run
// settings (the threads kept) and its slice.
mill::MillScene scene_at(const Study& study, const Design& d, const Fidelity& fidelity);

}  // namespace millopt::study
