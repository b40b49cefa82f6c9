find_package(benchmark REQUIRED CONFIG)
add_executable(frictionlab_bench bench_fixed_step.cpp bench_event_driven.cpp bench_stiff_small_mass.cpp
                                 bench_baselines.cpp baselines/bare_fixed_step.cpp baselines/bare_cvode_loop.cpp)
target_link_libraries(frictionlab_bench PRIVATE frictionlab benchmark::benchmark SUNDIALS::cvode SUNDIALS::nvecserial)

# Cases per second against MPI ranks and threads (launches the program).
if(FRICTIONLAB_WITH_MPI)
  add_executable(frictionlab_bench_mpi bench_mpi_scaling.cpp)
  target_link_libraries(frictionlab_bench_mpi PRIVATE benchmark::benchmark nlohmann_json::nlohmann_json)
  target_link_libraries(frictionlab_bench_mpi PRIVATE frictionlab_mpi_launch)  # how to launch the program
  add_dependencies(frictionlab_bench_mpi frictionlab_cli)
endif()
