#include "mill/convergence.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace millopt::mill {

namespace {

constexpr int sampling_batches = 2 + 8;  // the largest warm-up plus the most samples

// The rung of `samples` batches after `warmup` revolutions. `first` is the index of its first
// batch in r.batches: the warm-up itself for the sampling run (recorded from spin-up), 0 for a
// time-step run (whose warm-up run_mill discarded).
Rung cut(const MillResult& r, int warmup, int samples, std::size_t first, double dt, double factor, const char* axis) {
  if (first + static_cast<std::size_t>(samples) > r.batches.size())
    throw std::logic_error("convergence ladder: a rung needs more batches than the run recorded");
  Rung g;
  g.axis = axis;
  g.time_step = dt;
  g.time_step_factor = factor;
  g.warmup_revolutions = warmup;
  g.sample_revolutions = samples;
  const std::span<const BatchRecord> used(r.batches.data() + first, static_cast<std::size_t>(samples));
  g.specific_impact_energy = batch_mean(used, &BatchRecord::specific_impact_energy);
  g.power = batch_mean(used, &BatchRecord::power);
  g.wall_time = r.presample_wall_time;
  for (std::size_t b = 0; b < first + static_cast<std::size_t>(samples); ++b) g.wall_time += r.batches[b].wall_time;
  return g;
}

void deviations(std::vector<Rung>& rungs, const Rung& ref) {
  for (Rung& g : rungs) {
    g.energy_deviation = g.specific_impact_energy.mean - ref.specific_impact_energy.mean;
    g.power_deviation = g.power.mean - ref.power.mean;
    const auto rel = [](double dev, double se, double value) {
      return value != 0.0 ? std::max(std::abs(dev), se) / std::abs(value) : (dev == 0.0 && se == 0.0 ? 0.0 : INFINITY);
    };
    g.energy_relative_error = rel(g.energy_deviation, g.specific_impact_energy.stderr_, ref.specific_impact_energy.mean);
    g.power_relative_error = rel(g.power_deviation, g.power.stderr_, ref.power.mean);
  }
}

}  // namespace

double Rung::relative_error() const { return std::max(energy_relative_error, power_relative_error); }

MillScene sampling_run_scene(MillScene s, double auto_time_step) {
  s.run.time_step = auto_time_step;
  s.run.time_step_auto = true;
  s.run.warmup_revolutions = 0;
  s.run.sample_revolutions = sampling_batches;
  s.run.batch_revolutions = 1.0;
  s.snapshot_times.clear();
  return s;
}

std::vector<double> ladder_slices(const MillScene& scene) {
  std::vector<double> out;
  if (scene.rocking && scene.rocking->amplitude > 0.0) return out;
  for (double n : ladder_slice_diameters)
    if (n * scene.balls.diameter < scene.pot.length) out.push_back(n * scene.balls.diameter);
  return out;
}

MillScene slice_run_scene(MillScene s, double auto_time_step, double slice) {
  s = time_step_run_scene(std::move(s), auto_time_step);
  s.run.time_step_auto = true;
  s.run.periodic_slice = slice;
  return s;
}

MillScene precision_run_scene(MillScene s, double auto_time_step) {
  const double slice = s.run.periodic_slice;  // the scene's own: this axis varies the precision alone
  s = slice_run_scene(std::move(s), auto_time_step, slice);
  s.run.law_precision = other_precision(s.run.law_precision);
  return s;
}

MillScene time_step_run_scene(MillScene s, double time_step) {
  s.run.time_step = time_step;
  s.run.time_step_auto = false;
  s.run.warmup_revolutions = 1;
  s.run.sample_revolutions = 2;
  s.run.batch_revolutions = 1.0;
  s.snapshot_times.clear();
  return s;
}

