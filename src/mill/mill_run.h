#pragma once
// One DEM evaluation of a mill scene: charge the pot, settle the charge at rest, spin up,
// discard the warm-up, then sample batches (revolutions, or swing periods for a rocking mill)
// and reduce them to the specific impact energy E_W (paper Eq. 10) and the power draw, each
// with its standard error from batch means.
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <span>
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
  Mat3 orientation;                   // pot frame -> world at this time (gravity along world -y)
};
using SnapshotSink = std::function<void(const Snapshot&)>;

// Energy balance over a window: the pot's work on the charge equals the energy the contacts
// dissipate plus the change of the charge's kinetic and potential energy. Each term is summed
// independently: wall forces x wall velocity; the dashpots', slider's and clamp's losses
// contact by contact (contact_law.h); the state. The residual is what the explicit integration
// created or lost (a contact that starts part-way into a step, a step too large for a spring).
// The elastic energy stored in the contacts at the window's ends is left out (of order 1e-6 of
// the terms for mill scenes).
struct EnergyBalance {
  double pot_work = 0.0;       // [J]
  double dissipation = 0.0;    // [J], > 0
  double energy_change = 0.0;  // kinetic + potential, end minus start [J]
  // Added to the scale [J] so that a nearly idle charge (a frictionless one at rest, say, whose
  // work and losses are round-off) does not count as an error: 1 % of the charge's kinetic
  // energy at the shell speed plus its potential energy across the pot, for a mill run.
  double round_off_floor = 0.0;
  void add(const EnergyBalance& o) {
    pot_work += o.pot_work; dissipation += o.dissipation; energy_change += o.energy_change;
    round_off_floor += o.round_off_floor;
  }
  double residual() const { return pot_work - dissipation - energy_change; }
  // Residual relative to the larger of the pot's work and the dissipation, plus the floor (0 when
  // all are 0).
  double relative_error() const {
    const double scale = std::max(std::abs(pot_work), std::abs(dissipation)) + round_off_floor;
    return scale > 0.0 ? std::abs(residual()) / scale : 0.0;
  }
};

struct BatchRecord {
  double duration;                // [s]
  double specific_impact_energy;  // [J/(kg s)], with the scene's impact speed
  double specific_impact_energy_normal;
  double specific_impact_energy_full;
  double specific_impact_energy_full_once;
  double specific_dissipation_normal;  // [J/(kg s)] normal losses of all contacts per powder mass
  double power;                   // tumbling drive [W]
  double swing_power;             // rocking drive [W]
  long collisions;
  EnergyBalance energy;
  double wall_time;               // stepping wall time of this batch [s]
};

struct Estimate {
  double mean = 0.0;
  double stderr_ = 0.0;  // standard error of the mean from batch means
};

// What one slice of an end-corrected run measured (pot_slice.h); power scaled to the whole pot.
struct SliceFigures {
  Estimate specific_impact_energy;  // [J/(kg s)]
  Estimate power;                   // [W]
};

struct MillResult {
  Estimate specific_impact_energy;         // [J/(kg s)] with the scene's impact speed
  Estimate specific_impact_energy_normal;  // with the normal speed
  Estimate specific_impact_energy_full;    // with the full relative speed
  Estimate specific_impact_energy_full_once;  // with the full speed, once per collision
  // The normal dashpots' and clamps' losses of all contacts per powder mass and second
  // [J/(kg s)], as EDEM and Rocky report the energy of collisions.
  Estimate specific_dissipation_normal;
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
  double presample_wall_time = 0.0;        // settling, spin-up and warm-up [s]
  double particle_steps_per_second = 0.0;  // stepping only
  dem::StageTimes stage_times;
  long neighbour_builds = 0;
  double max_overlap_ratio = 0.0;          // largest ball-ball overlap / radius
  double max_step_travel = 0.0;            // largest distance a ball moved in one step / radius (sampled window)
  EnergyBalance energy_balance;            // over the sampled window
  long tensile_clamps = 0;
  double contacts_per_ball = 0.0;          // at the end of the run
  int simulated_balls = 0;                 // the slice's balls when run.periodic_slice > 0
  double slice_scale = 1.0;                // whole-pot balls / balls of one slice (power is scaled by it)
  std::optional<SliceFigures> periodic_slice, capped_slice;  // run.end_correction: the two parts
  std::vector<std::string> warnings;
};

// Every run steps each stretch (settling and its extensions, the warm-up, each batch) in engine
// calls that end at the multiples of this step count and at the stretch's end (and at a
// snapshot), and asks after each whether a checkpoint is due. Where a call ends changes no
// result (run(a); run(b) is run(a + b) bit for bit, engine.h), so the chunk only sets how often
// a checkpoint may be taken. A boundary (the kick and drift on their own, the candidate pairs
// and the pot's screen made afresh) costs 0.2 of a step on the 60 L pot: 1e-4 of a chunk
// (bench/README.md, "Checkpoints").
inline constexpr long chunk_steps = 2000;

// Checkpoints of a run in progress (runner/checkpoint.h puts them in files). After each chunk
// the run asks `due`; when it says yes, `save` gets the run's whole state as bytes. A run given
// `resume` (bytes a save got from a run of the same scene, on the same thread count) goes on
// from there and ends with the result the uninterrupted run has, bit for bit, its wall times
// aside.
struct Checkpoints {
  std::function<bool()> due;
  std::function<void(const std::string& state)> save;
  std::string resume;  // empty: from the start
};

// Mean of one field over batches, with its standard error from batch means (0 for one batch).
Estimate batch_mean(std::span<const BatchRecord> batches, double BatchRecord::*field);

// Runs the scene (validated by the caller). Throws dem::NumericalFailure on a blow-up and
// ChargeDoesNotFit (filling.h) when the balls cannot be placed. With run.periodic_slice > 0 it
// runs a slice of the pot instead (pot_slice.h) and, with run.end_correction, a capped slice too.
// Collision counts and spectra are then those of the simulated balls. Throws
// std::invalid_argument for a slice that periodic_slice_of refuses, and dem::StateMismatch for a
// checkpoint to resume from that another scene wrote.
MillResult run_mill(const MillScene& scene, const SnapshotSink& snapshots = nullptr,
                    const Checkpoints* checkpoints = nullptr);

}  // namespace millopt::mill
