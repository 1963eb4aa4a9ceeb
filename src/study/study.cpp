#include "study/study.h"

#include <nlopt.h>

#include <cmath>
#include <limits>

#include "grinding/kinetics.h"

namespace millopt::study {

const char* objective_name(ObjectiveKind k) {
  switch (k) {
    case ObjectiveKind::grinding_time: return "grinding_time";
    case ObjectiveKind::specific_energy: return "specific_energy";
    case ObjectiveKind::throughput: return "throughput";
    case ObjectiveKind::pareto: return "pareto";
  }
  return "?";
}

bool nlopt_algorithm_known(const std::string& name) {
  return !name.empty() && static_cast<int>(nlopt_algorithm_from_string(name.c_str())) >= 0;
}

const char* objective_unit(ObjectiveKind k) {
  switch (k) {
    case ObjectiveKind::grinding_time:
    case ObjectiveKind::pareto: return "s";
    case ObjectiveKind::specific_energy: return "kWh/t";
    case ObjectiveKind::throughput: return "kg/h";
  }
  return "?";
}

Objectives objectives_of(const Study& s, double ew, double ew_se, double power, double powder_mass) {
  Objectives o;
  const grinding::KpPrediction kp = s.relation.predict(ew, ew_se);
  o.kp = kp.kp;
  o.kp_stderr = kp.mean_stderr;
  if (!(o.kp > 0))
    throw grinding::UnreachableTarget("the calibration gives Kp = " + std::to_string(o.kp) + " at E_W = " +
                                      std::to_string(ew) + " J/(kg s): no grinding");
  const auto time_at = [&](double rate) {  // paper Eq. 12
    if (!(rate > 0)) return std::numeric_limits<double>::infinity();
    const grinding::GrindingCurveModel m{s.grinding.initial_d50, s.grinding.limit_ratio * s.grinding.initial_d50, rate};
    return m.time_to(s.grinding.target_d50);
  };
  o.grinding_time = time_at(o.kp);
  o.grinding_time_stderr = 2.0 * o.grinding_time * o.kp_stderr / o.kp;  // t ~ Kp^-2
  // The time falls as Kp rises: the interval's ends swap.
  o.grinding_time_mean95 = {time_at(kp.mean_interval[1]), time_at(kp.mean_interval[0])};
  o.grinding_time_new_mill95 = {time_at(kp.new_mill_interval[1]), time_at(kp.new_mill_interval[0])};
  o.specific_energy = power * o.grinding_time / powder_mass / 3.6e3;  // J/kg -> kWh/t
  o.throughput = powder_mass / o.grinding_time * 3600.0;               // kg/h
  return o;
}

double objective_value(const Study& s, const Objectives& o) {
  switch (s.objective) {
    case ObjectiveKind::grinding_time:
    case ObjectiveKind::pareto: return o.grinding_time;
    case ObjectiveKind::specific_energy: return o.specific_energy;
    case ObjectiveKind::throughput: return -o.throughput;
  }
  return 0;
}

double objective_log_noise(const Study& s, double ew, double ew_se, double power, double power_se, double powder_mass) {
  const auto value = [&](double e, double p) {
    const Objectives o = objectives_of(s, e, 0.0, p, powder_mass);
    return std::log(s.objective == ObjectiveKind::throughput ? o.throughput : objective_value(s, o));
  };
  const double centre = value(ew, power);
  double d_ew = 0, d_power = 0;
  try {  // central differences over one standard error; one-sided where a side cannot be predicted
    d_ew = ew_se > 0 ? 0.5 * (value(ew + ew_se, power) - value(ew - ew_se, power)) : 0.0;
  } catch (const grinding::UnreachableTarget&) {
    d_ew = value(ew + ew_se, power) - centre;
  }
  if (power_se > 0 && power > power_se) d_power = 0.5 * (value(ew, power + power_se) - value(ew, power - power_se));
  return std::hypot(d_ew, d_power);
}

mill::MillScene scene_at(const Study& s, const Design& d, const Fidelity& f) {
  mill::MillScene scene = s.space.scene_of(d);
  const int threads = scene.run.threads;
  scene.run = f.run;
  scene.run.threads = threads;
  if (f.slice_diameters > 0) set_slice_in_diameters(scene, f.slice_diameters);
  if (scene.run.periodic_slice >= scene.pot.length) scene.run.periodic_slice = 0.0;
  return scene;
}

}  // namespace millopt::study
