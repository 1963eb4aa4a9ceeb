#include "cost_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

double CostModel::work_factor(double d) const {
  if (const auto w = predicted_work_.find(d); w != predicted_work_.end()) return factor_work_.at(d) / w->second;
  double best = std::numeric_limits<double>::infinity(), f = 1.0;
  const auto consider = [&](double size, double factor) {
    if (std::abs(std::log(size / d)) < best) {
      best = std::abs(std::log(size / d));
      f = factor;
    }
  };
  for (const auto& [size, w] : predicted_work_) consider(size, factor_work_.at(size) / w);
  for (const auto& [size, p] : probe_) consider(size, p.work_factor);
  return f;
}

double CostModel::rate(double d) const {
  if (const auto w = work_.find(d); w != work_.end()) return w->second / seconds_.at(d);
  if (const auto p = probe_.find(d); p != probe_.end()) return p->second.rate;
  // The nearest size known, measured or probed.
  double best = std::numeric_limits<double>::infinity(), r = default_rate;
  const auto consider = [&](double size, double rate) {
    if (std::abs(std::log(size / d)) < best) {
      best = std::abs(std::log(size / d));
      r = rate;
    }
  };
  for (const auto& [size, w] : work_) consider(size, w / seconds_.at(size));
  for (const auto& [size, p] : probe_) consider(size, p.rate);
  return r;
}

}  // namespace millopt::runner
