#include "mill/pot_slice.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace millopt::mill {

MillScene periodic_slice_of(const MillScene& scene) {
  const double slice = scene.run.periodic_slice;
  if (scene.rocking && scene.rocking->amplitude > 0.0)
    throw std::invalid_argument("run.periodic_slice is for tumbling mills: a rocking pot's axis swings");
  if (slice > scene.pot.length)
    throw std::invalid_argument("run.periodic_slice " + std::to_string(slice) + " m is longer than the pot (" +
                                std::to_string(scene.pot.length) + " m)");
  if (slice < min_slice_diameters * scene.balls.diameter)
    throw std::invalid_argument("run.periodic_slice " + std::to_string(slice) + " m is shorter than " +
                                std::to_string(static_cast<int>(min_slice_diameters)) + " ball diameters");
  MillScene s = scene;
  s.pot.length = slice;
  s.pot.periodic = true;
  s.balls.count = std::max(1, static_cast<int>(std::lround(scene.balls.count * slice / scene.pot.length)));
  s.powder_mass = scene.powder_mass * s.balls.count / scene.balls.count;
  s.run.periodic_slice = 0.0;
  s.run.end_correction = false;
  return s;
}

MillScene capped_slice_of(const MillScene& scene) {
  MillScene s = periodic_slice_of(scene);
  s.pot.periodic = false;
  return s;
}

MillResult whole_pot_from_slices(const MillResult& periodic, const MillResult& capped) {
  if (periodic.batches.size() != capped.batches.size() || periodic.simulated_balls != capped.simulated_balls)
    throw std::logic_error("whole_pot_from_slices: the slices differ in batches or balls");
  const double f = 1.0 / periodic.slice_scale, g = 1.0 - f;
  MillResult r = periodic;
  for (std::size_t b = 0; b < r.batches.size(); ++b) {
    BatchRecord& x = r.batches[b];
    const BatchRecord& c = capped.batches[b];
    x.specific_impact_energy = g * x.specific_impact_energy + f * c.specific_impact_energy;
    x.specific_impact_energy_normal = g * x.specific_impact_energy_normal + f * c.specific_impact_energy_normal;
    x.specific_impact_energy_full = g * x.specific_impact_energy_full + f * c.specific_impact_energy_full;
    x.specific_impact_energy_full_once = g * x.specific_impact_energy_full_once + f * c.specific_impact_energy_full_once;
    x.specific_dissipation_normal = g * x.specific_dissipation_normal + f * c.specific_dissipation_normal;
    x.power = g * x.power + f * c.power;
    x.swing_power = g * x.swing_power + f * c.swing_power;
    x.collisions += c.collisions;
    x.energy.add(c.energy);
    x.wall_time += c.wall_time;
  }
  r.specific_impact_energy = batch_mean(r.batches, &BatchRecord::specific_impact_energy);
  r.specific_impact_energy_normal = batch_mean(r.batches, &BatchRecord::specific_impact_energy_normal);
  r.specific_impact_energy_full = batch_mean(r.batches, &BatchRecord::specific_impact_energy_full);
  r.specific_impact_energy_full_once = batch_mean(r.batches, &BatchRecord::specific_impact_energy_full_once);
  r.specific_dissipation_normal = batch_mean(r.batches, &BatchRecord::specific_dissipation_normal);
  r.power = batch_mean(r.batches, &BatchRecord::power);
  r.swing_power = batch_mean(r.batches, &BatchRecord::swing_power);

  r.impact_energy += capped.impact_energy;
  r.totals.add(capped.totals);
  const double particle_steps = static_cast<double>(r.steps) * r.simulated_balls +
                                static_cast<double>(capped.steps) * capped.simulated_balls;
  r.steps += capped.steps;
  r.stepping_wall_time += capped.stepping_wall_time;
  r.presample_wall_time += capped.presample_wall_time;
  r.particle_steps_per_second = particle_steps / r.stepping_wall_time;
  r.stage_times.add(capped.stage_times);
  r.neighbour_builds += capped.neighbour_builds;
  r.max_overlap_ratio = std::max(r.max_overlap_ratio, capped.max_overlap_ratio);
  r.max_step_travel = std::max(r.max_step_travel, capped.max_step_travel);
  r.energy_balance.add(capped.energy_balance);
  r.tensile_clamps += capped.tensile_clamps;
  r.contacts_per_ball = 0.5 * (r.contacts_per_ball + capped.contacts_per_ball);
  r.simulated_balls += capped.simulated_balls;
  for (const auto& w : capped.warnings)
    if (std::find(r.warnings.begin(), r.warnings.end(), w) == r.warnings.end()) r.warnings.push_back("capped slice: " + w);
  r.capped_slice = SliceFigures{capped.specific_impact_energy, capped.power};
  r.periodic_slice = SliceFigures{periodic.specific_impact_energy, periodic.power};
  return r;
}

}  // namespace millopt::mill
