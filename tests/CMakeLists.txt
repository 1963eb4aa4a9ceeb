include(GoogleTest)

# millopt_add_test(name LABELS label... SOURCES file... LIBS lib...)
function(millopt_add_test name)
  cmake_parse_arguments(T "" "" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  # Suites named *Slow get the label `slow`, which scripts/test leaves out by default.
  gtest_discover_tests(${name} TEST_FILTER "-*Slow.*" PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(${name} TEST_FILTER "*Slow.*" TEST_SUFFIX ".slow" PROPERTIES LABELS "slow" DISCOVERY_TIMEOUT 60)
endfunction()

millopt_add_test(dem_physics_test LABELS physics
  SOURCES dem/restitution_test.cpp dem/hertz_test.cpp dem/incline_test.cpp dem/conservation_test.cpp
          dem/dissipation_test.cpp dem/single_precision_test.cpp
  LIBS millopt_dem)
millopt_add_test(dem_engine_test LABELS engine
  SOURCES dem/contact_params_test.cpp dem/neighbor_list_test.cpp dem/candidate_pairs_test.cpp dem/determinism_test.cpp dem/input_checks_test.cpp
          dem/uniform_balls_test.cpp
          dem/wall_geometry_test.cpp dem/wall_history_test.cpp
  LIBS millopt_dem)
millopt_add_test(mill_test LABELS mill
  SOURCES mill/mill_kinematics_test.cpp mill/impact_ledger_test.cpp mill/mill_run_test.cpp mill/convergence_test.cpp
          mill/periodic_slice_test.cpp
          mill/end_correction_test.cpp mill/pot_walls_test.cpp mill/checkpoint_test.cpp mill/impact_energy_test.cpp
          mill/rocking_test.cpp mill/split_run_test.cpp
  LIBS millopt_mill)
# The OpenMP code at 3 threads on short runs; CI also builds it alone with ThreadSanitizer.
millopt_add_test(race_test LABELS mill SOURCES mill/race_test.cpp LIBS millopt_mill)

add_test(NAME cli.bad_scene_inputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_inputs.sh $<TARGET_FILE:millopt> ${CMAKE_CURRENT_SOURCE_DIR}/inputs/bad)
set_tests_properties(cli.bad_scene_inputs PROPERTIES LABELS "cli")
millopt_add_test(io_test LABELS io
  SOURCES io/shipped_scenes_test.cpp io/study_json_test.cpp io/journal_test.cpp io/sweep_study_test.cpp
          io/scene_round_trip_test.cpp io/record_json_test.cpp
  LIBS millopt_io)
target_compile_definitions(io_test PRIVATE MILLOPT_STUDIES_DIR="${CMAKE_SOURCE_DIR}/studies")
millopt_add_test(grinding_test LABELS physics
  SOURCES grinding/kinetics_test.cpp grinding/kp_relation_test.cpp grinding/calibration_plan_test.cpp
  LIBS millopt_grinding)
target_compile_options(grinding_test PRIVATE -Wno-maybe-uninitialized)
add_test(NAME cli.simulate_outputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulate_outputs.sh $<TARGET_FILE:millopt>)
set_tests_properties(cli.simulate_outputs PROPERTIES LABELS "cli")
add_test(NAME cli.calibrate_predict
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate_predict.sh $<TARGET_FILE:millopt> ${CMAKE_CURRENT_SOURCE_DIR}/inputs/calibration-tiny.json)
set_tests_properties(cli.calibrate_predict PROPERTIES LABELS "cli")
add_test(NAME cli.calibration_definition
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibration_definition.sh $<TARGET_FILE:millopt> ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set_tests_properties(cli.calibration_definition PROPERTIES LABELS "cli" TIMEOUT 900)
add_test(NAME cli.plan_calibration
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/plan_calibration.sh $<TARGET_FILE:millopt> ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set_tests_properties(cli.plan_calibration PROPERTIES LABELS "cli" TIMEOUT 900)
millopt_add_test(stability_test LABELS stability
  SOURCES mill/stability_test.cpp mill/extreme_test.cpp
  LIBS millopt_mill)
millopt_add_test(study_test LABELS optimizer
  SOURCES study/design_space_test.cpp study/study_test.cpp
  LIBS millopt_study)
millopt_add_test(optimizer_test LABELS optimizer
  SOURCES optimizer/nlopt_driver_test.cpp optimizer/gaussian_process_test.cpp optimizer/acquisition_test.cpp
          optimizer/surrogate_test.cpp
  LIBS millopt_optimizer)
add_test(NAME cli.optimize_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/optimize_resume.sh $<TARGET_FILE:millopt> ${CMAKE_CURRENT_SOURCE_DIR}/inputs/study-tiny.json)
set_tests_properties(cli.optimize_resume PROPERTIES LABELS "cli" TIMEOUT 900)
add_test(NAME cli.convergence COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/convergence.sh $<TARGET_FILE:millopt>)
set_tests_properties(cli.convergence PROPERTIES LABELS "cli")
add_test(NAME cli.sweep_report
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_report.sh $<TARGET_FILE:millopt> ${CMAKE_CURRENT_SOURCE_DIR}/inputs
                 ${CMAKE_SOURCE_DIR}/results)
set_tests_properties(cli.sweep_report PROPERTIES LABELS "cli" TIMEOUT 600)
# Label "runner": the sanitizer stage does not build the runner (.ci/run).
millopt_add_test(runner_test LABELS runner SOURCES runner/cost_model_test.cpp LIBS millopt_runner)
millopt_add_test(report_test LABELS io
  SOURCES report/report_document_test.cpp report/decision_test.cpp report/paper_findings_test.cpp
  LIBS millopt_report)
target_compile_definitions(report_test PRIVATE MILLOPT_STUDIES_DIR="${CMAKE_SOURCE_DIR}/studies")
add_test(NAME report.pages
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/report_pages.sh $<TARGET_FILE:millopt> ${CMAKE_SOURCE_DIR}/results)
# Label "report", not "cli": it remakes two whole reports, which the sanitizer stage (-L cli) would
# slow down many times over; report_test (label io) runs the same code there.
set_tests_properties(report.pages PROPERTIES LABELS "report" TIMEOUT 300)
# Six DEM runs (about a minute): by hand, with scripts/test -L slow.
add_test(NAME report.sensitivity_runs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/sensitivity_runs.sh $<TARGET_FILE:millopt> ${CMAKE_SOURCE_DIR}/results)
set_tests_properties(report.sensitivity_runs PROPERTIES LABELS "slow" TIMEOUT 900)
add_test(NAME cli.optimize_answer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/optimize_answer.sh $<TARGET_FILE:millopt> ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set_tests_properties(cli.optimize_answer PROPERTIES LABELS "cli" TIMEOUT 600)
add_test(NAME cli.write_failure COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/write_failure.sh $<TARGET_FILE:millopt> ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set_tests_properties(cli.write_failure PROPERTIES LABELS "cli" TIMEOUT 300)
add_test(NAME cli.parallel COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/parallel.sh $<TARGET_FILE:millopt> ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set_tests_properties(cli.parallel PROPERTIES LABELS "cli;mpi" TIMEOUT 600)
add_test(NAME cli.checkpoint_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/checkpoint_resume.sh $<TARGET_FILE:millopt> ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set_tests_properties(cli.checkpoint_resume PROPERTIES LABELS "cli" TIMEOUT 300)
# The docs: the reference pages against the loaders' key lists and real outputs (both directions),
# the commands, paths and links shown in README.md and docs/, and every command of README.md and
# docs/tutorial.md run in a sandbox at a toy fidelity (about a minute).
add_test(NAME docs.reference_keys COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/reference_keys.py ${CMAKE_SOURCE_DIR} $<TARGET_FILE:millopt>)
set_tests_properties(docs.reference_keys PROPERTIES LABELS "docs" TIMEOUT 300)
add_test(NAME docs.commands_and_links COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/commands_and_links.py ${CMAKE_SOURCE_DIR} $<TARGET_FILE:millopt>)
set_tests_properties(docs.commands_and_links PROPERTIES LABELS "docs")
add_test(NAME docs.commands_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/commands_run.py ${CMAKE_SOURCE_DIR} $<TARGET_FILE:millopt>)
set_tests_properties(docs.commands_run PROPERTIES LABELS "docs" TIMEOUT 300)

# Values that are almost surely a unit slip (a pot in litres, a D50 in micrometres, N/Nc in per
# cent): refused with the slip named, or warned; relative paths that do not resolve.
millopt_add_test(input_plausibility_test LABELS io SOURCES io/plausibility_test.cpp LIBS millopt_io)
target_compile_definitions(input_plausibility_test PRIVATE MILLOPT_TEST_INPUTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/inputs")
add_test(NAME cli.plausibility COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/io/plausibility.sh $<TARGET_FILE:millopt>
                                       ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set_tests_properties(cli.plausibility PROPERTIES LABELS "cli")
# The input schemas (millopt schema) against the loaders, probe by probe; then against the shipped
# files and the bad-input corpus with the jsonschema package (python3-jsonschema, scripts/setup).
millopt_add_test(input_schema_test LABELS io SOURCES io/input_schema_test.cpp io/schema_validator.cpp LIBS millopt_io)
target_compile_definitions(input_schema_test PRIVATE MILLOPT_STUDIES_DIR="${CMAKE_SOURCE_DIR}/studies"
                           MILLOPT_TEST_INPUTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/inputs")
add_test(NAME io.schema_corpus COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/io/schema_corpus.py $<TARGET_FILE:millopt>
                                       ${CMAKE_SOURCE_DIR}/studies ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set_tests_properties(io.schema_corpus PROPERTIES LABELS "io")
