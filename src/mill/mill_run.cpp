#include "mill/mill_run.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <type_traits>

#include "mill/filling.h"
#include "mill/pot_slice.h"
#include "mill/pot_walls.h"
#include "mill/stability.h"

namespace millopt::mill {

Estimate batch_mean(std::span<const BatchRecord> b, double BatchRecord::*field) {
  Estimate e;
  const double n = static_cast<double>(b.size());
  for (const auto& r : b) e.mean += r.*field / n;
  if (b.size() < 2) return e;
  double ss = 0;
  for (const auto& r : b) ss += (r.*field - e.mean) * (r.*field - e.mean);
  e.stderr_ = std::sqrt(ss / (n - 1) / n);
  return e;
}

namespace {

double rms_speed(const dem::Particles& p) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
  return std::sqrt(s / static_cast<double>(p.size()));
}

// Kinetic (translation and rotation) plus potential energy of the charge [J], gravity along -y.
double mechanical_energy(const dem::Particles& p) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    const double w2 = p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i];
    e += 0.5 * p.mass[i] * v2 + 0.5 * w2 / p.inv_inertia[i] + p.mass[i] * standard_gravity * p.y[i];
  }
  return e;
}

void warn_once(MillResult& result, const std::string& text) {
  if (std::find(result.warnings.begin(), result.warnings.end(), text) == result.warnings.end()) result.warnings.push_back(text);
}

// The run-time bounds of stability.h, checked after each stretch of steps: a hard one stops the
// run with a diagnosis, a soft one leaves a warning (once).
template <class Engine>
void check_monitors(const Engine& engine, const char* phase, MillResult& result, double step_travel) {
  const auto fail = [&](std::uint32_t ball, const char* quantity, const std::string& cause, const char* fix) {
    throw dem::NumericalFailure({engine.step_count(), engine.time(), ball, quantity, cause + " (" + phase + ")", fix});
  };
  const double overlap = engine.max_overlap_ratio();
  if (overlap > stop_overlap_ratio)
    fail(engine.max_overlap_ball(), "overlap",
         "ball-ball overlap reached " + std::to_string(overlap * 100).substr(0, 5) + " % of the radius: the contact is too soft "
         "for the impact speed, or the step too large", "raise the Young's modulus or reduce run.time_step (\"auto\")");
  if (overlap > warn_overlap_ratio)
    warn_once(result, "ball-ball overlap reached more than " + std::to_string(static_cast<int>(warn_overlap_ratio * 100)) +
              " % of the radius: the balls are soft for these impacts");
  if (step_travel > stop_step_travel)
    fail(0, "speed", "a ball moved " + std::to_string(step_travel).substr(0, 5) + " radii in one step: contacts can be stepped over",
         "reduce run.time_step (\"auto\")");
  if (step_travel > warn_step_travel)
    warn_once(result, "a ball moved more than " + std::to_string(warn_step_travel).substr(0, 4) + " radii in one step");
}

// The energy balance of one batch against its bounds (its floor keeps a nearly idle charge, a
// centrifuging one, from failing on round-off).
template <class Engine>
void check_energy(const Engine& engine, const EnergyBalance& b, MillResult& result) {
  const double error = b.relative_error();
  if (error > stop_energy_error)
    throw dem::NumericalFailure({engine.step_count(), engine.time(), 0, "energy balance",
                                 "the pot's work and the contacts' dissipation differ by " + std::to_string(error * 100).substr(0, 5) +
                                     " % over one batch: the integration creates or loses energy",
                                 "reduce run.time_step (\"auto\")"});
  if (error > warn_energy_error)
    warn_once(result, "the energy balance of a batch is off by more than " +
                          std::to_string(static_cast<int>(warn_energy_error * 100)) + " %: the step resolves contacts coarsely");
}

