#pragma once
// The DEM step, instantiated once per (contact law, boundary, impact sink) so that a scene runs
// only the code it needs. One step, in named stages:
//
//   1. kick-drift   v += dt/2 a, omega += dt/2 alpha, x += dt v   (velocity Verlet, first half;
//                   after the first step of a run() call, fused into stage 4 of the step before)
//   2. neighbours   rebuild the Verlet list when a ball moved more than skin/2
//   3. pair forces  ball-ball contacts over the candidate pairs, each thread's into the force
//                   arrays of its own balls (seeded with gravity) and into a small halo
//                   accumulator for the balls beyond its range that its pairs reach
//   4. finish       add the lower threads' halos in thread order and the boundary forces, and kick
//                   v += dt/2 a, omega += dt/2 alpha               (velocity Verlet, second half)
//
// The candidate pairs are the list's pairs within contact_skin of touching, refreshed from the whole
// list (in the same pass as that step's pair forces) whenever the balls may have closed by
// contact_skin since the last refresh: twice the sum over the steps of the fastest ball's drift.
// A pair outside them cannot touch, and touching pairs are always inside, so the contacts, their
// order and every sum are those of a pass over the whole list; most steps look at about half of
// the pairs (1.5 of 2.7 a ball in the 60 L reference). The boundary is told the same travel
// (ball_travel.h), so that it too can keep a screen of the balls near its surfaces.
//
// A monosized charge (every ball of one radius and mass, checked at each run() call) runs a pair
// stage that takes them as constants instead of loading four per pair; same arithmetic, so the
// same results bit for bit (tests/dem/uniform_balls_test.cpp).
//
// Velocity Verlet is second order and symplectic for the springs, so energy does not drift in
// long runs. The dashpots and the slider see the half-step velocity, as in LAMMPS and LIGGGHTS.
// That lag is not what limits accuracy: a contact starts at a random phase within a step, and
// the dashpot force switches on with it, a first-order error that no smoother velocity estimate
// removes (restitution_test measures it; a full-step velocity predictor was tried and gained
// nothing). Spheres need no orientation: the angular velocity alone enters the kinematics.
//
// Threads work on fixed contiguous particle ranges ("logical threads"), each writing only its own
// balls' forces and its own halo; the halos are added in thread order. The list is in cell order
// and j > i, so a range's pairs reach only a cell layer or two beyond it: the halo is a small
// fraction of the range, not an accumulator over all the balls.
// The same input and logical thread count therefore give bit-identical results, however OpenMP
// schedules the work.
//
// Nor do the ends of run() calls change a result: run(a); run(b) is run(a + b) bit for bit
// (tests/dem/determinism_test.cpp, SplitRuns). A fused kick v += dt a rounds otherwise than two
// half kicks, so a call's last step, which kicks its second half alone (the callers read
// whole-step velocities), keeps the half-step velocities, and the next call kicks those by
// dt a as a step within a call would. The candidate pairs and the boundary's screen are made
// afresh at each call, which changes no result either (candidate_pairs_test, pot_walls_test).
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dem/ball_travel.h"
#include "dem/contact_batch.h"
#include "dem/contact_law.h"
#include "dem/impact_sink.h"
#include "dem/neighbor_list.h"
#include "dem/numerical_failure.h"
#include "dem/particles.h"
#include "dem/state_stream.h"

