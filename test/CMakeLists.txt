find_package(GTest REQUIRED)
find_package(NLopt REQUIRED)
include(GoogleTest)

# proxima_add_test(<name> SOURCES ... DEPENDS ...): one gtest executable whose
# cases ctest runs one by one (so `ctest -j` spreads them over the cores).
function(proxima_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_options(${name} PRIVATE ${PROXIMA_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

proxima_add_test(models_test
  SOURCES
    models/battery_test.cc
    models/integrators_test.cc
    models/motion_capture_test.cc
    models/multirotor_plant_test.cc
    models/proximity_effect_test.cc
    models/rotation_test.cc
    models/translational_model_test.cc
  DEPENDS proxima::models)

proxima_add_test(estimation_test
  SOURCES
    estimation/estimator_oracle_test.cc
    estimation/estimator_options_test.cc
    estimation/masked_measurement_test.cc
    estimation/noise_tuning_family_test.cc
    estimation/noise_tuning_test.cc
    estimation/residuals_test.cc
    estimation/window_normal_equations_test.cc
  DEPENDS proxima::estimation proxima::offline proxima::closed_loop)

# Its own binary: it reads the heap's size in use (mallinfo2) over a long log.
proxima_add_test(long_run_test
  SOURCES estimation/long_run_test.cc
  DEPENDS proxima::estimation)

# Its own binary: it replaces malloc to count every allocation.
proxima_add_test(estimator_allocation_test
  SOURCES estimation/estimator_allocation_test.cc
  DEPENDS proxima::estimation)

proxima_add_test(control_test
  SOURCES
    control/attitude_controller_test.cc
    control/control_allocator_test.cc
    control/force_parameterized_model_test.cc
    control/position_pid_test.cc
    control/structured_qp_test.cc
  DEPENDS proxima::control NLopt::nlopt)

# Its own binary: it replaces the global operator new to count allocations.
proxima_add_test(nmpc_test
  SOURCES control/nonlinear_mpc_test.cc
  DEPENDS proxima::control NLopt::nlopt)
# GCC cannot see that the replaced new and delete match.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(nmpc_test PRIVATE -Wno-mismatched-new-delete)
endif()

proxima_add_test(datasets_test
  SOURCES
    datasets/csv_log_test.cc
    datasets/flight_log_test.cc
    datasets/hover_throttle_test.cc
    datasets/ulog_test.cc
  DEPENDS proxima::datasets)
target_compile_definitions(datasets_test PRIVATE
  PROXIMA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

proxima_add_test(offline_test
  SOURCES
    offline/accelerometer_estimation_test.cc
    offline/log_estimation_test.cc
    offline/log_preparation_test.cc
    offline/plausibility_test.cc
  DEPENDS proxima::offline proxima::closed_loop)
target_compile_definitions(offline_test PRIVATE
  PROXIMA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

proxima_add_test(calibration_test
  SOURCES calibration/calibration_test.cc
  DEPENDS proxima::calibration proxima::closed_loop)
# The objective's gradient test reads the library's private residuals.
target_include_directories(calibration_test PRIVATE ${PROJECT_SOURCE_DIR}/calibration/src)

proxima_add_test(closed_loop_test
  SOURCES
    closed_loop/ceiling_experiment_test.cc
    closed_loop/monte_carlo_test.cc
    closed_loop/nmpc_closed_loop_test.cc
    closed_loop/simulation_test.cc
  DEPENDS proxima::closed_loop)

if(PROXIMA_BUILD_APPS)
  proxima_add_test(cli_test
    SOURCES apps/cli_test.cc
    DEPENDS proxima::datasets)
  target_compile_definitions(cli_test PRIVATE
    PROXIMA_CLI="$<TARGET_FILE:proxima>"
    PROXIMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PROXIMA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_dependencies(cli_test proxima)
endif()

if(NOT PROXIMA_SANITIZE)  # the consumer is not built with the sanitizers
  add_subdirectory(packaging)
endif()
if(PROXIMA_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(PROXIMA_FUZZ)
  add_subdirectory(fuzz)
endif()
