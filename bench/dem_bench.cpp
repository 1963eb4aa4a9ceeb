// Throughput of the DEM step on a dense settled bed of 15 mm balls (paper Table 1 materials) in
// a box: particle-steps per second, contacts per particle and nanoseconds per contact, at 1 and
// 2 threads. The bed is settled once per configuration, outside the timed loop.
//
//   build/bench/dem_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "dem/contact_params.h"
#include "dem/engine.h"
#include "dem/plane_walls.h"

namespace {

using namespace millopt::dem;

constexpr double radius = 0.0075, density = 3452.0;

Particles lattice_bed(int per_side, double box) {
  Particles p;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> jitter(-0.05 * radius, 0.05 * radius);
  const double spacing = 2.1 * radius;
  for (int ix = 0; ix < per_side; ++ix)
    for (int iy = 0; iy < 2 * per_side; ++iy)
      for (int iz = 0; iz < per_side; ++iz)
        p.add_sphere(Vec3(1.2 * radius + ix * spacing + jitter(rng), 1.2 * radius + iy * spacing + jitter(rng),
                          1.2 * radius + iz * spacing + jitter(rng)),
                     radius, density);
  (void)box;
  return p;
}

template <class Law>
void dense_bed(benchmark::State& state) {
  const int per_side = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const double box = per_side * 2.1 * radius + 2.4 * radius;
  Particles p = lattice_bed(per_side, box);
  const ContactParams c = make_contact_params({3.5e8, 0.23}, {3.5e8, 0.23}, 0.8, 1.0);
  std::vector<PlaneWall> walls = {{Vec3(1, 0, 0), 0.0}, {Vec3(-1, 0, 0), -box}, {Vec3(0, 1, 0), 0.0},
                                  {Vec3(0, 0, 1), 0.0}, {Vec3(0, 0, -1), -box}};
  PlaneWalls boundary(walls, c, p.size());
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = 4e-6;  // stable for the linear law at Table 1 stiffness in a dense bed
  s.threads = threads;
  Engine<Law, PlaneWalls, NullImpactSink> engine(s, c, p, boundary, sink);
  engine.run(60000);  // fall and settle: 0.24 s
  const long steps = 2000;
  const long builds0 = engine.neighbours().builds();
  for (auto _ : state) engine.run(steps);
  const double contacts = static_cast<double>(engine.touching_pairs());
  const double n = static_cast<double>(p.size());
  state.counters["balls"] = n;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n * static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["contacts_per_particle"] = 2.0 * contacts / n;
  state.counters["ns_per_contact"] = benchmark::Counter(
      1e-9 * contacts * static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["steps_per_rebuild"] =
      static_cast<double>(steps * static_cast<long>(state.iterations())) /
      std::max(1.0, static_cast<double>(engine.neighbours().builds() - builds0));
}

}  // namespace

// 12 x 24 x 12 = 3456 balls, 1 and 2 threads.
BENCHMARK(dense_bed<LinearVoigt>)->Args({12, 1})->Args({12, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(dense_bed<HertzMindlin>)->Args({12, 1})->Args({12, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