namespace millopt::dem {

struct EngineSettings {
  double time_step = 1e-5;              // [s]
  Vec3 gravity = Vec3(0.0, -9.81, 0.0);  // [m/s^2]
  double skin = 0.0;                    // neighbour-list skin [m]; 0 = 0.4 x largest radius (bench/mill_bench)
  double contact_skin = 0.0;            // candidate pairs' margin [m]; 0 = skin / 6 (bench/mill_bench)
  int threads = 1;                      // logical threads (fixes the summation order)
  // > 0: z is periodic over [periodic_z_lower, periodic_z_lower + periodic_z) [m] (see
  // NeighborList); the boundary must then be uniform along z.
  double periodic_z = 0.0, periodic_z_lower = 0.0;
  double start_time = 0.0;  // [s] the clock at step 0 (to go on from a state another engine left)
  // Steps for which a pair's parting is kept across neighbour rebuilds (the sink's hold:
  // mill/impact_ledger.h); older ones are forgotten there.
  long parting_memory = 1L << 31;
};

// Wall time spent in each stage [s], summed over the steps taken.
struct StageTimes {
  double integrate = 0.0, neighbours = 0.0, pair_forces = 0.0, finish = 0.0;
  double total() const { return integrate + neighbours + pair_forces + finish; }
  void add(const StageTimes& o) { integrate += o.integrate; neighbours += o.neighbours; pair_forces += o.pair_forces; finish += o.finish; }
};

template <class Law, class Boundary, class Sink>
class Engine {
 public:
  Engine(const EngineSettings& settings, const ContactParams& ball_ball, Particles& particles, Boundary& boundary,
         Sink& sink)
      : settings_(checked(settings, particles)), ball_ball_(ball_ball), p_(particles), boundary_(boundary),
        sink_(sink), list_(settings_.skin, settings_.threads), halo_(settings_.threads),
        candidates_(settings_.threads), batches_(settings_.threads), clamps_(settings_.threads, 0),
        max_overlap_(settings_.threads, 0.0), tallies_(settings_.threads),
        time_(settings_.start_time) {
    if (settings_.periodic_z > 0.0) list_.set_periodic_z(settings_.periodic_z, settings_.periodic_z_lower);
  }

  // Advances `steps` steps. Throws NumericalFailure on a non-finite state or a ball that left
  // the boundary; the state is then the one of the failing step. Between calls the velocities
  // are those of a whole step; within a call each ball's second half kick is followed at once
  // by the next step's first half kick and drift (stage 4 then 1, one pass over the balls), and
  // across calls as well unless the caller has set velocities, forces or masses in between
  // (kick_drift).
  void run(long steps) {
    uniform_ = UniformBalls::of(p_);  // the radii and masses may have been set between calls
    if (!initialised_) {
      rebuild();
      evaluate_forces(false, false);
      initialised_ = true;
    }
    if (steps <= 0) return;
    const double t0 = omp_get_wtime();
    advance_clock();
    kick_drift();
    double moved = worst_displacement();
    refresh_candidates_ = true;  // positions may have been set between calls
    times_.integrate += omp_get_wtime() - t0;
    for (long s = 0; s < steps; ++s) {
      const double t1 = omp_get_wtime();
      if (moved > 0.5 * list_.skin()) rebuild();
      times_.neighbours += omp_get_wtime() - t1;
      const bool more = s + 1 < steps;
      evaluate_forces(true, more);
      if (more) {
        advance_clock();
        moved = worst_displacement();
        track_travel();
      }
    }
    holding_ = true;  // the last step's finish kept its half-step velocities
  }

  // The state a continuation needs, for a checkpoint between two run() calls: the particles (the
  // caller's, which this engine steps), the neighbour list with its springs, the clock, the step
  // count and the tallies (clamps, largest overlap, dissipation, speeds, stage times). What a
  // run() call makes afresh at its start (the candidate pairs, the halos' contents) is left out;
  // the boundary and the sink save their own beside it. With them go the half-step velocities
  // the last step kept (kick_drift), so that a loaded engine's next step is the one an
  // uninterrupted run takes. An engine of the same settings that
  // loads it goes on bit for bit as this one would; other settings are refused (StateMismatch).
  void save(StateWriter& w) const {
    each_setting([&w](const auto& v, const char*) { w.value(v); });
    p_.save(w);
    list_.save(w);
    w.value(initialised_);
    w.value(travel_);
    w.value(refreshes_);
    w.array(clamps_);
    w.array(max_overlap_);
    for (const Tally& t : tallies_) {
      w.value(t.dissipated);
      w.value(t.dissipated_normal);
      w.value(t.max_speed2);
      w.value(t.step_speed2);
      w.value(t.displacement);
      w.value(t.max_overlap_ball);
    }
    w.value(times_);
    w.value(time_);
    w.value(step_);
    w.value(holding_);
    for (const auto& v : held_) w.array(v);
  }
  void load(StateReader& r) {
    each_setting([&r](const auto& v, const char* what) { r.expect(v, what); });
    p_.load(r);
    list_.load(r);
    initialised_ = r.value<bool>();
    travel_ = r.value<double>();
    refreshes_ = r.value<long>();
    r.array(clamps_);
    r.array(max_overlap_);
    if (clamps_.size() != tallies_.size() || max_overlap_.size() != tallies_.size())
      throw StateMismatch("saved engine tallies of another thread count");
    for (Tally& t : tallies_) {
      t.dissipated = r.value<double>();
      t.dissipated_normal = r.value<double>();
      t.max_speed2 = r.value<double>();
      t.step_speed2 = r.value<double>();
      t.displacement = r.value<double>();
      t.max_overlap_ball = r.value<std::uint32_t>();
    }
    times_ = r.value<StageTimes>();
    time_ = r.value<double>();
    step_ = r.value<long>();
    holding_ = r.value<bool>();
    for (auto& v : held_) {
      r.array(v);
      if (holding_ && v.size() != p_.size()) throw StateMismatch("saved half-step velocities of another ball count");
    }
    size_halos();
    refresh_candidates_ = true;
  }