// MillResult as bytes, for a checkpoint (the finished batches of a run in progress; the first
// slice's result while the second runs).
void save_result(dem::StateWriter& w, const MillResult& r) {
  static_assert(sizeof(MillResult) == 1344, "a field added to MillResult: save and load it here");
  for (const Estimate* e : {&r.specific_impact_energy, &r.specific_impact_energy_normal, &r.specific_impact_energy_full,
                            &r.specific_impact_energy_full_once, &r.specific_dissipation_normal, &r.power, &r.swing_power})
    w.value(*e);
  w.value(r.impact_energy);
  w.value(r.totals);
  w.array(r.batches);
  for (const double* v : {&r.sampled_time, &r.settle_time, &r.settle_speed, &r.stepping_wall_time, &r.presample_wall_time,
                          &r.particle_steps_per_second, &r.max_overlap_ratio, &r.max_step_travel, &r.contacts_per_ball,
                          &r.slice_scale})
    w.value(*v);
  for (const long* v : {&r.steps, &r.neighbour_builds, &r.tensile_clamps}) w.value(*v);
  w.value(r.stage_times);
  w.value(r.energy_balance);
  w.value(r.simulated_balls);
  for (const auto* s : {&r.periodic_slice, &r.capped_slice}) {
    w.value(s->has_value());
    if (*s) w.value(**s);
  }
  w.value<std::uint64_t>(r.warnings.size());
  for (const auto& t : r.warnings) w.text(t);
}

MillResult load_result(dem::StateReader& in) {
  MillResult r;
  for (Estimate* e : {&r.specific_impact_energy, &r.specific_impact_energy_normal, &r.specific_impact_energy_full,
                      &r.specific_impact_energy_full_once, &r.specific_dissipation_normal, &r.power, &r.swing_power})
    *e = in.value<Estimate>();
  r.impact_energy = in.value<double>();
  r.totals = in.value<ImpactTotals>();
  in.array(r.batches);
  for (double* v : {&r.sampled_time, &r.settle_time, &r.settle_speed, &r.stepping_wall_time, &r.presample_wall_time,
                    &r.particle_steps_per_second, &r.max_overlap_ratio, &r.max_step_travel, &r.contacts_per_ball,
                    &r.slice_scale})
    *v = in.value<double>();
  for (long* v : {&r.steps, &r.neighbour_builds, &r.tensile_clamps}) *v = in.value<long>();
  r.stage_times = in.value<dem::StageTimes>();
  r.energy_balance = in.value<EnergyBalance>();
  r.simulated_balls = in.value<int>();
  for (auto* s : {&r.periodic_slice, &r.capped_slice})
    if (in.value<bool>()) *s = in.value<SliceFigures>();
  const auto n = in.value<std::uint64_t>();
  for (std::uint64_t k = 0; k < n; ++k) r.warnings.push_back(in.text());
  return r;
}

// Where a run stands between two chunks: its stage, the stretch of steps it is in, and what the
// finished stretches measured. A checkpoint saves it beside the engine's, pot's and ledger's
// state.
struct Progress {
  enum class Stage : std::uint8_t { settling, warming_up, sampling };
  Stage stage = Stage::settling;
  int settle_extensions = 0;   // settling stretches added so far (at most 6)
  long stretch_end = 0;        // the step count at which the current stretch ends
  double spin_up_time = 0.0;   // [s] the clock when the pot started turning
  std::uint64_t next_snapshot = 0;
  int batch = 0;               // the batch in progress
  double energy_before = 0.0;  // [J] the charge's mechanical energy at its start
  double stretch_wall = 0.0;   // [s] stepping wall time of the current stretch, at the checkpoint
  double wall = 0.0;           // [s] stepping wall time of the run, at the checkpoint
  MillResult result;           // what the finished stretches measured

  void save(dem::StateWriter& w) const {
    w.value(stage);
    w.value(settle_extensions);
    w.value(stretch_end);
    w.value(spin_up_time);
    w.value(next_snapshot);
    w.value(batch);
    w.value(energy_before);
    w.value(stretch_wall);
    w.value(wall);
    save_result(w, result);
  }
  void load(dem::StateReader& r) {
    stage = r.value<Stage>();
    settle_extensions = r.value<int>();
    stretch_end = r.value<long>();
    spin_up_time = r.value<double>();
    next_snapshot = r.value<std::uint64_t>();
    batch = r.value<int>();
    energy_before = r.value<double>();
    stretch_wall = r.value<double>();
    wall = r.value<double>();
    result = load_result(r);
  }
};