std::vector<Rung> ladder(const MillResult& sampling, double auto_dt,
                         const std::vector<std::pair<double, MillResult>>& time_step_runs,
                         const std::vector<std::pair<double, MillResult>>& slice_runs, dem::LawPrecision precision,
                         const MillResult* precision_run) {
  std::vector<Rung> sampled;
  for (int w : ladder_warmups)
    for (int n : ladder_samples) sampled.push_back(cut(sampling, w, n, static_cast<std::size_t>(w), auto_dt, 1.0, "sampling"));
  Rung ref = sampled.back();  // 2 warm-up, 8 samples
  sampled.back().reference = true;
  deviations(sampled, ref);

  std::vector<Rung> steps{cut(sampling, 1, 2, 1, auto_dt, 1.0, "time_step")};
  for (const auto& [dt, r] : time_step_runs) steps.push_back(cut(r, 1, 2, 0, dt, dt / auto_dt, "time_step"));
  const auto finest = std::min_element(steps.begin(), steps.end(),
                                       [](const Rung& a, const Rung& b) { return a.time_step < b.time_step; });
  finest->reference = true;
  deviations(steps, *finest);
  sampled.insert(sampled.end(), steps.begin(), steps.end());

  if (!slice_runs.empty()) {
    std::vector<Rung> slices{cut(sampling, 1, 2, 1, auto_dt, 1.0, "slice")};
    slices.front().reference = true;
    for (const auto& [length, r] : slice_runs) {
      slices.push_back(cut(r, 1, 2, 0, auto_dt, 1.0, "slice"));
      slices.back().periodic_slice = length;
    }
    deviations(slices, slices.front());
    sampled.insert(sampled.end(), slices.begin(), slices.end());
  }
  for (Rung& g : sampled) g.law_precision = precision;

  if (precision_run) {
    std::vector<Rung> precisions{cut(sampling, 1, 2, 1, auto_dt, 1.0, "law_precision"),
                                 cut(*precision_run, 1, 2, 0, auto_dt, 1.0, "law_precision")};
    precisions[0].law_precision = precision;
    precisions[1].law_precision = other_precision(precision);
    Rung& in_double = precisions[precision == dem::LawPrecision::double_precision ? 0 : 1];
    in_double.reference = true;
    deviations(precisions, Rung(in_double));
    sampled.insert(sampled.end(), precisions.begin(), precisions.end());
  }
  return sampled;
}

namespace {
// The deviation of a rung from its axis reference, relative (the reference itself: 0).
double deviation_error(const Rung& g) {
  if (g.reference) return 0.0;
  return std::max(std::abs(g.energy_deviation) / std::abs(g.specific_impact_energy.mean - g.energy_deviation),
                  std::abs(g.power_deviation) / std::abs(g.power.mean - g.power_deviation));
}
}  // namespace

std::optional<Fidelity> cheapest_meeting(const std::vector<Rung>& rungs, double target) {
  // The slice axis: (length, error, cost relative to the whole pot); the whole pot when absent.
  std::vector<std::tuple<double, double, double>> slices{{0.0, 0.0, 1.0}};
  const auto whole = std::find_if(rungs.begin(), rungs.end(), [](const Rung& g) { return g.axis == "slice" && g.reference; });
  for (const Rung& g : rungs)
    if (g.axis == "slice" && !g.reference && whole != rungs.end() && whole->wall_time > 0)
      slices.emplace_back(g.periodic_slice, deviation_error(g), g.wall_time / whole->wall_time);
  // The precision axis: (precision, error, cost relative to the other rungs' precision); that
  // precision alone when absent.
  const dem::LawPrecision own = rungs.empty() ? dem::LawPrecision::double_precision : rungs.front().law_precision;
  std::vector<std::tuple<dem::LawPrecision, double, double>> precisions{{own, 0.0, 1.0}};
  const auto base = std::find_if(rungs.begin(), rungs.end(),
                                 [own](const Rung& g) { return g.axis == "law_precision" && g.law_precision == own; });
  if (base != rungs.end() && base->wall_time > 0) {
    precisions.clear();
    for (const Rung& g : rungs)
      if (g.axis == "law_precision") precisions.emplace_back(g.law_precision, deviation_error(g), g.wall_time / base->wall_time);
  }
  std::optional<Fidelity> best;
  for (const Rung& dt : rungs) {
    if (dt.axis != "time_step") continue;
    for (const auto& [slice, e_slice, slice_cost] : slices)
      for (const auto& [precision, e_precision, precision_cost] : precisions)
        for (const Rung& s : rungs) {
          if (s.axis != "sampling" || s.sample_revolutions < 2) continue;
          const double e_dt = deviation_error(dt);
          const Fidelity f{dt.time_step_factor, slice, precision, s.warmup_revolutions, s.sample_revolutions,
                           std::sqrt(s.relative_error() * s.relative_error() + e_dt * e_dt + e_slice * e_slice +
                                     e_precision * e_precision),
                           s.wall_time / dt.time_step_factor * slice_cost * precision_cost};
          if (f.relative_error <= target && (!best || f.wall_time < best->wall_time)) best = f;
        }
  }
  return best;
}

}  // namespace millopt::mill
