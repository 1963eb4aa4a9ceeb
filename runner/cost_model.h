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

class CostModel {
 public:
  // Particle-steps per second of the tumbling charge of `scene`: its settling, then two batches
  // of 0.05 revolutions, timed (about a tenth of an evaluation).
  static double probe_rate(mill::MillScene scene);

  void set_probe(double ball_diameter, double rate) { probe_[ball_diameter] = rate; }
  // Adds a finished evaluation's measured rate to its ball size.
  void observe(const study::Record& r);
  // The rate for a ball size: measured where evaluations of it finished, else probed, else the
  // nearest probed size's.
  double rate(double ball_diameter) const;
  double predicted_seconds(const mill::MillScene& scene) const { return predicted_work(scene) / rate(scene.balls.diameter); }
  bool measured(double ball_diameter) const { return work_.count(ball_diameter) > 0; }
  bool known() const { return !work_.empty() || !probe_.empty(); }
  // Used when nothing is known: the order of the 60 L reference's rate on 2 threads.
  static constexpr double default_rate = 3e7;

 private:
  std::map<double, double> probe_;
  std::map<double, double> work_, seconds_;  // measured totals by ball size
};

}  // namespace millopt::runner