  double time() const { return time_; }
  long step_count() const { return step_; }
  const EngineSettings& settings() const { return settings_; }
  const NeighborList& neighbours() const { return list_; }
  const StageTimes& stage_times() const { return times_; }
  // Damped contacts whose force would have been tensile, set to zero instead.
  long tensile_clamps() const { long c = 0; for (long v : clamps_) c += v; return c; }
  // Largest ball-ball overlap seen, relative to the smaller radius, and the caller id of a ball in
  // that contact.
  double max_overlap_ratio() const { return *std::max_element(max_overlap_.begin(), max_overlap_.end()); }
  std::uint32_t max_overlap_ball() const {
    const auto t = std::max_element(max_overlap_.begin(), max_overlap_.end()) - max_overlap_.begin();
    return tallies_[t].max_overlap_ball;
  }
  // Energy the ball-ball contacts dissipated since the last call [J]; then cleared.
  double take_dissipation() {
    double w = 0;
    for (auto& t : tallies_) { w += t.dissipated; t.dissipated = 0.0; }
    return w;
  }
  // Its normal part (the normal dashpot and the no-tension clamp) since the last call [J]; then cleared.
  double take_normal_dissipation() {
    double w = 0;
    for (auto& t : tallies_) { w += t.dissipated_normal; t.dissipated_normal = 0.0; }
    return w;
  }
  // Largest ball speed times the step since the last call, relative to the smallest radius; then cleared.
  double take_max_step_travel() {
    double v = 0;
    for (auto& t : tallies_) { v = std::max(v, t.max_speed2); t.max_speed2 = 0.0; }
    return std::sqrt(v) * settings_.time_step / p_.min_radius();
  }
  // Candidate pairs at the last refresh, and the refreshes so far.
  std::size_t candidate_pairs() const {
    std::size_t c = 0;
    for (const auto& k : candidates_) c += k.size();
    return c;
  }
  long candidate_refreshes() const { return refreshes_; }
  // Contacts (touching pairs) in the current list.
  std::size_t touching_pairs() const {
    std::size_t c = 0;
    for (auto f : list_.touching) c += f;
    return c;
  }

 private:
  // Forces and torques on balls [range_end(t), touch_end(t)), beyond thread t's range.
  struct Halo { std::vector<double> fx, fy, fz, tx, ty, tz; };
  struct ForceView { double *fx, *fy, *fz, *tx, *ty, *tz; };
  struct alignas(64) Tally {  // per thread, on its own cache line
    double dissipated = 0.0;    // by ball-ball contacts [J]
    double dissipated_normal = 0.0;  // its normal part [J]
    double max_speed2 = 0.0;    // [m^2/s^2]
    double step_speed2 = 0.0;   // in the last drift [m^2/s^2]
    double displacement = 0.0;  // largest in the thread's range since the last build [m]
    std::uint32_t max_overlap_ball = 0;  // caller id
  };

  static EngineSettings checked(EngineSettings s, const Particles& p) {
    if (!(s.time_step > 0.0) || !std::isfinite(s.time_step))
      throw std::invalid_argument("time step must be positive and finite, in s");
    if (!s.gravity.allFinite()) throw std::invalid_argument("gravity must be finite");
    if (s.threads < 1) throw std::invalid_argument("thread count must be at least 1");
    if (!std::isfinite(s.start_time)) throw std::invalid_argument("start time must be finite, in s");
    if (s.parting_memory < 0 || s.parting_memory > (1L << 31)) throw std::invalid_argument("parting memory must be 0 to 2^31 steps");
    if (p.size() == 0) throw std::invalid_argument("a simulation needs at least one particle");
    if (s.skin == 0.0) s.skin = 0.4 * p.max_radius();
    if (!(s.contact_skin >= 0.0) || !std::isfinite(s.contact_skin))
      throw std::invalid_argument("contact skin must be >= 0 and finite, in m");
    if (s.contact_skin == 0.0) s.contact_skin = s.skin / 6.0;
    return s;
  }

