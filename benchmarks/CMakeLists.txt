find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE granular::fftw benchmark::benchmark benchmark::benchmark_main)
endforeach()

# Run time against error: accuracy_collisions; scene_error.py and plot_accuracy.py drive it.
add_subdirectory(accuracy)

# Free-flight skipping against the step path (a plain program that prints its figures).
add_executable(free_flight_step free_flight/free_flight_step.cpp)
target_link_libraries(free_flight_step PRIVATE granular::granular granular_warnings)
add_executable(free_flight_seeds free_flight/free_flight_seeds.cpp)
target_link_libraries(free_flight_seeds PRIVATE granular::granular granular_warnings)
add_executable(free_flight_paired free_flight/free_flight_paired.cpp)
target_link_libraries(free_flight_paired PRIVATE granular::granular granular_warnings)
add_executable(skip_order free_flight/skip_order.cpp)
target_link_libraries(skip_order PRIVATE granular::granular granular_warnings)
