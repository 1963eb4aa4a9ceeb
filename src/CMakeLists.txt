set(_git_describe_cpp ${CMAKE_BINARY_DIR}/generated/git_describe.cpp)
add_custom_target(millopt_git_describe
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${_git_describe_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_git_describe.cmake
  BYPRODUCTS ${_git_describe_cpp}
  COMMENT "Recording git describe")
add_library(millopt_build_info STATIC ${_git_describe_cpp})
target_include_directories(millopt_build_info PUBLIC ${CMAKE_BINARY_DIR}/generated)
add_dependencies(millopt_build_info millopt_git_describe)

# One library per layer; the dependency arrows point one way: cli -> runner -> optimizer, io -> study
# -> grinding, mill -> dem.
add_library(millopt_dem
  dem/particles.cpp
  dem/contact_params.cpp
  dem/restitution.cpp
  dem/neighbor_list.cpp)
target_include_directories(millopt_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(millopt_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)

add_library(millopt_mill
  mill/filling.cpp
  mill/convergence.cpp
  mill/mill_run.cpp
  mill/pot_slice.cpp
  mill/stability.cpp)
target_link_libraries(millopt_mill PUBLIC millopt_dem)
# The DEM kernel's translation units (the engine is instantiated in mill_run.cpp) stay out of a
# unity build's batches, so that its code is compiled exactly as file by file: a larger unit
# changes gcc's inlining budgets, and the kernel's speed is measured, not assumed.
set_source_files_properties(dem/neighbor_list.cpp mill/mill_run.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# What a study is: the design space, objectives, fidelities, settings and the typed record of one
# evaluation. No JSON, no files.
add_library(millopt_study
  study/design_space.cpp
  study/study.cpp
  study/sweep.cpp
  study/record.cpp)
target_link_libraries(millopt_study PUBLIC millopt_mill millopt_grinding NLopt::nlopt)

# The only layer that knows JSON and files.
add_library(millopt_io
  io/json_node.cpp
  io/scene_json.cpp
  io/convergence_json.cpp
  io/summary_json.cpp
  io/atomic_file.cpp
  io/snapshot_writer.cpp
  io/calibration_json.cpp
  io/plot.cpp
  io/study_json.cpp
  io/ew_definition.cpp
  io/lab_json.cpp
  io/journal.cpp
  io/record_json.cpp
  io/scene_wire.cpp
  io/plausibility.cpp
  io/input_schema.cpp)
target_link_libraries(millopt_io PUBLIC millopt_build_info millopt_mill millopt_grinding millopt_study nlohmann_json::nlohmann_json)

# Reports of finished or partial runs: Markdown and self-contained HTML, figures by gnuplot.
add_library(millopt_report
  report/report_document.cpp
  report/charts.cpp
  report/decision.cpp
  report/decision_summary.cpp
  report/paper_findings.cpp
  report/resolved_study.cpp
  report/run_report.cpp
  report/sensitivity.cpp
  report/surrogate_maps.cpp)
target_link_libraries(millopt_report PUBLIC millopt_io millopt_optimizer)

add_executable(millopt
  cli/main.cpp
  cli/simulate_command.cpp
  cli/calibrate_command.cpp
  cli/study_commands.cpp
  cli/report_command.cpp
  cli/dem_cache.cpp
  cli/convergence_command.cpp
  cli/plan_calibration_command.cpp
  cli/schema_command.cpp)
target_link_libraries(millopt PRIVATE millopt_report millopt_runner CLI11::CLI11)

# Grinding kinetics: needs only E_W values, no DEM.
add_library(millopt_grinding
  grinding/kinetics.cpp
  grinding/kp_relation.cpp
  grinding/errors_in_variables.cpp
  grinding/calibration_plan.cpp)
target_include_directories(millopt_grinding PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(millopt_grinding PUBLIC Eigen3::Eigen)
# gcc 12 with -march=native flags Eigen's AVX-512 intrinsics (a false positive inside
# avx512fintrin.h, GCC bug 105593); keep the warning everywhere else.
target_compile_options(millopt_grinding PRIVATE -Wno-maybe-uninitialized)
