#include "cost_model.h"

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

double CostModel::probe_rate(mill::MillScene s) {
  // The first part of a real evaluation: the settling the study asks for, then two short batches
  // of the tumbling charge, whose rate is the one that prices the evaluation. A probe of the first
  // few hundred steps would time balls still falling from their lattice, without contacts, and
  // read several times too fast.
  mill::resolve_auto_time_step(s);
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
  return steps * r.simulated_balls / seconds;
}

void CostModel::observe(const study::Record& r) {
  if (!r.measured || r.wall_time <= 0) return;
  const double balls = r.measured->simulated_balls > 0 ? r.measured->simulated_balls : r.balls;
  work_[r.design.ball_diameter] += balls * static_cast<double>(r.measured->steps);
  seconds_[r.design.ball_diameter] += r.wall_time;
}

double CostModel::rate(double d) const {
  if (const auto w = work_.find(d); w != work_.end()) return w->second / seconds_.at(d);
  if (const auto p = probe_.find(d); p != probe_.end()) return p->second;
  // The nearest size known, measured or probed.
  double best = std::numeric_limits<double>::infinity(), r = default_rate;
  const auto consider = [&](double size, double rate) {
    if (std::abs(std::log(size / d)) < best) {
      best = std::abs(std::log(size / d));
      r = rate;
    }
  };
  for (const auto& [size, w] : work_) consider(size, w / seconds_.at(size));
  for (const auto& [size, rate] : probe_) consider(size, rate);
  return r;
}

}  // namespace millopt::runner
