#pragma once
// What an evaluation costs. The work of a design is known before it runs: the balls simulated
// (a slice's share when sliced) times the steps (settling, warm-up and sampling at its time
// step), in particle-steps. Its wall time is that work over the rate of the DEM, which
// depends on the ball size (contacts a ball, cache) and the threads: probed per ball size by
// --estimate (and read back from its estimate.json), then replaced by the rate the finished
// evaluations of that size measured.
//
// The surrogate divides its acquisition by the work, not by a predicted wall time: the work is
// deterministic, so the proposals stay the same on any machine; the rates only price it.
#include <map>
#include <string>
#include <vector>

#include "mill/mill_scene.h"
#include "study/record.h"

namespace millopt::runner {

// Particle-steps one evaluation of this scene takes (its time step resolved): settling at its
// minimum, warm-up and sampling; an end-corrected slice counts its two runs.
double predicted_work(const mill::MillScene& scene);
// The balls one evaluation simulates: the pot's, or its slice's (twice with end correction).
double simulated_balls(const mill::MillScene& scene);

// The wall time of evaluations of these costs [s] on `workers`, scheduled as the study runner
// does (runner/plan.cpp): in order, each on the first worker free, evaluation k not before
// evaluations 0 .. k - lag have finished (lag: the optimiser's batch; a sweep has none, pass a
// lag of at least the count); the confirmations after the whole exploration.
double makespan(const std::vector<double>& explore, const std::vector<double>& confirm, int workers, int lag);

// What a probe measured of one ball size.
struct Probe {
  double rate = 0;  // particle-steps per second
  // The work an evaluation does over the work predicted_work foresees: the settling runs past its
  // minimum until the charge is at rest (mill_run.cpp), by an amount no formula of the scene
  // gives; the probe settles the real charge and sees it.
  double work_factor = 1;
};

class CostModel {
 public:
  // The tumbling charge of `scene`: its settling, then two batches of 0.05 revolutions, timed
  // (about a tenth of an evaluation).
  static Probe probe(mill::MillScene scene);

  void set_probe(double ball_diameter, const Probe& p) { probe_[ball_diameter] = p; }
  // Adds a finished evaluation's measured rate and work factor to its ball size.
  void observe(const study::Record& r);
  // The rate for a ball size: measured where evaluations of it finished, else probed, else the
  // nearest probed size's.
  double rate(double ball_diameter) const;
  // The work factor (Probe) for a ball size, found the same way; 1 where nothing is known.
  double work_factor(double ball_diameter) const;
  double predicted_seconds(const mill::MillScene& scene) const {
    return predicted_work(scene) * work_factor(scene.balls.diameter) / rate(scene.balls.diameter);
  }
  bool measured(double ball_diameter) const { return work_.count(ball_diameter) > 0; }
  bool known() const { return !work_.empty() || !probe_.empty(); }
  // Used when nothing is known: the order of the 60 L reference's rate on 2 threads.
  static constexpr double default_rate = 3e7;

 private:
  std::map<double, Probe> probe_;
  std::map<double, double> work_, seconds_;                // measured totals by ball size
  std::map<double, double> predicted_work_, factor_work_;  // of the records that carry a prediction
};

}  // namespace millopt::runner
