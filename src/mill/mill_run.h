#pragma once
// One DEM evaluation of a mill scene: charge the pot, settle the charge at rest, spin up,
// discard the warm-up, then sample batches (revolutions, or swing periods for a rocking mill)
// and reduce them to the specific impact energy E_W (paper Eq. 10) and the power draw, each
// with its standard error from batch means.
#include <functional>
#include <string>
#include <vector>

#include "dem/engine.h"
#include "mill/impact_ledger.h"
#include "mill/mill_scene.h"

namespace millopt::mill {

struct Snapshot {
  double time;                        // [s] after spin-up
  std::vector<std::uint32_t> ball;    // caller ids
  std::vector<dem::Vec3> position;    // pot frame [m]
  std::vector<double> speed;          // [m/s], world frame
};
using SnapshotSink = std::function<void(const Snapshot&)>;

struct BatchRecord {
  double duration;                // [s]
  double specific_impact_energy;  // [J/(kg s)], with the scene's impact speed
  double specific_impact_energy_normal;
  double specific_impact_energy_full;
  double power;                   // tumbling drive [W]
  double swing_power;             // rocking drive [W]
  long collisions;
};

struct Estimate {
  double mean = 0.0;
  double stderr_ = 0.0;  // standard error of the mean from batch means
};

struct MillResult {
  Estimate specific_impact_energy;         // [J/(kg s)] with the scene's impact speed
  Estimate specific_impact_energy_normal;  // with the normal speed
  Estimate specific_impact_energy_full;    // with the full relative speed
  double impact_energy = 0.0;              // sum of 1/2 m v^2 over the window [J]
  ImpactTotals totals;                     // collisions and spectrum over the window
  Estimate power;                          // tumbling drive power [W]
  Estimate swing_power;                    // rocking drive power [W]
  std::vector<BatchRecord> batches;
  double sampled_time = 0.0;               // [s]
  long steps = 0;                          // all steps: settle, warm-up, sample
  double settle_time = 0.0;                // actually used [s]
  double settle_speed = 0.0;               // rms ball speed at spin-up [m/s]
  double stepping_wall_time = 0.0;         // [s]
  double particle_steps_per_second = 0.0;  // stepping only
  dem::StageTimes stage_times;
  long neighbour_builds = 0;
  double max_overlap_ratio = 0.0;          // largest ball-ball overlap / radius
  long tensile_clamps = 0;
  double contacts_per_ball = 0.0;          // at the end of the run
  std::vector<std::string> warnings;
};

// Runs the scene (validated by the caller). Throws dem::NumericalFailure on a blow-up and
// ChargeDoesNotFit (filling.h) when the balls cannot be placed.
MillResult run_mill(const MillScene& scene, const SnapshotSink& snapshots = nullptr);

}  // namespace millopt::mill
