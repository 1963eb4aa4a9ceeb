#include "cost_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "mill/mill_run.h"
#include "mill/pot_slice.h"
#include "mill/stability.h"

namespace millopt::runner {

double simulated_balls(const mill::MillScene& s) {
  if (s.run.periodic_slice <= 0) return s.balls.count;
  const double slice = mill::periodic_slice_of(s).balls.count;
  return s.run.end_correction ? 2 * slice : slice;
}

double predicted_work(const mill::MillScene& s) {
  const double dt = s.run.time_step;
  double sampled = s.run.sample_revolutions * s.revolution_period();
  if (s.rocking && s.rocking->amplitude > 0) {  // whole swing periods, at least two (mill_run.cpp)
    const double swing = 1.0 / s.rocking->frequency;
    sampled = std::max(2.0, std::ceil(sampled / swing)) * swing;
  }
  const double steps = (s.run.settle_time + s.run.warmup_revolutions * s.revolution_period() + sampled) / dt;
  return simulated_balls(s) * steps;
}

double makespan(const std::vector<double>& explore, const std::vector<double>& confirm, int workers, int lag) {
  std::vector<double> free(static_cast<std::size_t>(std::max(1, workers)), 0.0), finish;
  double ready = 0, end = 0;  // ready: when evaluations 0 .. k - lag have all finished
  for (std::size_t k = 0; k < explore.size(); ++k) {
    if (lag >= 1 && k >= static_cast<std::size_t>(lag)) ready = std::max(ready, finish[k - lag]);
    auto w = std::min_element(free.begin(), free.end());
    *w = std::max(*w, ready) + explore[k];
    finish.push_back(*w);
    end = std::max(end, *w);
  }
  for (double& f : free) f = std::max(f, end);
  for (double c : confirm) *std::min_element(free.begin(), free.end()) += c;
  return *std::max_element(free.begin(), free.end());
}

Probe CostModel::probe(mill::MillScene s) {
  // The first part of a real evaluation: the settling the study asks for, then two short batches
  // of the tumbling charge, whose rate is the one that prices the evaluation. A probe of the first
  // few hundred steps would time balls still falling from their lattice, without contacts, and
  // read several times too fast.
  mill::resolve_auto_time_step(s);
  const double foreseen = predicted_work(s);
  mill::MillScene extended = s;  // the evaluation with the settling the probe needs
  s.run.warmup_revolutions = 0;
  s.run.sample_revolutions = 2;
  s.run.batch_revolutions = 0.05;
  s.run.end_correction = false;
  const mill::MillResult r = mill::run_mill(s);
  double steps = 0, seconds = 0;
  for (const auto& b : r.batches) {
    steps += b.duration / s.run.time_step;
    seconds += b.wall_time;
  }
  extended.run.settle_time = std::max(extended.run.settle_time, r.settle_time);
  return {steps * r.simulated_balls / seconds, predicted_work(extended) / foreseen};
}

void CostModel::observe(const study::Record& r) {
  if (!r.measured || r.wall_time <= 0) return;
  const double balls = r.measured->simulated_balls > 0 ? r.measured->simulated_balls : r.balls;
  const double done = balls * static_cast<double>(r.measured->steps);
  work_[r.design.ball_diameter] += done;
  seconds_[r.design.ball_diameter] += r.wall_time;
  if (r.proposal.predicted_work > 0) {
    predicted_work_[r.design.ball_diameter] += r.proposal.predicted_work;
    factor_work_[r.design.ball_diameter] += done;
  }
}

namespace {

// The value of the ball size nearest to d (in ln d) among `known`, the first of equals winning;
// `fallback` where none is known.
double nearest(double d, const std::vector<std::pair<double, double>>& known, double fallback) {
  double best = std::numeric_limits<double>::infinity(), v = fallback;
  for (const auto& [size, value] : known)
    if (std::abs(std::log(size / d)) < best) {
      best = std::abs(std::log(size / d));
      v = value;
    }
  return v;
}

}  // namespace

// Measured sizes before probed ones: a size measured and probed takes its measurement.
double CostModel::work_factor(double d) const {
  std::vector<std::pair<double, double>> known;
  for (const auto& [size, w] : predicted_work_) known.emplace_back(size, factor_work_.at(size) / w);
  for (const auto& [size, p] : probe_) known.emplace_back(size, p.work_factor);
  return nearest(d, known, 1.0);
}

double CostModel::rate(double d) const {
  std::vector<std::pair<double, double>> known;
  for (const auto& [size, w] : work_) known.emplace_back(size, w / seconds_.at(size));
  for (const auto& [size, p] : probe_) known.emplace_back(size, p.rate);
  return nearest(d, known, default_rate);
}

}  // namespace millopt::runner