  void rebuild() {
    try {
      list_.build(p_, [this](const std::vector<std::uint32_t>& order) { boundary_.permute(order); }, step_stamp(step_),
                  static_cast<std::uint32_t>(settings_.parting_memory));
    } catch (const std::runtime_error& e) {
      // Balls flung far apart within one step: the grid cannot hold them. Name the one that moved most.
      std::size_t worst = 0;
      double worst_speed = -1;
      for (std::size_t i = 0; i < p_.size(); ++i) {
        const double v2 = p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i];
        if (!(v2 <= worst_speed)) { worst_speed = v2; worst = i; }
      }
      throw NumericalFailure({step_, time_, p_.id[worst], "position",
                              std::string("balls flung apart in one step (") + e.what() + ")",
                              "reduce run.time_step (use \"auto\") or check the contact stiffness"});
    }
    size_halos();
    refresh_candidates_ = true;  // they hold list indices
  }

  void size_halos() {
    for (int t = 0; t < settings_.threads; ++t) {
      Halo& h = halo_[t];
      for (auto* v : {&h.fx, &h.fy, &h.fz, &h.tx, &h.ty, &h.tz}) v->resize(list_.touch_end(t) - list_.range_end(t));
    }
  }

  // What a saved state must share with the engine that loads it, each with its name.
  template <class F>
  void each_setting(F&& f) const {
    f(settings_.time_step, "time step");
    f(settings_.gravity.x(), "gravity");
    f(settings_.gravity.y(), "gravity");
    f(settings_.gravity.z(), "gravity");
    f(settings_.skin, "neighbour skin");
    f(settings_.contact_skin, "contact skin");
    f(settings_.threads, "thread count");
    f(settings_.periodic_z, "periodic length");
    f(settings_.periodic_z_lower, "periodic bound");
    f(settings_.parting_memory, "parting memory");
  }

  // After a drift: two balls have closed by at most twice the fastest ball's travel since the
  // candidates' refresh; refresh them before that could reach contact_skin. The margin of 1 %
  // covers the rounding of the positions by far. A NaN speed refreshes too (and fails the step).
  void track_travel() {
    double v2 = 0.0;
    for (int t = 0; t < settings_.threads; ++t) v2 = std::max(v2, tallies_[t].step_speed2);
    travel_ += settings_.time_step * std::sqrt(v2);
    if (!(2.0 * travel_ < 0.99 * settings_.contact_skin)) refresh_candidates_ = true;
  }

  void advance_clock() {
    time_ += settings_.time_step;
    ++step_;
  }

  // Stage 1 on its own, at the start of a run() call. When the velocities are those the last
  // call ended with (its held half-step velocities kicked by dt/2 a give them, bit for bit), the
  // held ones get the whole kick dt a that a step within a call gives them; else the half kick.
  void kick_drift() {
    const int T = settings_.threads;
    bool resume = holding_ && held_[0].size() == p_.size();
    holding_ = false;
    if (resume) {
#pragma omp parallel for num_threads(T) schedule(static, 1) reduction(&& : resume)
      for (int t = 0; t < T; ++t) resume = as_held(t) && resume;
    }
#pragma omp parallel num_threads(T)
    for (int t = omp_get_thread_num(); t < T; t += omp_get_num_threads()) {
      if (resume) exchange_held(t, true);
      integrate(t, resume ? 2 : 1, true);
    }
    for (auto& v : held_) v.resize(p_.size());
  }

