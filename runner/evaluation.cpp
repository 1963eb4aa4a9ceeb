#include "evaluation.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "build_info.h"
#include "checkpoint.h"
#include "cost_model.h"
#include "interrupt.h"
#include "dem/numerical_failure.h"
#include "io/atomic_file.h"
#include "io/scene_json.h"
#include "io/scene_wire.h"
#include "io/snapshot_writer.h"
#include "mill/filling.h"
#include "mill/mill_run.h"
#include "mill/stability.h"

namespace millopt::runner {

std::optional<EvaluationTask> prepare(study::Record r, mill::MillScene scene, study::Record& refused) {
  r.balls = scene.balls.count;
  r.pot_diameter = scene.pot.diameter;
  r.pot_length = scene.pot.length;
  r.critical_speed_rpm = scene.critical_speed();
  r.ball_mass = scene.balls.count * std::numbers::pi / 6 * std::pow(scene.balls.diameter, 3) * scene.balls.density;
  r.friction = scene.balls.friction;
  r.rocking = scene.rocking.has_value();
  r.seed = scene.run.seed;
  r.threads = scene.run.threads;
  r.periodic_slice = scene.run.periodic_slice;
  r.build = build_info::git_describe;
  const auto refuse = [&](const std::string& why) {
    refused = r;
    refused.status = study::Status::failed;
    refused.reason = why;
    refused.feasible = false;
    return std::nullopt;
  };
  if (scene.balls.count < 1) return refuse("the filling holds no ball");
  mill::resolve_auto_time_step(scene);
  const mill::StabilityReport st = mill::analyse_stability(scene);
  r.time_step = scene.run.time_step;
  r.stability_limit = st.stability_limit;
  r.steps_per_contact = st.steps_per_contact;
  if (st.beyond_limit())
    return refuse("time step " + std::to_string(scene.run.time_step) + " s beyond this design's stability limit " +
                  std::to_string(st.stability_limit) + " s");
  if (st.too_soft())
    return refuse("balls too soft for this design: expected overlap " + std::to_string(st.expected_overlap_ratio * 100) +
                  " % of the radius");
  // The proposer prices its own designs; a confirmation, a sweep point or an NLopt design gets
  // its work here, so that every record can be set against its cost (bench/estimate_vs_actual.py).
  if (!(r.proposal.predicted_work > 0)) r.proposal.predicted_work = predicted_work(scene);
  return EvaluationTask{std::move(r), std::move(scene), {}, {}};
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The evaluation's checkpoints: the one to continue from (when it fits this task), and a new one
// each time the interval has passed, and once at the first SIGINT or SIGTERM (a scheduler's
// walltime or preemption: the run goes on, but a SIGKILL may follow). A failed write is said once
// and the run goes on.
class EvaluationCheckpoints {
 public:
  explicit EvaluationCheckpoints(const EvaluationTask& task) : settings_(task.checkpoint), start_(Clock::now()), last_(start_) {
    identity_ = {build_info::git_describe, settings_.study_hash, task.record.index,
                 io::text_hash(io::scene_wire_json(task.scene).dump()), task.scene.run.threads};
    std::string why;
    if (auto c = read_checkpoint(settings_.path, identity_, why)) {
      earlier_wall_ = c->wall_time;
      hooks_.resume = std::move(c->state);
      std::printf("evaluation %d: continuing from its checkpoint (%.0f s of wall time done)\n", identity_.index, earlier_wall_);
      std::fflush(stdout);
    } else if (!why.empty()) {
      discard(why);
    }
    if (settings_.interval > 0) {
      hooks_.due = [this] {
        return seconds_since(last_) >= settings_.interval || (InterruptScope::requested() && !saved_since_signal_);
      };
      hooks_.save = [this](const std::string& state) { save(state); };
    }
  }
  EvaluationCheckpoints(const EvaluationCheckpoints&) = delete;  // the hooks hold `this`
  EvaluationCheckpoints& operator=(const EvaluationCheckpoints&) = delete;
  const mill::Checkpoints* hooks() const { return &hooks_; }
  bool resuming() const { return !hooks_.resume.empty(); }
  // A saved state that the run refused after all (it fitted the identity): run from the start.
  void refused(const std::string& why) {
    hooks_.resume.clear();
    earlier_wall_ = 0;
    discard(why);
  }
  double wall_time() const { return earlier_wall_ + seconds_since(start_); }

 private:
  void discard(const std::string& why) {
    std::printf("evaluation %d: checkpoint %s discarded, %s: the evaluation runs from the start\n", identity_.index,
                settings_.path.c_str(), why.c_str());
    std::fflush(stdout);
    std::error_code ec;
    std::filesystem::remove(settings_.path, ec);
  }
  void save(const std::string& state) {
    try {
      write_checkpoint(settings_.path, {identity_, wall_time(), state});
    } catch (const std::exception& e) {
      if (!write_failed_) std::fprintf(stderr, "evaluation %d: %s; it goes on without this checkpoint\n", identity_.index, e.what());
      write_failed_ = true;
    }
    last_ = Clock::now();  // the interval counts from the end of a write
    saved_since_signal_ = saved_since_signal_ || InterruptScope::requested();
  }

  const CheckpointSettings& settings_;
  CheckpointIdentity identity_;
  mill::Checkpoints hooks_;
  Clock::time_point start_, last_;
  double earlier_wall_ = 0;
  bool write_failed_ = false;
  bool saved_since_signal_ = false;
};

}  // namespace

study::Record simulate(const EvaluationTask& task) {
  study::Record r = task.record;
  mill::MillScene scene = task.scene;
  std::optional<EvaluationCheckpoints> checkpoints;
  if (!task.checkpoint.path.empty()) checkpoints.emplace(task);
  const auto t0 = Clock::now();
  try {
    if (!task.snapshot_path.empty()) scene.snapshot_times = {scene.run.warmup_revolutions * scene.revolution_period()};
    const auto run = [&] {
      return mill::run_mill(scene, [&](const mill::Snapshot& s) {
        if (!task.snapshot_path.empty()) io::write_file_atomically(task.snapshot_path, io::snapshot_csv(s, 4, true));
      }, checkpoints ? checkpoints->hooks() : nullptr);
    };
    mill::MillResult m;
    try {
      m = run();
    } catch (const dem::StateMismatch& e) {
      if (!checkpoints || !checkpoints->resuming()) throw;
      checkpoints->refused(e.what());
      m = run();
    }
    study::Measurement me;
    me.specific_impact_energy = m.specific_impact_energy;
    me.specific_impact_energy_normal = m.specific_impact_energy_normal;
    me.specific_impact_energy_full = m.specific_impact_energy_full;
    me.specific_impact_energy_full_once = m.specific_impact_energy_full_once;
    me.specific_dissipation_normal = m.specific_dissipation_normal;
    me.power = m.power;
    me.swing_power = m.swing_power.mean;
    me.powder_mass = scene.powder_mass;
    me.sampled_time = m.sampled_time;
    me.batches = static_cast<int>(m.batches.size());
    me.steps = m.steps;
    me.simulated_balls = m.simulated_balls;
    me.max_overlap_ratio = m.max_overlap_ratio;
    me.energy_balance_relative_error = m.energy_balance.relative_error();
    me.warnings = m.warnings;
    const double T = m.sampled_time;
    for (int k = 0; k < dem::contact_kind_count; ++k) me.collision_rate[k] = static_cast<double>(m.totals.collisions[k]) / T;
    me.collision_rate_total = static_cast<double>(m.totals.total_collisions()) / T;
    for (int b = 1; b < mill::SpectrumBins::count; ++b)
      if (m.totals.spectrum_counts[b] > 0) {
        me.spectrum_lower_edge.push_back(mill::SpectrumBins::lower_edge(b));
        me.spectrum_rate.push_back(static_cast<double>(m.totals.spectrum_counts[b]) / T);
      }
    r.measured = std::move(me);
    r.status = study::Status::no_prediction;  // until predict()
  } catch (const dem::NumericalFailure& e) {
    r.status = study::Status::failed;
    r.reason = e.what();
  } catch (const std::invalid_argument& e) {  // the charge does not fit, a slice refused
    r.status = study::Status::failed;
    r.reason = e.what();
  }
  r.wall_time = checkpoints ? checkpoints->wall_time() : seconds_since(t0);
  return r;
}

void predict(const study::Study& study, study::Record& r) {
  r.predicted.reset();
  r.feasible = false;
  if (!r.measured) {
    r.status = study::Status::failed;
    return;
  }
  const auto& m = *r.measured;
  const double ew = m.specific_impact_energy.mean;
  const auto range = study.relation.range_of(ew);
  if (range == grinding::KpRelation::Range::far_outside) {
    r.status = study::Status::no_prediction;
    r.reason = "E_W = " + std::to_string(ew) + " J/(kg s) lies more than " + std::to_string(grinding::far_outside_factor) +
               "x outside the calibrated range [" + std::to_string(study.relation.fitted_min) + ", " +
               std::to_string(study.relation.fitted_max) + "]: no Kp or grinding time";
    return;
  }
  try {
    const study::Objectives o = study::objectives_of(study, ew, m.specific_impact_energy.stderr_, m.power.mean, m.powder_mass);
    study::Prediction p;
    p.kp = o.kp;
    p.kp_stderr = o.kp_stderr;
    p.grinding_time = o.grinding_time;
    p.grinding_time_stderr = o.grinding_time_stderr;
    p.grinding_time_mean95 = o.grinding_time_mean95;
    p.grinding_time_new_mill95 = o.grinding_time_new_mill95;
    p.specific_energy = o.specific_energy;
    p.throughput = o.throughput;
    p.objective = study::objective_value(study, o);
    p.objective_log_noise = study::objective_log_noise(study, ew, m.specific_impact_energy.stderr_, m.power.mean,
                                                       m.power.stderr_, m.powder_mass);
    p.extrapolated = range != grinding::KpRelation::Range::inside;
    r.predicted = p;
    r.status = study::Status::ok;
    r.reason.clear();
    r.feasible = (study.max_power <= 0 || m.power.mean <= study.max_power) &&
                 (study.max_ball_mass <= 0 || r.ball_mass <= study.max_ball_mass);
  } catch (const grinding::UnreachableTarget& e) {
    r.status = study::Status::no_prediction;
    r.reason = e.what();
  }
}

}  // namespace millopt::runner
