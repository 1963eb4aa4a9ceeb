# The NLopt outer loop: a pure minimiser over the free design variables.
add_library(millopt_optimizer nlopt_driver.cpp design_space.cpp study.cpp sweep.cpp)
target_include_directories(millopt_optimizer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(millopt_optimizer PUBLIC NLopt::nlopt millopt_mill millopt_grinding)