  // Whether thread t's balls have the velocities their held ones kicked as the last call's last
  // step did (integrate's half kick, spelled alike).
  bool as_held(int t) const {
    const std::size_t lo = list_.range_begin(t), hi = list_.range_end(t);
    const double kick = 0.5 * settings_.time_step;
    const auto& [hx, hy, hz, gx, gy, gz] = held_;
    bool same = true;
    for (std::size_t i = lo; i < hi; ++i) {
      const double km = kick * p_.inv_mass[i], ki = kick * p_.inv_inertia[i];
      same &= (hx[i] + km * p_.fx[i] == p_.vx[i]) & (hy[i] + km * p_.fy[i] == p_.vy[i]) &
              (hz[i] + km * p_.fz[i] == p_.vz[i]) & (gx[i] + ki * p_.tx[i] == p_.wx[i]) &
              (gy[i] + ki * p_.ty[i] == p_.wy[i]) & (gz[i] + ki * p_.tz[i] == p_.wz[i]);
    }
    return same;
  }
  // Thread t's velocities from the held ones (`back`), or into them.
  void exchange_held(int t, bool back) {
    const std::size_t lo = list_.range_begin(t), hi = list_.range_end(t);
    std::vector<double>* v[] = {&p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz};
    for (int k = 0; k < 6; ++k) {
      const std::vector<double>* from = back ? &held_[k] : v[k];
      std::vector<double>* to = back ? v[k] : &held_[k];
      std::copy(from->begin() + lo, from->begin() + hi, to->begin() + lo);
    }
  }

