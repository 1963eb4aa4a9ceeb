#pragma once
// What the step benchmarks share: the performance issue's reference physics, and what every
// benchmark reports, measured the same way: the timed loop over `steps` steps per iteration, then
// particle-steps per second, ns per particle-step, contacts per ball (both ends counted), the
// neighbour list's pairs and its candidate pairs per ball (each pair once), ns per ball-ball
// contact-step, steps per neighbour rebuild and per candidates' refresh, the wall-time share of
// each stage of the step, and the heap per ball, held and at its peak.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "dem/contact_params.h"
#include "dem/engine.h"
#include "heap_counter.h"

namespace millopt::bench {

// Table 1 materials for balls and wall, Hertz-Mindlin damped for e = 0.2, mu = 0.8.
// Computed once: the restitution inversion is most of a cached scene's untimed cost per run.
inline const dem::ContactParams& reference_contact() {
  static const dem::ContactParams params = [] {
    const double zeta = dem::damping_ratio_for_restitution(dem::ContactLaw::hertz_mindlin, 0.2);
    return dem::make_contact_params({3.5e8, 0.23}, {3.5e8, 0.23}, 0.8, zeta);
  }();
  return params;
}

// `scene_bytes`: the heap the scene holds [bytes], apart from what was allocated since
// `heap_before`, the heap in use when the engine was about to be built (and reset_heap_peak()
// was called). Reports what scene and engine hold after the timed steps and the most they held
// at any moment since the engine was built (a rebuild holds the old list beside the new one).
template <class Step>
void time_steps(benchmark::State& state, Step& engine, long steps, std::size_t balls, std::size_t scene_bytes,
                std::size_t heap_before) {
  using benchmark::Counter;
  const long builds0 = engine.neighbours().builds(), refreshes0 = engine.candidate_refreshes();
  const dem::StageTimes t0 = engine.stage_times();
  for (auto _ : state) engine.run(steps);
  const dem::StageTimes t1 = engine.stage_times();
  const double n = static_cast<double>(balls), contacts = static_cast<double>(engine.touching_pairs());
  const double per_iteration = n * static_cast<double>(steps);
  state.counters["balls"] = n;
  state.counters["particle_steps_per_s"] = Counter(per_iteration, Counter::kIsIterationInvariantRate);
  state.counters["ns_per_particle_step"] =
      Counter(1e-9 * per_iteration, Counter::kIsIterationInvariantRate | Counter::kInvert);
  state.counters["contacts_per_particle"] = 2.0 * contacts / n;
  state.counters["list_pairs_per_particle"] = static_cast<double>(engine.neighbours().pair_count()) / n;
  state.counters["ns_per_contact"] =
      Counter(1e-9 * contacts * static_cast<double>(steps), Counter::kIsIterationInvariantRate | Counter::kInvert);
  // The largest j - i of the list: how far ahead in memory a ball's partners lie.
  const dem::NeighborList& list = engine.neighbours();
  std::uint32_t reach = 0;
  for (std::size_t k = 0; k < list.pair_count(); ++k) reach = std::max(reach, list.partner[k] - list.owner[k]);
  state.counters["partner_reach"] = static_cast<double>(reach);
  state.counters["candidates_per_particle"] = static_cast<double>(engine.candidate_pairs()) / n;
  const double stepped = static_cast<double>(steps * static_cast<long>(state.iterations()));
  state.counters["steps_per_refresh"] =
      stepped / std::max(1.0, static_cast<double>(engine.candidate_refreshes() - refreshes0));
  state.counters["steps_per_rebuild"] =
      stepped / std::max(1.0, static_cast<double>(engine.neighbours().builds() - builds0));
  const double total = t1.total() - t0.total();
  state.counters["share_integrate"] = (t1.integrate - t0.integrate) / total;
  state.counters["share_neighbours"] = (t1.neighbours - t0.neighbours) / total;
  state.counters["share_pairs"] = (t1.pair_forces - t0.pair_forces) / total;
  state.counters["share_walls_finish"] = (t1.finish - t0.finish) / total;
  state.counters["bytes_per_ball"] = static_cast<double>(scene_bytes + heap_in_use() - heap_before) / n;
  state.counters["peak_bytes_per_ball"] = static_cast<double>(scene_bytes + heap_peak() - heap_before) / n;
}

}  // namespace millopt::bench
