// Throughput of the mill step: the paper's 60 L pot (D 344 mm, L 690 mm, 7870 balls of 15 mm,
// Table 1 materials, voigt, dt 5 us) in steady rotation at 0.8 Nc, with and without fins, and the
// plain tumbling scene through the specialised step (no fins, no rocking compiled in) against
// the general one (fin loop and swing kinematics compiled in, with zero fins and zero swing).
//
//   build/bench/mill_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "dem/engine.h"
#include "mill/filling.h"
#include "mill/impact_ledger.h"
#include "mill/pot_walls.h"

namespace {

using namespace millopt;

template <bool CompiledFins, bool CompiledRocking>
void mill_60L(benchmark::State& state) {
  const bool fins = state.range(0) != 0;
  const int threads = static_cast<int>(state.range(1));
  mill::PotGeometry pot{0.344, 0.690, fins ? mill::Fins{3, 0.020, 0.010} : mill::Fins{}};
  const double d = 0.015, dt = 5e-6;
  dem::Particles p;
  for (const auto& x : mill::place_balls(pot, d, 7870, 1)) p.add_sphere(x, d / 2, 3452);
  const dem::ContactParams c = dem::make_contact_params({3.5e8, 0.23}, {3.5e8, 0.23}, 0.8, 1.0);
  const double spin = mill::rpm_to_rad_per_s(0.8 * mill::critical_speed_rpm(pot.diameter));
  mill::PotWalls<CompiledFins, CompiledRocking> walls(pot, mill::PotMotion(spin, {}, 0.05), c, p.size(), threads);
  mill::ImpactLedger ledger(threads, mill::ImpactSpeed::full);
  dem::EngineSettings s;
  s.time_step = dt;
  s.threads = threads;
  dem::Engine<dem::LinearVoigt, mill::PotWalls<CompiledFins, CompiledRocking>, mill::ImpactLedger> engine(s, c, p, walls,
                                                                                                        ledger);
  engine.run(static_cast<long>(0.15 / dt));  // settle 0.05 s, then 0.1 s turning: the charge is in motion
  const long steps = 1000;
  for (auto _ : state) engine.run(steps);
  const double n = static_cast<double>(p.size());
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n * static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["contacts_per_particle"] = 2.0 * static_cast<double>(engine.touching_pairs()) / n;
}

}  // namespace

// Args: {fins present, threads}
BENCHMARK(mill_60L<true, false>)->Name("60L_fins_tumbling")->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(mill_60L<false, false>)->Name("60L_plain_specialised_step")->Args({0, 1})->Args({0, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(mill_60L<true, true>)->Name("60L_plain_general_step")->Args({0, 1})->Args({0, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
