include(GoogleTest)

# millopt_add_test(name LABELS label... SOURCES file... LIBS lib...)
function(millopt_add_test name)
  cmake_parse_arguments(T "" "" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

millopt_add_test(dem_physics_test LABELS physics
  SOURCES dem/restitution_test.cpp dem/hertz_test.cpp dem/incline_test.cpp dem/conservation_test.cpp
  LIBS millopt_dem)
millopt_add_test(dem_engine_test LABELS engine
  SOURCES dem/contact_params_test.cpp dem/neighbor_list_test.cpp dem/determinism_test.cpp dem/input_checks_test.cpp
  LIBS millopt_dem)