// What a run's saved state starts with: the kind of step it was made by. "mill run 2": the
// contact histories hold the partings (impact_sink.h); "mill run 3": the engine holds its last
// half-step velocities (engine.h). An older state is refused.
constexpr const char* saved_run_kind = "mill run 3";
template <class Law, bool HasFins, bool HasRocking>
void save_kind(dem::StateWriter& w) {
  w.text(saved_run_kind);
  w.value(std::is_base_of_v<dem::HertzMindlin, Law>);
  w.value(sizeof(typename Law::real));
  w.value(HasFins);
  w.value(HasRocking);
}
template <class Law, bool HasFins, bool HasRocking>
void expect_kind(dem::StateReader& r) {
  const std::string kind = r.text();
  if (kind == "mill run")
    throw dem::StateMismatch("saved state of an older millopt (its contact histories lack the partings that E_W \"full_once\" needs)");
  if (kind == "mill run 2")
    throw dem::StateMismatch("saved state of an older millopt (it lacks the half-step velocities that continue a run bit for bit)");
  if (kind != saved_run_kind) throw dem::StateMismatch("saved state of something other than a mill run");
  r.expect(std::is_base_of_v<dem::HertzMindlin, Law>, "contact law");
  r.expect(sizeof(typename Law::real), "contact law precision");
  r.expect(HasFins, "fins");
  r.expect(HasRocking, "rocking");
}