  // Over thread t's balls: `half_kicks` (0, 1 or 2) times v += dt/2 F/m and omega += dt/2 T/I,
  // then with `drift` x += dt v, tracking the largest speed and displacement since the last build.
  // Plain loops over the arrays, which gcc vectorises.
  void integrate(int t, int half_kicks, bool drift) {
    const std::size_t lo = list_.range_begin(t), hi = list_.range_end(t);
    const double dt = settings_.time_step, kick = 0.5 * dt * half_kicks;
    double *__restrict vx = p_.vx.data(), *__restrict vy = p_.vy.data(), *__restrict vz = p_.vz.data();
    double *__restrict wx = p_.wx.data(), *__restrict wy = p_.wy.data(), *__restrict wz = p_.wz.data();
    const double *__restrict fx = p_.fx.data(), *__restrict fy = p_.fy.data(), *__restrict fz = p_.fz.data();
    const double *__restrict tx = p_.tx.data(), *__restrict ty = p_.ty.data(), *__restrict tz = p_.tz.data();
    const double *__restrict im = p_.inv_mass.data(), *__restrict ii = p_.inv_inertia.data();
    if (half_kicks > 0) {
#pragma omp simd
      for (std::size_t i = lo; i < hi; ++i) {
        const double km = kick * im[i], ki = kick * ii[i];
        vx[i] += km * fx[i]; vy[i] += km * fy[i]; vz[i] += km * fz[i];
        wx[i] += ki * tx[i]; wy[i] += ki * ty[i]; wz[i] += ki * tz[i];
      }
    }
    if (!drift) return;
    double *__restrict x = p_.x.data(), *__restrict y = p_.y.data(), *__restrict z = p_.z.data();
    const double *__restrict x0 = list_.reference_x(), *__restrict y0 = list_.reference_y(),
                 *__restrict z0 = list_.reference_z();
    double v2max = 0.0, moved2 = 0.0, sum2 = 0.0;  // the sum only to catch a NaN
#pragma omp simd reduction(max : v2max, moved2) reduction(+ : sum2)
    for (std::size_t i = lo; i < hi; ++i) {
      x[i] += dt * vx[i]; y[i] += dt * vy[i]; z[i] += dt * vz[i];
      v2max = std::max(v2max, vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
      const double ex = x[i] - x0[i], ey = y[i] - y0[i], ez = z[i] - z0[i], d2 = ex * ex + ey * ey + ez * ez;
      moved2 = std::max(moved2, d2);
      sum2 += d2;
    }
    tallies_[t].step_speed2 = v2max;
    tallies_[t].max_speed2 = std::max(tallies_[t].max_speed2, v2max);
    tallies_[t].displacement = std::isfinite(sum2) ? std::sqrt(moved2) : NAN;
  }

  // The largest displacement since the last build over all threads; fails on a non-finite state.
  double worst_displacement() {
    double worst = 0.0;
    bool finite = true;  // std::max would drop a NaN
    for (int t = 0; t < settings_.threads; ++t) {
      finite = finite && std::isfinite(tallies_[t].displacement);
      worst = std::max(worst, tallies_[t].displacement);
    }
    if (!finite) fail_first_nonfinite();
    return worst;
  }

  // Stages 3 and 4 (and with `drift`, stage 1 of the next step), in one parallel region: every
  // halo is complete at the barrier.
  void evaluate_forces(bool kick, bool drift) {
    const double t0 = omp_get_wtime();
    // travel_ restarts from zero after a refresh of the candidates (below).
    boundary_.begin_force_evaluation(time_, BallTravel{refresh_candidates_, travel_, step_stamp(step_)});
    const int T = settings_.threads;
    const bool periodic = list_.periodic();
    escaped_.assign(T, no_particle);
    double t1 = t0;
#pragma omp parallel num_threads(T)
    {
      for (int t = omp_get_thread_num(); t < T; t += omp_get_num_threads()) {
        if (periodic) uniform_ ? pair_forces<true, true>(t) : pair_forces<true, false>(t);
        else uniform_ ? pair_forces<false, true>(t) : pair_forces<false, false>(t);
      }
#pragma omp barrier
#pragma omp master
      t1 = omp_get_wtime();
      for (int t = omp_get_thread_num(); t < T; t += omp_get_num_threads()) finish(t, kick, drift);
    }
    times_.pair_forces += t1 - t0;
    times_.finish += omp_get_wtime() - t1;
    if (refresh_candidates_) {
      refresh_candidates_ = false;
      travel_ = 0.0;
      ++refreshes_;
    }
    for (int t = 0; t < T; ++t)
      if (escaped_[t] != no_particle) fail_escaped(escaped_[t]);
  }

  // Periodic: the pair's image shift along z is added (the non-periodic step does not load it).
  // Uniform: all balls have one radius and mass, which the pair stage then does not load.
  // Pass 1 of the batched pair stage (see contact_batch.h); each full batch is flushed.
  template <bool Periodic, bool Uniform>
  void pair_forces(int t) {
    const std::size_t lo = list_.range_begin(t), hi = list_.range_end(t);
    set_gravity(lo, hi);
    Halo& h = halo_[t];
    for (auto* v : {&h.fx, &h.fy, &h.fz, &h.tx, &h.ty, &h.tz}) std::fill(v->begin(), v->end(), 0.0);
    ContactBatch& batch = batches_[t];
    PairTally tally{0, max_overlap_[t], 0.0, 0.0};
    const double *__restrict x = p_.x.data(), *__restrict y = p_.y.data(), *__restrict z = p_.z.data();
    const double* __restrict radius = p_.radius.data();
    const std::uint32_t *__restrict owner = list_.owner.data(), *__restrict partner = list_.partner.data();
    const double* __restrict shift_z = list_.shift_z.data();
    std::uint8_t* __restrict touching = list_.touching.data();
    std::uint32_t* __restrict parted = list_.parted.data();
    const std::uint32_t now = step_stamp(step_);
    batch.size = 0;
    // i's centre minus j's, squared, and r_i + r_j, for list pair k.
    const auto gap = [&](std::uint32_t k) {
      const std::uint32_t i = owner[k], j = partner[k];
      const Plain3 d = pair_separation<Periodic>(x, y, z, shift_z, i, j, k);
      return std::pair{dot(d, d), Uniform ? uniform_.radius + uniform_.radius : radius[i] + radius[j]};
    };
    // Pass 1 for pair k: kept when touching; a pair that has come apart loses its spring and
    // notes the step (integer arithmetic, so that the only branch is on the rare end of a contact).
    const auto filter = [&](std::uint32_t k, double dist2, double rsum) {
      const bool apart = dist2 >= rsum * rsum;  // false for a NaN: it counts as touching, to surface it
      if (touching[k] & static_cast<std::uint8_t>(apart)) {
        touching[k] = 0;
        parted[k] = now;
        list_.spring_x[k] = list_.spring_y[k] = list_.spring_z[k] = 0.0;
      }
      batch.offer(k, !apart);
      if (batch.full()) flush_pairs<Periodic, Uniform>(t, tally);
    };
    // Flat loops over the thread's pairs: a loop per ball would mispredict its exit every ball
    // (about three pairs each).
    std::vector<std::uint32_t>& cand = candidates_[t];
    const std::uint32_t first = list_.begin(lo), last = list_.begin(hi);
    if (refresh_candidates_) {  // the whole list, keeping the pairs within contact_skin of touching
      cand.resize(last - first);  // room for all; shrunk to the kept ones below
      std::uint32_t* __restrict kept = cand.data();
      const double reach = settings_.contact_skin;
      std::size_t count = 0;
      for (std::uint32_t k = first; k < last; ++k) {
        const auto [dist2, rsum] = gap(k);
        kept[count] = k;
        count += !(dist2 >= (rsum + reach) * (rsum + reach));  // a NaN is kept
        filter(k, dist2, rsum);
      }
      cand.resize(count);
    } else {
      const std::uint32_t* __restrict kept = cand.data();
      for (std::size_t m = 0; m < cand.size(); ++m) {
        const auto [dist2, rsum] = gap(kept[m]);
        filter(kept[m], dist2, rsum);
      }
    }
    flush_pairs<Periodic, Uniform>(t, tally);
    clamps_[t] += tally.clamps;
    max_overlap_[t] = tally.worst_overlap;
    tallies_[t].dissipated += tally.dissipated;
    tallies_[t].dissipated_normal += tally.dissipated_normal;
  }

  struct PairTally {
    long clamps;
    double worst_overlap;      // relative to the smaller radius
    double dissipated;         // [J]
    double dissipated_normal;  // [J]
  };

  // Passes 2 and 3: the law over the batch, then springs, onsets and forces out, in batch order.
  template <bool Periodic, bool Uniform>
  void flush_pairs(int t, PairTally& tally) {
    ContactBatch& b = batches_[t];
    b.template compute_forces<Law, Periodic, Uniform>(p_, list_, ball_ball_, settings_.time_step, uniform_);
    // Ball i is in the thread's range; ball j is too, or in its halo (no branch: a pointer pair).
    const ForceView own{p_.fx.data(), p_.fy.data(), p_.fz.data(), p_.tx.data(), p_.ty.data(), p_.tz.data()};
    Halo& hl = halo_[t];
    const ForceView target[2] = {own, {hl.fx.data(), hl.fy.data(), hl.fz.data(), hl.tx.data(), hl.ty.data(), hl.tz.data()}};
    const std::size_t halo_first = list_.range_end(t);
    const LawLanes& f = b.law;
    const std::uint32_t now = step_stamp(step_);
    for (std::size_t h = 0; h < b.size; ++h) {
      const std::uint32_t k = b.pair[h], i = b.ball_i[h], j = b.ball_j[h];
      list_.spring_x[k] = f.sx[h]; list_.spring_y[k] = f.sy[h]; list_.spring_z[k] = f.sz[h];
      if (!list_.touching[k]) {
        list_.touching[k] = 1;
        sink_.on_impact(t, ContactKind::ball_ball, b.impact_mass[h], b.normal_speed[h], std::sqrt(b.speed2[h]),
                        steps_apart(list_.parted[k], now));
      }
      const double ri = Uniform ? uniform_.radius : p_.radius[i], rj = Uniform ? uniform_.radius : p_.radius[j];
      tally.clamps += f.clamped[h];
      tally.dissipated += f.dissipated[h];
      tally.dissipated_normal += f.dissipated_normal[h];
      if (f.overlap[h] > tally.worst_overlap * std::min(ri, rj)) {  // rare: only when the record is beaten
        tally.worst_overlap = f.overlap[h] / std::min(ri, rj);
        tallies_[t].max_overlap_ball = p_.id[i];
      }
      // n x F_t: the torque on a ball of radius r is -r n x F_t, for i and for j alike.
      const double cx = f.ny[h] * f.tz[h] - f.nz[h] * f.ty[h], cy = f.nz[h] * f.tx[h] - f.nx[h] * f.tz[h],
                   cz = f.nx[h] * f.ty[h] - f.ny[h] * f.tx[h];
      const bool beyond = j >= halo_first;
      const ForceView& b_j = target[beyond];
      const std::size_t jj = beyond ? j - halo_first : j;
      own.fx[i] += f.fx[h]; own.fy[i] += f.fy[h]; own.fz[i] += f.fz[h];
      b_j.fx[jj] -= f.fx[h]; b_j.fy[jj] -= f.fy[h]; b_j.fz[jj] -= f.fz[h];
      own.tx[i] -= ri * cx; own.ty[i] -= ri * cy; own.tz[i] -= ri * cz;
      b_j.tx[jj] -= rj * cx; b_j.ty[jj] -= rj * cy; b_j.tz[jj] -= rj * cz;
    }
    b.size = 0;
  }

  // Force = gravity, torque = 0 on balls [lo, hi).
  void set_gravity(std::size_t lo, std::size_t hi) {
    const Vec3 g = settings_.gravity;
    const double gx = g.x(), gy = g.y(), gz = g.z();
    double *__restrict fx = p_.fx.data(), *__restrict fy = p_.fy.data(), *__restrict fz = p_.fz.data();
    double *__restrict tx = p_.tx.data(), *__restrict ty = p_.ty.data(), *__restrict tz = p_.tz.data();
    const double* __restrict mass = p_.mass.data();
#pragma omp simd
    for (std::size_t i = lo; i < hi; ++i) {
      fx[i] = mass[i] * gx; fy[i] = mass[i] * gy; fz[i] = mass[i] * gz;
      tx[i] = ty[i] = tz[i] = 0.0;
    }
  }

  // Stage 4: the lower threads' halos in thread order (gravity and the thread's own pair forces
  // are in the force arrays already), the boundary, then the kicks.
  void finish(int t, bool kick, bool drift) {
    const std::size_t lo = list_.range_begin(t), hi = list_.range_end(t);
    for (int s = 0; s < t; ++s) {  // fixed order
      const Halo& h = halo_[s];
      const std::size_t end = std::min(hi, list_.touch_end(s));
      if (end <= lo) continue;
      const std::size_t shift = lo - list_.range_end(s);  // a halo starts at its thread's range end <= lo
      const double *__restrict ax = h.fx.data() + shift, *__restrict ay = h.fy.data() + shift, *__restrict az = h.fz.data() + shift;
      const double *__restrict bx = h.tx.data() + shift, *__restrict by = h.ty.data() + shift, *__restrict bz = h.tz.data() + shift;
      double *__restrict ox = p_.fx.data() + lo, *__restrict oy = p_.fy.data() + lo, *__restrict oz = p_.fz.data() + lo;
      double *__restrict px = p_.tx.data() + lo, *__restrict py = p_.ty.data() + lo, *__restrict pz = p_.tz.data() + lo;
      const std::size_t n = end - lo;
#pragma omp simd
      for (std::size_t k = 0; k < n; ++k) {
        ox[k] += ax[k]; oy[k] += ay[k]; oz[k] += az[k];
        px[k] += bx[k]; py[k] += by[k]; pz[k] += bz[k];
      }
    }
    boundary_.template add_forces<Law>(lo, hi, p_, settings_.time_step, t, sink_, escaped_[t]);
    if (kick && !drift) exchange_held(t, false);  // a call's last step: hold its half-step velocities
    integrate(t, (kick ? 1 : 0) + (drift ? 1 : 0), drift);
  }

  [[noreturn]] void fail_first_nonfinite() {
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const bool bad_x = !std::isfinite(p_.x[i] + p_.y[i] + p_.z[i]);
      if (bad_x || !std::isfinite(p_.vx[i] + p_.vy[i] + p_.vz[i] + p_.wx[i] + p_.wy[i] + p_.wz[i]))
        throw NumericalFailure({step_, time_, p_.id[i], bad_x ? "position" : "velocity",
                                "non-finite value: the explicit integration became unstable",
                                "reduce run.time_step (use \"auto\") or check the contact stiffness"});
    }
    throw NumericalFailure({step_, time_, 0, "displacement", "non-finite displacement", "reduce run.time_step"});
  }

