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
if(MILLOPT_BUILD_TESTS)
  millopt_require(GTest libgtest-dev CONFIG)
endif()
if(MILLOPT_BUILD_BENCH)
  millopt_require(benchmark libbenchmark-dev CONFIG)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(MILLOPT_NATIVE)
  add_compile_options(-march=native)
endif()
if(MILLOPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Version and build facts recorded in every result file.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE MILLOPT_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MILLOPT_GIT_DESCRIBE)
  set(MILLOPT_GIT_DESCRIBE "unknown")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _build_type_upper)
set(MILLOPT_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_build_type_upper}}")
configure_file(src/build_info.h.in ${CMAKE_BINARY_DIR}/generated/build_info.h @ONLY)

add_subdirectory(src)
add_subdirectory(optimizer)
if(MILLOPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MILLOPT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
