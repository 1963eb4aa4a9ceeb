# The schedule-evaluate-journal stages of the design loop: the study runner, its backends (local
# workers, MPI ranks), the cost model and the outputs the reports read.
add_library(millopt_runner evaluation.cpp local_workers.cpp mpi_backend.cpp plan.cpp cost_model.cpp outputs.cpp
            interrupt.cpp study_runner.cpp checkpoint.cpp)
target_include_directories(millopt_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(millopt_runner PUBLIC millopt_report millopt_optimizer millopt_io Threads::Threads)
if(MILLOPT_MPI)
  target_compile_definitions(millopt_runner PUBLIC MILLOPT_MPI)
  target_link_libraries(millopt_runner PUBLIC MPI::MPI_CXX)
endif()
