# Benchmarks: see bench_dem.cpp
