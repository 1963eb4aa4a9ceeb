// Throughput of the DEM step on a dense settled bed of 15 mm balls (paper Table 1 materials) in
// a box, at 1 and 2 threads (counters: step_bench.h). The bed is settled once per law and size
// (shared by the thread counts), outside the timed loop.
//
//   build/bench/dem_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>

#include "dem/contact_params.h"
#include "dem/engine.h"
#include "dem/plane_walls.h"
#include "step_bench.h"

namespace {

using namespace millopt::dem;
using millopt::bench::heap_in_use;
using millopt::bench::time_steps;

constexpr double radius = 0.0075, density = 3452.0;
constexpr double time_step = 4e-6;  // stable for both laws at Table 1 stiffness in a dense bed [s]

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

ContactParams bed_contact() { return make_contact_params({3.5e8, 0.23}, {3.5e8, 0.23}, 0.8, 1.0); }

// One settled bed per law and size, shared by the thread counts (settling takes seconds).
struct Bed {
  Particles particles;
  std::unique_ptr<PlaneWalls> walls;
  std::size_t bytes = 0;  // particles and walls [bytes]
  double time = 0.0;      // [s] where the last engine left the clock
};

template <class Law>
Bed& settled_bed(int per_side) {
  static std::map<int, std::unique_ptr<Bed>> cache;
  auto& bed = cache[per_side];
  if (bed) return *bed;
  bed = std::make_unique<Bed>();
  const std::size_t before = heap_in_use();
  const double box = per_side * 2.1 * radius + 2.4 * radius;
  bed->particles = lattice_bed(per_side, box);
  std::vector<PlaneWall> walls = {{Vec3(1, 0, 0), 0.0}, {Vec3(-1, 0, 0), -box}, {Vec3(0, 1, 0), 0.0},
                                  {Vec3(0, 0, 1), 0.0}, {Vec3(0, 0, -1), -box}};
  bed->walls = std::make_unique<PlaneWalls>(walls, bed_contact(), bed->particles.size());
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = time_step;
  s.threads = 2;
  {
    Engine<Law, PlaneWalls, NullImpactSink> settle(s, bed_contact(), bed->particles, *bed->walls, sink);
    settle.run(60000);  // fall and settle: 0.24 s
    bed->time = settle.time();
  }
  bed->bytes = heap_in_use() - before;
  return *bed;
}

template <class Law>
void dense_bed(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  Bed& bed = settled_bed<Law>(static_cast<int>(state.range(0)));
  const std::size_t before = heap_in_use();
  millopt::bench::reset_heap_peak();
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = time_step;
  s.threads = threads;
  s.start_time = bed.time;
  Engine<Law, PlaneWalls, NullImpactSink> engine(s, bed_contact(), bed.particles, *bed.walls, sink);
  engine.run(200);  // rebuild the list and the contacts' springs
  time_steps(state, engine, 2000, bed.particles.size(), bed.bytes, before);
  bed.time = engine.time();
}

// Ball-count scaling on a workload whose density does not depend on the count: a simple cubic
// lattice of count[0] x count[1] x count[2] balls at a spacing 0.01 % below the diameter (six
// touching neighbours each) in a box that fits it, without gravity, with random velocities of a
// few cm/s, under the reference physics (Hertz-Mindlin, e = 0.2, dt = 10 us). A mill cannot serve
// here: a larger pot holds a deeper bed, with more contacts per ball.
void touching_lattice(benchmark::State& state, const int (&count)[3], int threads) {
  const std::size_t before = heap_in_use();
  millopt::bench::reset_heap_peak();
  Particles p;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> speed(-0.05, 0.05);
  const double spacing = 2.0 * radius * (1.0 - 1e-4);
  for (int ix = 0; ix < count[0]; ++ix)
    for (int iy = 0; iy < count[1]; ++iy)
      for (int iz = 0; iz < count[2]; ++iz) {
        const std::size_t i = p.add_sphere(Vec3(radius + ix * spacing, radius + iy * spacing, radius + iz * spacing), radius, density);
        p.set_velocity(i, Vec3(speed(rng), speed(rng), speed(rng)));
      }
  std::vector<PlaneWall> walls;
  for (int k = 0; k < 3; ++k) {
    walls.push_back({Vec3::Unit(k), 0.0});
    walls.push_back({-Vec3::Unit(k), -((count[k] - 1) * spacing + 2.0 * radius)});
  }
  const ContactParams c = millopt::bench::reference_contact();
  PlaneWalls boundary(walls, c, p.size());
  NullImpactSink sink;
  EngineSettings s;
  s.time_step = 1e-5;
  s.threads = threads;
  s.gravity = Vec3::Zero();
  Engine<HertzMindlin, PlaneWalls, NullImpactSink> engine(s, c, p, boundary, sink);
  engine.run(300);
  const long steps = std::max(20L, static_cast<long>(2e6 / static_cast<double>(p.size())));
  time_steps(state, engine, steps, p.size(), 0, before);
}

// A cube of per_side^3 balls: the cross-section, and with it the partner window (the list is in
// cell order along z, y, x), grows with the count.
void box_scaling(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  touching_lattice(state, {n, n, n}, static_cast<int>(state.range(1)));
}

// A column of 20 x 20 x length balls, long along the list's slowest axis: the same partner
// window (about 800 balls) at every count, so that the count alone changes.
void box_column(benchmark::State& state) {
  touching_lattice(state, {20, 20, static_cast<int>(state.range(0))}, static_cast<int>(state.range(1)));
}

}  // namespace

// 12 x 24 x 12 = 3456 balls, 1 and 2 threads.
BENCHMARK(dense_bed<LinearVoigt>)->Args({12, 1})->Args({12, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(dense_bed<HertzMindlin>)->Args({12, 1})->Args({12, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

// Args: {balls per side, threads}: 1000, 8000, 39304, 148877 balls.
BENCHMARK(box_scaling)->ArgsProduct({{10, 20, 34, 53}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
// Args: {length, threads}: 8000, 39200, 148800 balls.
BENCHMARK(box_column)->ArgsProduct({{20, 98, 372}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
