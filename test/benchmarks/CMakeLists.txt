# Benchmarks: built with the tests, run by ./bench.sh, never by ctest.
find_package(benchmark REQUIRED)
add_executable(nmpc_benchmark nmpc_benchmark.cc)
target_link_libraries(nmpc_benchmark PRIVATE proxima::control benchmark::benchmark)

# The others run on simulated flights (the closed loop under apps/).
if(PROXIMA_BUILD_APPS)
  add_executable(estimator_benchmark estimator_benchmark.cc)
  target_link_libraries(estimator_benchmark PRIVATE proxima::estimation proxima::closed_loop
                        benchmark::benchmark)

  add_executable(calibration_benchmark calibration_benchmark.cc)
  target_link_libraries(calibration_benchmark PRIVATE proxima::calibration
                        proxima::closed_loop benchmark::benchmark)

  add_executable(tuning_benchmark tuning_benchmark.cc)
  target_link_libraries(tuning_benchmark PRIVATE proxima::offline proxima::closed_loop
                        benchmark::benchmark)
endif()