template <class Law, bool HasFins, bool HasRocking>
MillResult run_specialised(const MillScene& scene, const SnapshotSink& snapshots, const Checkpoints* checkpoints) {
  const RunSettings& run = scene.run;
  const double dt = run.time_step;
  dem::Particles p;
  for (const auto& x : place_balls(scene.pot, scene.balls.diameter, scene.balls.count, run.seed))
    p.add_sphere(x, 0.5 * scene.balls.diameter, scene.balls.density);

  const dem::ContactParams ball_ball = dem::make_contact_params(scene.balls.material, scene.balls.material,
                                                                scene.balls.friction, scene.damping_ratio);
  const dem::ContactParams ball_wall = dem::make_contact_params(scene.balls.material, scene.wall.material,
                                                                scene.wall.friction, scene.damping_ratio);
  const double spin = rpm_to_rad_per_s(scene.speed_rpm);
  const Rocking rocking = scene.rocking.value_or(Rocking{});
  // The pot rests while the charge settles; the start time is fixed once settling is done.
  PotMotion resting(spin, rocking, INFINITY);
  PotWalls<HasFins, HasRocking> walls(scene.pot, resting, ball_wall, p.size(), run.threads,
                                      screen_reach_radii * 0.5 * scene.balls.diameter);
  const CollisionRule rule = collision_rule(scene);
  ImpactLedger ledger(run.threads, run.impact_speed, rule);
  dem::EngineSettings es;
  es.time_step = dt;
  es.gravity = Vec3(0, -standard_gravity, 0);
  es.skin = run.neighbour_skin;
  es.threads = run.threads;
  es.parting_memory = rule.hold_steps;
  if (scene.pot.periodic) {
    es.periodic_z = scene.pot.length;
    es.periodic_z_lower = -0.5 * scene.pot.length;
  }
  dem::Engine<Law, PotWalls<HasFins, HasRocking>, ImpactLedger> engine(es, ball_ball, p, walls, ledger);
  const auto steps_for = [dt](double seconds) { return std::max(1L, std::lround(seconds / dt)); };

  // Sample: batches of one revolution, or for a rocking mill of one swing period, enough of
  // them (at least 2) to cover the requested revolutions; each cut into batches_per_revolution.
  double batch_time = run.batch_revolutions * scene.revolution_period();
  int batches = run.sample_revolutions;
  if (HasRocking) {
    const double swing_period = 1.0 / rocking.frequency;
    batches = std::max(2, static_cast<int>(std::ceil(run.sample_revolutions * scene.revolution_period() / swing_period)));
    batch_time = run.batch_revolutions * swing_period;
  }
  batches *= run.batches_per_revolution;
  batch_time /= run.batches_per_revolution;
  const long batch_steps = steps_for(batch_time);
  double charge_mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i) charge_mass += p.mass[i];
  const double shell_speed = spin * scene.pot.radius();
  const double energy_scale = charge_mass * (0.5 * shell_speed * shell_speed + standard_gravity * scene.pot.diameter);

  // Where the run stands: at the start, or where a checkpoint left it.
  using Stage = Progress::Stage;
  Progress g;
  g.stretch_end = steps_for(run.settle_time);
  if (checkpoints && !checkpoints->resume.empty()) {
    dem::StateReader r(checkpoints->resume);
    expect_kind<Law, HasFins, HasRocking>(r);
    engine.load(r);
    walls.load(r);
    ledger.load(r);
    g.load(r);
    if (!r.at_end()) throw dem::StateMismatch("saved state longer than a mill run's");
  }
  MillResult& result = g.result;
  const double t_start = omp_get_wtime() - g.wall;
  double stretch_start = omp_get_wtime() - g.stretch_wall;
  const auto save = [&] {
    const double now = omp_get_wtime();
    g.wall = now - t_start;
    g.stretch_wall = now - stretch_start;
    dem::StateWriter w;
    save_kind<Law, HasFins, HasRocking>(w);
    engine.save(w);
    walls.save(w);
    ledger.save(w);
    g.save(w);
    checkpoints->save(w.bytes());
  };
  // Steps to the end of the current stretch in engine calls that end at the multiples of
  // chunk_steps (and at a snapshot), taking the snapshots due after spin-up and a checkpoint
  // when one is due.
  const auto run_stretch = [&] {
    const long end = g.stretch_end;
    while (engine.step_count() < end) {
      long stop = std::min(end, (engine.step_count() / chunk_steps + 1) * chunk_steps);
      const bool snapshot = snapshots && g.stage != Stage::settling && g.next_snapshot < scene.snapshot_times.size();
      const long at = snapshot ? std::lround((g.spin_up_time + scene.snapshot_times[g.next_snapshot]) / dt) : 0;
      if (snapshot && at <= stop) stop = std::max(engine.step_count(), at);
      engine.run(stop - engine.step_count());
      if (snapshot && engine.step_count() >= at) {
        const Mat3 q = walls.pose().orientation;
        Snapshot s{engine.time() - g.spin_up_time, p.id, {}, {}, q};
        for (std::size_t i = 0; i < p.size(); ++i) {
          s.position.push_back(q.transpose() * p.position(i));
          s.speed.push_back(p.velocity(i).norm());
        }
        snapshots(s);
        ++g.next_snapshot;
      }
      if (checkpoints && checkpoints->due && checkpoints->due()) save();
    }
  };

  // Settle: at least settle_time, extended (up to 4x) until the rms speed is below 1 cm/s.
  constexpr double settled_speed = 0.01;  // [m/s]
  if (g.stage == Stage::settling) {
    run_stretch();
    while (g.settle_extensions < 6 && rms_speed(p) > settled_speed) {
      ++g.settle_extensions;
      g.stretch_end += steps_for(0.5 * run.settle_time);
      run_stretch();
    }
    result.settle_time = engine.time();
    result.settle_speed = rms_speed(p);
    check_monitors(engine, "settling", result, engine.take_max_step_travel());
    if (result.settle_speed > settled_speed)
      result.warnings.push_back("charge not settled at spin-up: rms speed " + std::to_string(result.settle_speed) +
                                " m/s after " + std::to_string(result.settle_time) + " s");
    // Spin up; the warm-up is discarded.
    g.spin_up_time = engine.time();
    walls.start_motion(PotMotion(spin, rocking, g.spin_up_time));
    g.stage = Stage::warming_up;
    g.stretch_end = engine.step_count() + steps_for(run.warmup_revolutions * scene.revolution_period());
  }
  if (g.stage == Stage::warming_up) {
    run_stretch();
    check_monitors(engine, "warm-up", result, engine.take_max_step_travel());
    ledger.take();
    walls.take_power();
    engine.take_dissipation();
    engine.take_normal_dissipation();
    g.energy_before = mechanical_energy(p);
    result.presample_wall_time = omp_get_wtime() - t_start;
    g.stage = Stage::sampling;
    g.stretch_end = engine.step_count() + batch_steps;
    stretch_start = omp_get_wtime();
  }
  for (; g.batch < batches; ++g.batch) {
    run_stretch();
    const double batch_wall = omp_get_wtime() - stretch_start;
    const ImpactTotals t = ledger.take();
    const PowerTally power = walls.take_power();
    const double duration = static_cast<double>(batch_steps) * dt;
    result.totals.add(t);
    const double per = 1.0 / (scene.powder_mass * duration);  // paper Eq. 10 per unit time
    const double e_normal = t.total_energy(ImpactSpeed::normal) * per, e_full = t.total_energy(ImpactSpeed::full) * per;
    const double e_once = t.total_energy(ImpactSpeed::full_once) * per;
    const double d_normal = (power.dissipated_normal + engine.take_normal_dissipation()) * per;
    const double energy_after = mechanical_energy(p);
    const EnergyBalance balance{(power.tumbling + power.swing) * dt, power.dissipated + engine.take_dissipation(),
                                energy_after - g.energy_before, 0.01 * energy_scale};
    g.energy_before = energy_after;
    const double e_chosen = t.total_energy(run.impact_speed) * per;  // bit for bit one of the three above
    result.batches.push_back({duration, e_chosen, e_normal, e_full, e_once, d_normal,
                              power.tumbling / static_cast<double>(batch_steps),
                              power.swing / static_cast<double>(batch_steps), t.total_collisions(), balance, batch_wall});
    result.energy_balance.add(balance);
    const double travel = engine.take_max_step_travel();
    result.max_step_travel = std::max(result.max_step_travel, travel);
    check_monitors(engine, "sampling", result, travel);
    check_energy(engine, balance, result);
    result.sampled_time += duration;
    g.stretch_end += batch_steps;
    stretch_start = omp_get_wtime();
  }
  result.stepping_wall_time = omp_get_wtime() - t_start;

  // Reduce the batches.
  result.specific_impact_energy = batch_mean(result.batches, &BatchRecord::specific_impact_energy);
  result.power = batch_mean(result.batches, &BatchRecord::power);
  result.swing_power = batch_mean(result.batches, &BatchRecord::swing_power);
  result.specific_impact_energy_normal = batch_mean(result.batches, &BatchRecord::specific_impact_energy_normal);
  result.specific_impact_energy_full = batch_mean(result.batches, &BatchRecord::specific_impact_energy_full);
  result.specific_impact_energy_full_once = batch_mean(result.batches, &BatchRecord::specific_impact_energy_full_once);
  result.specific_dissipation_normal = batch_mean(result.batches, &BatchRecord::specific_dissipation_normal);
  result.impact_energy = result.totals.total_energy(run.impact_speed);
  result.steps = engine.step_count();
  result.particle_steps_per_second =
      static_cast<double>(result.steps) * static_cast<double>(p.size()) / result.stepping_wall_time;
  result.stage_times = engine.stage_times();
  result.neighbour_builds = engine.neighbours().builds();
  result.max_overlap_ratio = engine.max_overlap_ratio();
  result.tensile_clamps = engine.tensile_clamps();
  result.contacts_per_ball = 2.0 * static_cast<double>(engine.touching_pairs()) / static_cast<double>(p.size());
  return std::move(g.result);
}

