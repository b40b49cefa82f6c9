find_package(benchmark REQUIRED CONFIG)
add_executable(frictionlab_bench bench_fixed_step.cpp bench_event_driven.cpp bench_stiff_small_mass.cpp
                                 bench_baselines.cpp baselines/bare_fixed_step.cpp baselines/bare_cvode_loop.cpp)
target_link_libraries(frictionlab_bench PRIVATE frictionlab benchmark::benchmark SUNDIALS::cvode SUNDIALS::nvecserial)
