// Throughput of the mill step: the paper's 60 L pot (D 344 mm, L 690 mm, 7870 balls of 15 mm,
// Table 1 materials) in steady rotation at 0.8 Nc: the performance issue's reference scene
// (fins, Hertz-Mindlin, e = 0.2, dt 10 us); voigt at its auto step with and without fins; and the
// plain tumbling scene through the specialised step (no fins, no rocking compiled in) against
// the general one (fin loop and swing kinematics compiled in, with zero fins and zero swing).
//
//   build/bench/mill_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//   (--benchmark_filter=reference for the reference scene alone: each instance settles its charge
//   first, which takes tens of seconds)
#include <benchmark/benchmark.h>

#include <algorithm>

#include "dem/contact_params.h"
#include "dem/engine.h"
#include "mill/filling.h"
#include "mill/impact_ledger.h"
#include "mill/pot_walls.h"

namespace {

using namespace millopt;

// Law: the contact law; the reference scene of the performance issue is Hertz-Mindlin with
// restitution 0.2 at dt = 10 us, the paper reading voigt with critical damping at 2.4 us ("auto").
template <bool CompiledFins, bool CompiledRocking, class Law = dem::LinearVoigt>
void mill_60L(benchmark::State& state) {
  const bool fins = state.range(0) != 0;
  const int threads = static_cast<int>(state.range(1));
  mill::PotGeometry pot{0.344, 0.690, fins ? mill::Fins{3, 0.020, 0.010} : mill::Fins{}};
  constexpr bool hertz = Law::kind == dem::ContactLaw::hertz_mindlin;
  const double d = 0.015, dt = hertz ? 1e-5 : 2.4e-6;
  dem::Particles p;
  for (const auto& x : mill::place_balls(pot, d, 7870, 1)) p.add_sphere(x, d / 2, 3452);
  const double zeta = hertz ? dem::damping_ratio_for_restitution(dem::ContactLaw::hertz_mindlin, 0.2) : 1.0;
  const dem::ContactParams c = dem::make_contact_params({3.5e8, 0.23}, {3.5e8, 0.23}, 0.8, zeta);
  const double spin = mill::rpm_to_rad_per_s(0.8 * mill::critical_speed_rpm(pot.diameter));
  mill::PotWalls<CompiledFins, CompiledRocking> walls(pot, mill::PotMotion(spin, {}, 0.05), c, p.size(), threads);
  mill::ImpactLedger ledger(threads, mill::ImpactSpeed::full);
  dem::EngineSettings s;
  s.time_step = dt;
  s.threads = threads;
  dem::Engine<Law, mill::PotWalls<CompiledFins, CompiledRocking>, mill::ImpactLedger> engine(s, c, p, walls, ledger);
  engine.run(static_cast<long>(0.6 / dt));  // settle 0.05 s, then 0.55 s turning: the charge cataracts
  const long steps = hertz ? 400 : 1000;
  const long builds0 = engine.neighbours().builds();
  const dem::StageTimes t0 = engine.stage_times();
  for (auto _ : state) engine.run(steps);
  const double n = static_cast<double>(p.size()), contacts = static_cast<double>(engine.touching_pairs());
  const dem::StageTimes t1 = engine.stage_times();
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n * static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["contacts_per_particle"] = 2.0 * contacts / n;
  state.counters["ns_per_contact"] = benchmark::Counter(
      1e-9 * contacts * static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["steps_per_rebuild"] = static_cast<double>(steps * static_cast<long>(state.iterations())) /
                                        std::max(1.0, static_cast<double>(engine.neighbours().builds() - builds0));
  const double total = t1.total() - t0.total();
  state.counters["share_neighbours"] = (t1.neighbours - t0.neighbours) / total;
  state.counters["share_pairs"] = (t1.pair_forces - t0.pair_forces) / total;
  state.counters["share_walls_finish"] = (t1.finish - t0.finish) / total;
}

}  // namespace

// Args: {fins present, threads}
BENCHMARK(mill_60L<true, false, dem::HertzMindlin>)->Name("60L_reference_hertz_e0.2_dt10us")->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(mill_60L<true, false>)->Name("60L_fins_tumbling")->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(mill_60L<false, false>)->Name("60L_plain_specialised_step")->Args({0, 1})->Args({0, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(mill_60L<true, true>)->Name("60L_plain_general_step")->Args({0, 1})->Args({0, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
