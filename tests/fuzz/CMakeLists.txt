# The loader fuzz target (clang only: cmake -DCMAKE_CXX_COMPILER=clang++ -DMILLOPT_FUZZ=ON).
# scripts/fuzz builds it and runs it for a fixed time on a seed corpus made from studies/.
add_executable(loader_fuzz loader_fuzz.cpp)
target_link_libraries(loader_fuzz PRIVATE millopt_io)
target_link_options(loader_fuzz PRIVATE -fsanitize=fuzzer)
