#pragma once
// Error against run time: a ladder of fidelities for one scene, each rung a choice of time step,
// warm-up and sampled revolutions, with E_W and power, their standard errors, their deviation
// from the most refined rung on the same axis, and the wall time the rung costs.
//
// Three runs make the ladder. The sampling run (auto step, no warm-up, 2 + 8 revolutions
// recorded batch by batch) gives every (warm-up 0/1/2, samples 1/2/4/8) rung: each is the mean
// of its batches, and costs the settling plus the wall time of the batches it uses. Two more runs
// at auto/2 and auto/4 (1 warm-up, 2 samples) give the time-step axis, whose reference is auto/4.
// For a tumbling mill, runs of periodic axial slices (8 and 16 ball diameters where the pot is
// longer; auto step, 1 warm-up, 2 samples) give the slice axis, whose reference is the whole pot
// at the same fidelity (cut from the sampling run). A run with the contact law in the other
// precision (run.law_precision; auto step, 1 warm-up, 2 samples) gives the precision axis, whose
// reference is the law in double. Every other rung runs the scene's own precision.
#include <optional>
#include <string>
#include <vector>

#include "mill/mill_run.h"
#include "mill/mill_scene.h"

namespace millopt::mill {

struct Rung {
  std::string axis;            // "sampling", "time_step", "slice" or "law_precision"
  double time_step = 0;        // [s]
  double time_step_factor = 1; // of the scene's "auto" step
  int warmup_revolutions = 0;
  int sample_revolutions = 0;
  double periodic_slice = 0;   // [m]; 0: the whole pot
  dem::LawPrecision law_precision = dem::LawPrecision::double_precision;
  Estimate specific_impact_energy;  // stderr 0 with one batch: not estimable
  Estimate power;
  double wall_time = 0;        // [s], stepping
  double energy_deviation = 0; // E_W minus the axis reference [J/(kg s)]
  double power_deviation = 0;  // [W]
  bool reference = false;
  // The larger of |deviation| and the standard error, relative to the reference, for E_W and power.
  double relative_error() const;
  double energy_relative_error = 0, power_relative_error = 0;
};

inline constexpr int ladder_warmups[] = {0, 1, 2};
inline constexpr int ladder_samples[] = {1, 2, 4, 8};
inline constexpr double ladder_time_step_factors[] = {1.0, 0.5, 0.25};
inline constexpr double ladder_slice_diameters[] = {8.0, 16.0};

// The periodic slice lengths of the ladder for this scene [m]: none for a rocking mill, only
// those shorter than the pot.
std::vector<double> ladder_slices(const MillScene& scene);

// The scene of the sampling run and of a time-step run.
MillScene sampling_run_scene(MillScene scene, double auto_time_step);
MillScene time_step_run_scene(MillScene scene, double time_step);
MillScene slice_run_scene(MillScene scene, double auto_time_step, double slice);
// The precision axis' run: the law in the precision other than the scene's.
MillScene precision_run_scene(MillScene scene, double auto_time_step);

// Rungs cut from the sampling run, and the time-step rungs (the auto one cut from the sampling
// run with 1 warm-up and 2 samples), with deviations filled in. `precision`: the scene's, that of
// every run but `precision_run` (the other one; absent: no precision axis).
std::vector<Rung> ladder(const MillResult& sampling, double auto_time_step,
                         const std::vector<std::pair<double, MillResult>>& time_step_runs,
                         const std::vector<std::pair<double, MillResult>>& slice_runs = {},
                         dem::LawPrecision precision = dem::LawPrecision::double_precision,
                         const MillResult* precision_run = nullptr);

// A fidelity picked by target error: the time-step factor from the time-step axis, the slice
// from the slice axis (the whole pot when the table has none), the law's precision from the
// precision axis (the precision of the table's other rungs when it has none) and the warm-up and
// samples from the sampling axis, their relative errors combined in quadrature, the cost the
// sampling rung's wall time over the factor times the slice's and the precision's shares of the
// wall time. Rungs with one sample (no standard error) are not chosen.
struct Fidelity {
  double time_step_factor = 1;
  double periodic_slice = 0;  // [m]; 0: the whole pot
  dem::LawPrecision law_precision = dem::LawPrecision::double_precision;
  int warmup_revolutions = 0, sample_revolutions = 0;
  double relative_error = 0;  // predicted, E_W and power
  double wall_time = 0;       // predicted [s]
};
// The cheapest fidelity whose predicted relative error is at most `target`; nullopt when none is.
std::optional<Fidelity> cheapest_meeting(const std::vector<Rung>& rungs, double target);

}  // namespace millopt::mill
