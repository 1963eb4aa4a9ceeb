cmake_minimum_required(VERSION 3.25)
project(millopt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(MILLOPT_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
option(MILLOPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MILLOPT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MILLOPT_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(MILLOPT_FUZZ "Build the libFuzzer loader target (clang; see scripts/fuzz)" OFF)
# Unity build: each target's sources compiled in batches, so that a batch instantiates the engine's
# and the libraries' templates once instead of once a file: a fresh Release build took 478 s of CPU
# against 965 s file by file (2026-12-18). A rebuild after an edit recompiles the edited file's whole
# batch, so it is off by default for development; scripts/setup and the sanitizer preset turn it on.
option(MILLOPT_UNITY_BUILD "Compile each target's sources in batches (faster fresh builds, slower rebuilds)" OFF)
set(CMAKE_UNITY_BUILD ${MILLOPT_UNITY_BUILD})

# A missing dependency is a configure error naming the Debian package that provides it.
macro(millopt_require package debian_package)
  find_package(${package} ${ARGN} QUIET)
  if(NOT ${package}_FOUND)
    message(FATAL_ERROR "millopt needs ${package}: install it with `apt-get install ${debian_package}` "
                        "(or run scripts/setup, which installs everything).")
  endif()
endmacro()

millopt_require(Eigen3 libeigen3-dev 3.3 CONFIG)
millopt_require(nlohmann_json nlohmann-json3-dev 3.10 CONFIG)
millopt_require(NLopt libnlopt-cxx-dev CONFIG)
millopt_require(OpenMP "g++ (libgomp)")
millopt_require(CLI11 libcli11-dev CONFIG)
find_package(Threads REQUIRED)
# MPI for evaluations across a cluster: on when Open MPI is there (libopenmpi-dev), off otherwise;
# the binary runs without mpirun either way.
find_package(MPI COMPONENTS CXX QUIET)
option(MILLOPT_MPI "Evaluate on MPI ranks under mpirun (needs libopenmpi-dev)" ${MPI_CXX_FOUND})
if(MILLOPT_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "MILLOPT_MPI needs MPI: install it with `apt-get install libopenmpi-dev openmpi-bin`")
endif()
if(MILLOPT_BUILD_TESTS)
  millopt_require(GTest libgtest-dev CONFIG)
endif()
if(MILLOPT_BUILD_BENCH)
  millopt_require(benchmark libbenchmark-dev CONFIG)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# sqrt need not set errno (nothing reads it): without this gcc cannot vectorise the contact loops.
add_compile_options(-fno-math-errno)
if(MILLOPT_NATIVE)
  add_compile_options(-march=native)
endif()
if(MILLOPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MILLOPT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MILLOPT_FUZZ needs clang (apt install clang): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Version and build facts recorded in every result file; the commit is taken at every build.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _build_type_upper)
set(MILLOPT_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_build_type_upper}}")
configure_file(src/build_info.h.in ${CMAKE_BINARY_DIR}/generated/build_info.h @ONLY)

add_subdirectory(src)
add_subdirectory(optimizer)
add_subdirectory(runner)
if(MILLOPT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(MILLOPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MILLOPT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
