# One library per layer; the dependency arrows point one way: cli -> io -> grinding, mill -> dem.
add_library(millopt_dem
  dem/particles.cpp
  dem/contact_params.cpp
  dem/restitution.cpp
  dem/neighbor_list.cpp)
target_include_directories(millopt_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(millopt_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
