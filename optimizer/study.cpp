#include "study.h"

#include <cmath>

#include "grinding/kinetics.h"

namespace millopt::optimizer {

const char* objective_name(ObjectiveKind k) {
  switch (k) {
    case ObjectiveKind::grinding_time: return "grinding_time";
    case ObjectiveKind::specific_energy: return "specific_energy";
    case ObjectiveKind::throughput: return "throughput";
  }
  return "?";
}

Objectives objectives_of(const Study& s, double ew, double ew_se, double power, double powder_mass) {
  Objectives o;
  o.kp = s.relation.kp(ew);
  o.kp_stderr = std::hypot(s.relation.slope(ew) * ew_se, s.relation.kp_fit_stderr(ew));
  if (!(o.kp > 0))
    throw grinding::UnreachableTarget("the calibration gives Kp = " + std::to_string(o.kp) + " at E_W = " +
                                      std::to_string(ew) + " J/(kg s): no grinding");
  const grinding::GrindingCurveModel m{s.grinding.initial_d50, s.grinding.limit_ratio * s.grinding.initial_d50, o.kp};
  o.grinding_time = m.time_to(s.grinding.target_d50);                  // paper Eq. 12
  o.grinding_time_stderr = 2.0 * o.grinding_time * o.kp_stderr / o.kp;  // t ~ Kp^-2
  o.specific_energy = power * o.grinding_time / powder_mass / 3.6e3;  // J/kg -> kWh/t
  o.throughput = powder_mass / o.grinding_time * 3600.0;               // kg/h
  return o;
}

double objective_value(const Study& s, const Objectives& o) {
  switch (s.objective) {
    case ObjectiveKind::grinding_time: return o.grinding_time;
    case ObjectiveKind::specific_energy: return o.specific_energy;
    case ObjectiveKind::throughput: return -o.throughput;
  }
  return 0;
}

}  // namespace millopt::optimizer