  [[noreturn]] void fail_escaped(std::size_t i) {
    throw NumericalFailure({step_, time_, p_.id[i], "position", boundary_.escape_cause(),
                            "reduce run.time_step, or check the wall stiffness and the ball speed"});
  }

  const EngineSettings settings_;
  const ContactParams ball_ball_;
  Particles& p_;
  Boundary& boundary_;
  Sink& sink_;
  NeighborList list_;
  std::vector<Halo> halo_;
  std::vector<std::vector<std::uint32_t>> candidates_;  // per thread: its candidates' list indices, in list order
  UniformBalls uniform_;
  bool refresh_candidates_ = true;
  // A call's last half-step velocities vx, vy, vz, wx, wy, wz, before its last half kick
  // (kick_drift); holding_ while they are the last step's.
  std::array<std::vector<double>, 6> held_;
  bool holding_ = false;
  double travel_ = 0.0;  // the fastest ball's drift summed since the candidates' refresh [m]
  long refreshes_ = 0;
  std::vector<ContactBatch> batches_;
  std::vector<long> clamps_;
  std::vector<double> max_overlap_;
  std::vector<Tally> tallies_;
  std::vector<std::size_t> escaped_;
  StageTimes times_;
  double time_;
  long step_ = 0;
  bool initialised_ = false;
};

}  // namespace millopt::dem
