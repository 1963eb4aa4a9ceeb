// How fast each vCPU of this machine runs right now, alone and beside the other: the load
// latency of a pointer chase and the FMA throughput. The 2-thread benchmarks wait at every step
// on the slower thread, so their slow minutes show up here as one vCPU's slower loads (README,
// Performance, "What the two threads wait on").
//
//   OMP_PROC_BIND=true build/bench/host_probe [MB]    (default 2 MB a thread)
//
// Two lines: the chase's ns a load for thread 0 alone, then for threads 0 and 1 side by side, each
// through its own cycle; then GFLOP/s the same way.
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <random>
#include <vector>

namespace {

// ns a load of a chase through one random cycle over `bytes`.
double chase_ns(std::size_t bytes, unsigned seed) {
  const std::size_t n = std::max<std::size_t>(bytes / sizeof(std::size_t), 2);
  std::vector<std::size_t> order(n), next(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), std::mt19937_64(seed));
  for (std::size_t k = 0; k < n; ++k) next[order[k]] = order[(k + 1) % n];
  std::size_t at = 0;
  for (std::size_t k = 0; k < n; ++k) at = next[at];  // into the caches
  const long loads = 20'000'000;
  const double t0 = omp_get_wtime();
  for (long k = 0; k < loads; ++k) at = next[at];
  const double seconds = omp_get_wtime() - t0;
  volatile std::size_t keep = at;  // the chase must not be optimised away
  (void)keep;
  return seconds / loads * 1e9;
}

// GFLOP/s of twelve independent chains of 8-wide fused multiply-adds (the widest the compiler
// emits for -march; AVX-512 on the project VM).
double fma_gflops() {
  typedef double Wide __attribute__((vector_size(64)));
  volatile double start = 1.0, factor = 0.9999999, term = 1e-7;  // unknown to the compiler: no folding
  const Wide m = Wide{} + factor, c = Wide{} + term;
  // Twelve named chains, not an array: gcc keeps an array's elements in memory across the loop.
  Wide a0 = Wide{} + start, a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0, a8 = a0, a9 = a0,
       a10 = a0, a11 = a0;
  const long rounds = 20'000'000;
  const double t0 = omp_get_wtime();
  for (long k = 0; k < rounds; ++k) {
    a0 = a0 * m + c; a1 = a1 * m + c; a2 = a2 * m + c; a3 = a3 * m + c; a4 = a4 * m + c; a5 = a5 * m + c;
    a6 = a6 * m + c; a7 = a7 * m + c; a8 = a8 * m + c; a9 = a9 * m + c; a10 = a10 * m + c; a11 = a11 * m + c;
  }
  const double seconds = omp_get_wtime() - t0;
  const Wide all = ((a0 + a1) + (a2 + a3)) + ((a4 + a5) + (a6 + a7)) + ((a8 + a9) + (a10 + a11));
  double sum = 0.0;
  for (int lane = 0; lane < 8; ++lane) sum += all[lane];
  volatile double keep = sum;
  (void)keep;
  return 12.0 * 8.0 * 2.0 * static_cast<double>(rounds) / seconds * 1e-9;
}

template <class Probe>
void alone_and_side_by_side(const char* what, const char* unit, Probe probe) {
  double alone = 0.0, beside[2] = {0.0, 0.0};
#pragma omp parallel num_threads(1)
  alone = probe(0);
#pragma omp parallel num_threads(2)
  beside[omp_get_thread_num()] = probe(omp_get_thread_num());
  std::printf("%s: alone %.1f %s, side by side %.1f / %.1f %s\n", what, alone, unit, beside[0], beside[1], unit);
}

}  // namespace

int main(int argc, char** argv) {
  double mb = 2.0;
  if (argc > 1) {
    char* end = nullptr;
    mb = std::strtod(argv[1], &end);
    if (end == argv[1] || *end != '\0' || !(mb > 0.0) || mb > 4096.0) {
      std::fprintf(stderr, "host_probe: the chase's size must be a number of MB in (0, 4096], got '%s'\n", argv[1]);
      return 2;
    }
  }
  if (omp_get_num_procs() < 2) {
    std::fprintf(stderr, "host_probe: compares two vCPUs side by side; this machine gives the process %d\n",
                 omp_get_num_procs());
    return 2;
  }
  const std::size_t bytes = static_cast<std::size_t>(mb * 1048576.0);
  char chase[64];
  std::snprintf(chase, sizeof chase, "chase %g MB", mb);
  alone_and_side_by_side(chase, "ns", [bytes](int t) { return chase_ns(bytes, 1 + t); });
  alone_and_side_by_side("fma", "GFLOP/s", [](int) { return fma_gflops(); });
  return 0;
}
