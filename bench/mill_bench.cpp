// Throughput of the mill step on the performance issue's scenes, all with its reference physics
// (Table 1 materials, Hertz-Mindlin with tangential history, e = 0.2, mu = 0.8, dt = 10 us, 15 mm
// balls, 0.8 Nc):
//   60L_fins         the paper's 60 L pot (Table 2: D 344 mm, L 690 mm, 3 fins 20 x 10 mm, 7870 balls)
//   60L_fins_single  the same with the law in single precision (run.law_precision "single")
//   60L_no_fins      the same pot without fins, through the specialised step (no fin code)
//   60L_no_fins_general  the same through the general step (fin and swing code compiled in, unused)
//   300L_rocking     the 300 L pot (D 590 mm, L 1185 mm, 3 fins 40 x 10 mm, 39120 balls), rocking
//                    30 deg at 12 swings per minute
//   scaling/N        the 60 L pot scaled so that it holds N balls (same fill, fins, 0.8 Nc)
// Each scene is charged and turned once per process (outside the timed loop, ~10-300 s; with
// MILLOPT_BENCH_CACHE=DIR once per DIR), then every run builds a fresh engine on it and warms it
// up before timing.
//
//   build/bench/mill_bench --benchmark_filter='60L|300L' --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//   build/bench/mill_bench --benchmark_filter=scaling --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// Counters: see step_bench.h; bytes_per_ball and peak_bytes_per_ball count the particles, the
// walls' history and the engine with its neighbour list.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/contact_params.h"
#include "dem/engine.h"
#include "mill/filling.h"
#include "mill/impact_ledger.h"
#include "mill/pot_walls.h"
#include "step_bench.h"

namespace {

using namespace millopt;
using bench::heap_in_use;
using bench::reference_contact;
using bench::time_steps;

constexpr double ball_diameter = 0.015, density = 3452, time_step = 1e-5;
constexpr int max_threads = 2;
using Law = dem::HertzMindlin;

struct SceneSpec {
  mill::PotGeometry pot;
  int balls;
  mill::Rocking rocking;
  double turn_time;  // [s] of turning before timing (the pot starts at 0.05 s)
};

SceneSpec paper_60L(bool fins) {
  return {{0.344, 0.690, fins ? mill::Fins{3, 0.020, 0.010} : mill::Fins{}}, 7870, {}, 0.95};
}
SceneSpec paper_300L_rocking() {
  return {{0.590, 1.185, mill::Fins{3, 0.040, 0.010}}, 39120, {30.0 * M_PI / 180.0, 0.2}, 0.35};
}
// The 60 L pot scaled by (N / 7870)^(1/3): the same fill and shape for N balls. Turned for 0.25 s
// only (the 150k pot would take minutes more to reach steady rotation); the charge is moving and
// lifted by then, with contact counts close to the steady ones.
SceneSpec scaled_60L(int balls) {
  const double s = std::cbrt(balls / 7870.0);
  return {{0.344 * s, 0.690 * s, mill::Fins{3, 0.020, 0.010}}, balls, {}, 0.25};
}

// The pot screen's reach in ball radii: MILLOPT_SCREEN (README), else the mill's own.
double screen_reach_from_env() {
  const char* text = std::getenv("MILLOPT_SCREEN");
  if (!text) return mill::screen_reach_radii;
  char* end = nullptr;
  const double k = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(k >= 0.0) || !std::isfinite(k))
    throw std::invalid_argument(std::string("MILLOPT_SCREEN=") + text + ": expected a number of ball radii >= 0");
  return k;
}

template <bool Fins, bool Rocking>
struct Scene {
  using Walls = mill::PotWalls<Fins, Rocking>;
  template <class StepLaw = Law>
  using StepWith = dem::Engine<StepLaw, Walls, mill::ImpactLedger>;
  using Step = StepWith<>;
  dem::Particles particles;
  std::unique_ptr<Walls> walls;
  // "full_once"'s hold, kept across rebuilds: 16 steps, more than a mill run derives at this 10 us
  // step (one contact duration, about 3 steps), so that the carry-over is priced on the dear side.
  static constexpr long hold_steps = 16;
  mill::ImpactLedger ledger{max_threads, mill::ImpactSpeed::full, {hold_steps, mill::standard_gravity * hold_steps * time_step}};
  std::size_t bytes = 0;  // particles, walls and ledger
  double time = 0.0;      // [s] where the last engine left the clock
  std::uint64_t balls_expected_ = 0;  // the scene's ball count, which a cached charge must match

  explicit Scene(const SceneSpec& spec, const std::string& key) {
    const std::size_t before = heap_in_use();
    balls_expected_ = static_cast<std::uint64_t>(spec.balls);
    const double spin = mill::rpm_to_rad_per_s(0.8 * mill::critical_speed_rpm(spec.pot.diameter));
    walls = std::make_unique<Walls>(spec.pot, mill::PotMotion(spin, spec.rocking, 0.05), reference_contact(),
                                    spec.balls, max_threads, screen_reach_from_env() * 0.5 * ball_diameter);
    if (!load_charge(key)) {
      for (const auto& x : mill::place_balls(spec.pot, ball_diameter, spec.balls, 1))
        particles.add_sphere(x, ball_diameter / 2, density);
      Step turn(settings(max_threads), reference_contact(), particles, *walls, ledger);
      turn.run(static_cast<long>((0.05 + spec.turn_time) / time_step));
      time = turn.time();
      save_charge(key);
    }
    bytes = heap_in_use() - before;
  }