using Runner = MillResult (*)(const MillScene&, const SnapshotSink&, const Checkpoints*);

// The table of specialised steps: one instance per (law, its precision, fins, rocking), picked
// once per scene.
template <class Law>
Runner pick(bool fins, bool rocking) {
  if (fins) return rocking ? &run_specialised<Law, true, true> : &run_specialised<Law, true, false>;
  return rocking ? &run_specialised<Law, false, true> : &run_specialised<Law, false, false>;
}
template <class Law>
Runner pick(dem::LawPrecision precision, bool fins, bool rocking) {
  return precision == dem::LawPrecision::single_precision ? pick<dem::SinglePrecision<Law>>(fins, rocking)
                                                           : pick<Law>(fins, rocking);
}

}  // namespace

MillResult run_mill(const MillScene& scene, const SnapshotSink& snapshots, const Checkpoints* checkpoints) {
  if (scene.run.periodic_slice > 0.0) {
    // A checkpoint of a sliced run names its part (0 the periodic slice, 1 the capped one) and,
    // in the second, holds the first's result.
    std::uint8_t part = 0;
    std::optional<MillResult> first;
    std::string resume;
    if (checkpoints && !checkpoints->resume.empty()) {
      dem::StateReader in(checkpoints->resume);
      part = in.value<std::uint8_t>();
      if (part > 1 || (part == 1 && !scene.run.end_correction)) throw dem::StateMismatch("saved state of another slice");
      if (part == 1) first = load_result(in);
      resume = in.text();
      if (!in.at_end()) throw dem::StateMismatch("saved state longer than a sliced run's");
    }
    const auto part_checkpoints = [&](std::uint8_t k) {
      std::optional<Checkpoints> c;
      if (!checkpoints) return c;
      c.emplace();
      c->due = checkpoints->due;
      c->save = [&first, checkpoints, k](const std::string& state) {
        dem::StateWriter w;
        w.value(k);
        if (k == 1) save_result(w, *first);
        w.text(state);
        checkpoints->save(w.bytes());
      };
      if (part == k) c->resume = std::move(resume);
      return c;
    };
    const auto run_slice = [&](const MillScene& slice, const SnapshotSink& sink, const std::optional<Checkpoints>& c) {
      MillResult r = run_mill(slice, sink, c ? &*c : nullptr);
      r.slice_scale = static_cast<double>(scene.balls.count) / slice.balls.count;
      for (Estimate* e : {&r.power, &r.swing_power}) {
        e->mean *= r.slice_scale;
        e->stderr_ *= r.slice_scale;
      }
      for (auto& b : r.batches) {
        b.power *= r.slice_scale;
        b.swing_power *= r.slice_scale;
      }
      return r;
    };
    MillResult r = part == 0 ? run_slice(periodic_slice_of(scene), snapshots, part_checkpoints(0)) : std::move(*first);
    if (scene.run.end_correction) {
      first = r;
      return whole_pot_from_slices(r, run_slice(capped_slice_of(scene), nullptr, part_checkpoints(1)));
    }
    // Measured: the 60 L pot without fins at 0.6 Nc (voigt, auto step, 1 + 2 revolutions) gave
    // E_W 6.49 +- 0.08 on a 0.12 m slice against 7.08 +- 0.07 J/(kg s) for the whole pot.
    if (!scene.pot.fins.present())
      warn_once(r, "periodic slice of a pot without fins: the end plates it leaves out help drag a smooth charge "
                   "(60 L pot, 0.6 Nc: E_W 8 % and power 3 % below the whole pot); run.end_correction puts them back");
    return r;
  }
  const bool fins = scene.pot.fins.present();
  const bool rocking = scene.rocking.has_value() && scene.rocking->amplitude > 0.0;
  const dem::LawPrecision precision = scene.run.law_precision;
  const Runner runner = scene.law == dem::ContactLaw::linear_voigt ? pick<dem::LinearVoigt>(precision, fins, rocking)
                                                                    : pick<dem::HertzMindlin>(precision, fins, rocking);
  MillResult r = runner(scene, snapshots, checkpoints);
  r.simulated_balls = scene.balls.count;
  return r;
}

}  // namespace millopt::mill
