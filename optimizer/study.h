#pragma once
// A study: the design space, the grinding target and calibration, the objective and
// constraints, and the optimiser's settings. Read from JSON by src/io/study_json.cpp.
#include <optional>
#include <string>

#include "design_space.h"
#include "grinding/kinetics.h"
#include "grinding/kp_relation.h"
#include "nlopt_driver.h"
#include "sweep.h"

namespace millopt::optimizer {

enum class ObjectiveKind { grinding_time, specific_energy, throughput };
const char* objective_name(ObjectiveKind k);

struct GrindingTarget {
  double initial_d50 = 0;  // D_0 [m]
  double target_d50 = 0;   // [m]
  double limit_ratio = 0.135;
};

struct Study {
  std::string name;
  DesignSpace space;
  GrindingTarget grinding;
  grinding::KpRelation relation;  // from the calibration file
  bool calibration_illustrative = false;
  std::string calibration_file;
  ObjectiveKind objective = ObjectiveKind::grinding_time;
  double max_power = 0;       // [W]; 0: no constraint
  double max_ball_mass = 0;   // [kg]; 0: no constraint
  OptimizerSettings optimizer;
  // A sweep study (millopt sweep) instead of an optimisation: the swept variables, and the
  // others' fixed values (the swept ones in `fixed` hold their first value).
  std::optional<Sweep> sweep;
  Design fixed;
};

// What one evaluation gives, from E_W (with its standard error) and the power.
struct Objectives {
  double kp = 0, kp_stderr = 0;              // [s^-0.5]
  double grinding_time = 0, grinding_time_stderr = 0;  // to the target D50 [s]
  double specific_energy = 0;                // power x time / powder mass [kWh/t]
  double throughput = 0;                     // powder mass / grinding time [kg/h]
};

// Kp from the calibration, then Eq. 12 to the target. Throws grinding::UnreachableTarget when
// Kp <= 0 or the target cannot be reached.
Objectives objectives_of(const Study& study, double specific_impact_energy, double specific_impact_energy_stderr,
                         double power, double powder_mass);
// The number NLopt minimises (throughput is maximised).
double objective_value(const Study& study, const Objectives& o);

}  // namespace millopt::optimizer