  // With MILLOPT_BENCH_CACHE=DIR the turned charge is kept in DIR/KEY.charge (positions,
  // velocities, the clock), so that alternating runs of two builds skip the set-up and start from
  // the same state. The walls' springs are not kept: the warm-up before timing rebuilds them.
  static std::string cache_path(const std::string& key) {
    const char* dir = std::getenv("MILLOPT_BENCH_CACHE");
    return dir ? std::string(dir) + "/" + key + ".charge" : std::string();
  }
  std::vector<std::vector<double>*> state_arrays() {
    auto& p = particles;
    return {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz};
  }
  bool load_charge(const std::string& key) {
    const std::string path = cache_path(key);
    std::ifstream in(path, std::ios::binary);
    if (path.empty() || !in) return false;
    std::uint64_t n = 0;
    in.read(reinterpret_cast<char*>(&n), sizeof n);
    in.read(reinterpret_cast<char*>(&time), sizeof time);
    if (n != balls_expected_)  // a charge of another scene: the walls' history is sized for this one
      throw std::runtime_error("bench cache " + path + " holds " + std::to_string(n) + " balls, expected " +
                               std::to_string(balls_expected_) + ": delete it");
    for (std::uint64_t k = 0; k < n; ++k) particles.add_sphere(dem::Vec3::Zero(), ball_diameter / 2, density);
    for (auto* a : state_arrays()) in.read(reinterpret_cast<char*>(a->data()), static_cast<std::streamsize>(n * sizeof(double)));
    if (!in) throw std::runtime_error("unreadable bench cache " + path);
    return true;
  }
  void save_charge(const std::string& key) {
    const std::string path = cache_path(key);
    if (path.empty()) return;
    std::ofstream out(path, std::ios::binary);
    const std::uint64_t n = particles.size();
    out.write(reinterpret_cast<const char*>(&n), sizeof n);
    out.write(reinterpret_cast<const char*>(&time), sizeof time);
    for (auto* a : state_arrays()) out.write(reinterpret_cast<const char*>(a->data()), static_cast<std::streamsize>(n * sizeof(double)));
    if (!out) throw std::runtime_error("cannot write bench cache " + path);
  }
  dem::EngineSettings settings(int threads) const {
    dem::EngineSettings s;
    s.start_time = time;  // the pot's pose follows the clock
    s.time_step = time_step;
    s.threads = threads;
    s.parting_memory = hold_steps;
    return s;
  }
};

template <bool Fins, bool Rocking>
Scene<Fins, Rocking>& scene(const std::string& key, const SceneSpec& spec) {
  static std::map<std::string, std::unique_ptr<Scene<Fins, Rocking>>> cache;
  auto& s = cache[key];
  if (!s) s = std::make_unique<Scene<Fins, Rocking>>(spec, key);
  return *s;
}

template <class StepLaw = Law, bool Fins, bool Rocking>
void run_scene(benchmark::State& state, Scene<Fins, Rocking>& sc) {
  const int threads = static_cast<int>(state.range(0));
  const std::size_t before = heap_in_use();
  bench::reset_heap_peak();
  {
    typename Scene<Fins, Rocking>::template StepWith<StepLaw> engine(sc.settings(threads), reference_contact(),
                                                                     sc.particles, *sc.walls, sc.ledger);
    engine.run(200);  // rebuild the list and the contacts' springs
    const long steps = std::max(50L, static_cast<long>(3e6 / static_cast<double>(sc.particles.size())));
    time_steps(state, engine, steps, sc.particles.size(), sc.bytes, before);
    sc.time = engine.time();
  }
  // What the scene kept of this run (the walls' per-thread buffers, sized at their first use),
  // so that the next benchmark on it counts them too.
  if (const std::size_t after = heap_in_use(); after > before) sc.bytes += after - before;
}

void bench_60L_fins(benchmark::State& st) { run_scene(st, scene<true, false>("60L_fins", paper_60L(true))); }
void bench_60L_fins_single(benchmark::State& st) {
  run_scene<dem::SinglePrecision<Law>>(st, scene<true, false>("60L_fins", paper_60L(true)));
}
void bench_60L_no_fins(benchmark::State& st) { run_scene(st, scene<false, false>("60L_no_fins", paper_60L(false))); }
void bench_60L_no_fins_general(benchmark::State& st) { run_scene(st, scene<true, true>("60L_no_fins_general", paper_60L(false))); }
void bench_300L_rocking(benchmark::State& st) { run_scene(st, scene<true, true>("300L", paper_300L_rocking())); }
void bench_scaling(benchmark::State& st) {
  const int balls = static_cast<int>(st.range(1));
  run_scene(st, scene<true, false>("scaled" + std::to_string(balls), scaled_60L(balls)));
}

}  // namespace

// Arg: threads.
BENCHMARK(bench_60L_fins)->Name("60L_fins")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bench_60L_fins_single)->Name("60L_fins_single")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bench_60L_no_fins)->Name("60L_no_fins")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bench_60L_no_fins_general)->Name("60L_no_fins_general")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bench_300L_rocking)->Name("300L_rocking")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
// Args: {threads, balls}.
BENCHMARK(bench_scaling)->Name("scaling")->ArgsProduct({{1, 2}, {1000, 8000, 40000, 150000}})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
