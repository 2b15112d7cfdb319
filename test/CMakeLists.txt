find_package(GTest REQUIRED)
find_package(NLopt REQUIRED)
include(GoogleTest)

# Test code is compiled at -O1: its own loops are light (the work is in the
# libraries, built at the build's optimisation), and its template-heavy
# units compile about a third faster than at -O3 (docs/building.md).
set(PROXIMA_TEST_OPTIONS ${PROXIMA_WARNINGS} $<$<NOT:$<CONFIG:Debug>>:-O1>)

# The tests' precompiled headers, built once by this object library (its
# flags are the tests') and reused by every test executable.
if(PROXIMA_PRECOMPILE_HEADERS)
  add_library(proxima_test_headers OBJECT support/precompiled_headers.cc)
  target_link_libraries(proxima_test_headers PRIVATE proxima::models GTest::gtest GTest::gmock)
  target_compile_options(proxima_test_headers PRIVATE ${PROXIMA_TEST_OPTIONS})
  target_precompile_headers(proxima_test_headers PRIVATE ${PROXIMA_COMMON_HEADERS}
                            <gmock/gmock.h> <gtest/gtest.h>)
endif()

# proxima_add_test(<name> SOURCES ... DEPENDS ... [SANITIZE] [DATA]
#                  [STUDIES pattern...] [SANITIZER_SKIPS pattern...]
#                  [INCLUDES dir...])
#
# One gtest executable whose cases ctest runs one by one (so `ctest -j`
# spreads them over the cores), in layers (ctest labels):
#   unit      every case not named by STUDIES: fast, each under a few seconds;
#   study     the cases matching the STUDIES gtest patterns: statistical
#             studies and long runs;
#   sanitize  in the sanitizer configuration (PROXIMA_SANITIZE), which builds
#             only the SANITIZE executables (what meets untrusted input or
#             does raw memory work): their unit cases, and the fuzz runs;
#             but for SANITIZER_SKIPS, unit cases that repeat, ten to fifty
#             times slower there, paths that other cases take under the
#             sanitizers (docs/building.md says which).
# DATA gives the sources PROXIMA_TEST_DATA_DIR (test/data); INCLUDES adds
# private include directories.
function(proxima_add_test name)
  cmake_parse_arguments(ARG "SANITIZE;DATA" "" "SOURCES;DEPENDS;STUDIES;SANITIZER_SKIPS;INCLUDES"
                        ${ARGN})
  if(PROXIMA_SANITIZE AND NOT ARG_SANITIZE)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support ${ARG_INCLUDES})
  if(ARG_DATA)
    target_compile_definitions(${name} PRIVATE
      PROXIMA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  endif()
  target_compile_options(${name} PRIVATE ${PROXIMA_TEST_OPTIONS})
  if(PROXIMA_PRECOMPILE_HEADERS)
    target_precompile_headers(${name} REUSE_FROM proxima_test_headers)
  endif()
  set(unit_labels unit)
  set(left_out ${ARG_STUDIES})
  if(PROXIMA_SANITIZE)
    set(unit_labels sanitize)
    list(APPEND left_out ${ARG_SANITIZER_SKIPS})
  endif()
  set(filter)
  if(left_out)
    list(JOIN left_out ":" left_out)
    set(filter TEST_FILTER "-${left_out}")
  endif()
  gtest_discover_tests(${name} ${filter} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${unit_labels})
  if(ARG_STUDIES AND NOT PROXIMA_SANITIZE)
    list(JOIN ARG_STUDIES ":" studies)
    # A study takes longer than a unit case: started first (ctest runs in
    # descending COST where no timings of an earlier run exist), it does not
    # finish alone on one core after the rest.
    gtest_discover_tests(${name} TEST_FILTER "${studies}" DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS study COST 10)
  endif()
endfunction()

proxima_add_test(models_test
  SOURCES
    models/accelerometer_model_test.cc
    models/battery_test.cc
    models/discretisation_test.cc
    models/information_test.cc
    models/integrators_test.cc
    models/motion_capture_test.cc
    models/multirotor_plant_test.cc
    models/proximity_effect_test.cc
    models/rotation_test.cc
    models/small_solve_test.cc
    models/translational_model_test.cc
  DEPENDS proxima::models)

# The estimators' update paths: residuals, masks, the window's normal
# equations and the options that configure them.
proxima_add_test(estimation_update_test SANITIZE
  SOURCES
    estimation/estimator_model_test.cc
    estimation/estimator_options_test.cc
    estimation/masked_measurement_test.cc
    estimation/residuals_test.cc
    estimation/window_normal_equations_test.cc
  DEPENDS proxima::estimation)

proxima_add_test(estimation_test
  SOURCES
    estimation/box_search_test.cc
    estimation/estimator_oracle_test.cc
    estimation/linear_test_ekf.cc
    estimation/linear_test_mhe.cc
    estimation/noise_tuning_test.cc
    estimation/tuning_findings_test.cc
  DEPENDS proxima::estimation
  INCLUDES ${PROJECT_SOURCE_DIR}/estimation/src
  STUDIES NoiseTuningOracle.*)

# Its own binary: it reads the heap's size in use (mallinfo2) over a long log.
proxima_add_test(long_run_test
  SOURCES estimation/long_run_test.cc
  DEPENDS proxima::estimation
  STUDIES LongRun.*)

# Its own binary: it replaces malloc to count every allocation (and counts
# nothing under AddressSanitizer, whose allocator it cannot see: the update
# paths are sanitized through estimation_update_test).
proxima_add_test(estimator_allocation_test
  SOURCES estimation/estimator_allocation_test.cc
  DEPENDS proxima::estimation)

proxima_add_test(control_test
  SOURCES
    control/attitude_controller_test.cc
    control/ceiling_prediction_test.cc
    control/control_allocator_test.cc
    control/delay_compensation_test.cc
    control/force_parameterized_model_test.cc
    control/position_pid_test.cc
  DEPENDS proxima::control)

proxima_add_test(qp_test SANITIZE
  SOURCES
    control/stage_transition_test.cc
    control/structured_qp_test.cc
  DEPENDS proxima::control NLopt::nlopt)

# Its own binary: it replaces the global operator new to count allocations.
proxima_add_test(nmpc_test SANITIZE
  SOURCES control/nonlinear_mpc_test.cc
  DEPENDS proxima::control NLopt::nlopt
  SANITIZER_SKIPS NonlinearMpc.SoftStateBoundHoldsTheVehicleBelowIt)
# GCC cannot see that the replaced new and delete match.
if(TARGET nmpc_test AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(nmpc_test PRIVATE -Wno-mismatched-new-delete)
endif()

proxima_add_test(datasets_test SANITIZE DATA
  SOURCES
    datasets/csv_log_test.cc
    datasets/flight_log_test.cc
    datasets/hover_throttle_test.cc
    datasets/ulog_test.cc
  DEPENDS proxima::datasets)

# The rest flies or reads logs through the libraries under apps/ (the closed
# loop and the offline pipeline).
if(PROXIMA_BUILD_APPS)
  proxima_add_test(offline_test SANITIZE DATA
    SOURCES
      offline/accelerometer_estimation_test.cc
      offline/log_file_calibration_test.cc
      offline/log_estimation_test.cc
      offline/log_file_estimation_test.cc
      offline/log_preparation_test.cc
      offline/log_samples_test.cc
      offline/plausibility_test.cc
    DEPENDS proxima::offline proxima::closed_loop
    INCLUDES ${PROJECT_SOURCE_DIR}/apps/offline/src
    STUDIES AccelerometerEstimation.*
    SANITIZER_SKIPS LogFileEstimation.*
                    EstimatorSimulation.MheTracksAForceStepQuicklyAndWithoutBias
                    EstimatorSimulation.AShortGaussMarkovTimeConstantPullsALastingForceToZero
                    EstimatorSimulation.TracksAtOtherLogRates
                    EstimatorSimulation.SmoothingBeatsFiltering
                    Distances/UnderCeiling.*
                    EstimatorSimulation.RobustLossRejectsMotionCaptureGlitches)

  proxima_add_test(tuning_family_test
    SOURCES estimation/noise_tuning_family_test.cc estimation/setpoint_thrust_test.cc
            estimation/smoother_family_test.cc estimation/rotor_drag_test.cc
            estimation/interval_input_test.cc
    DEPENDS proxima::offline proxima::closed_loop
    STUDIES *TunerFamily* *SmootherFamily* SmootherAggressiveFlight.* RotorDrag.* IntervalInput.*)

  # The objective's gradient test reads the library's private residuals.
  proxima_add_test(calibration_test
    SOURCES calibration/calibration_test.cc
    DEPENDS proxima::calibration proxima::closed_loop
    INCLUDES ${PROJECT_SOURCE_DIR}/calibration/src
    STUDIES Distances/CeilingAlpha.* Calibration.WindAsANuisanceForceLeavesTheMapUnbiased)

  proxima_add_test(closed_loop_test
    SOURCES
      closed_loop/ceiling_experiment_test.cc
      closed_loop/monte_carlo_test.cc
      closed_loop/nmpc_closed_loop_test.cc
      closed_loop/simulation_test.cc
    DEPENDS proxima::closed_loop
    STUDIES MonteCarlo.TwoHundredFlightsUnderFaults
            CeilingExperiment.ReducedSweepReproducesThePapersOutcome
            NmpcClosedLoop.ForceNmpcHoldsAtEveryPaperDistanceAndInputsStayInBounds
            Seeds/ProximityPrediction.*)

  proxima_add_test(cli_test SANITIZE DATA
    SOURCES apps/cli_test.cc apps/cli_batch_test.cc
    DEPENDS proxima::datasets
    STUDIES CliULog.RealLogsRunEndToEndWithTheAccelerometer
            CliEstimate.TunesTheNoiseModelAndWritesItForReuse
    SANITIZER_SKIPS CliSimulate.ForceNmpcFliesATunedEstimatorConfig
                    CliCalibrate.APoorFitWritesNoVehicleFileUnlessForced
                    CliEstimate.EstimatorTuningFromTheConfigSection
                    CliExperiment.MonteCarloWritesFlightsBinsSummaryAndFigure
                    CliBatch.EstimatesEveryLogAsEstimateDoesAndReportsTheBadOne
                    CliBatch.ResumesAfterAnInterruptedRun
                    CliSimulate.NmpcClearanceHoldsTheVehicleAtTheSoftBound)
  target_compile_definitions(cli_test PRIVATE
    PROXIMA_CLI="$<TARGET_FILE:proxima>"
    PROXIMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(cli_test proxima)
endif()

# The Python package's tests (pytest), one ctest per file, against the
# command line of this build and the shared PX4 log.
if(PROXIMA_BUILD_APPS AND PROXIMA_BUILD_PYTHON AND NOT PROXIMA_SANITIZE)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python)  # pytest's --basetemp parents
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${python_tests})
    get_filename_component(stem ${file} NAME_WE)
    add_test(NAME python.${stem}
      COMMAND ${PROXIMA_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
              --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python/${stem} ${file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    # COST 10: the pytest files are among the longest unit tests; start them first.
    set_tests_properties(python.${stem} PROPERTIES LABELS unit COST 10 ENVIRONMENT
      "PYTHONPATH=${PROXIMA_PYTHON_DIR};PROXIMA_CLI=$<TARGET_FILE:proxima>;PROXIMA_SHARED_ULOG=${CMAKE_CURRENT_SOURCE_DIR}/data/px4_ulog/sample.ulg")
  endforeach()
endif()

# The layout of every source file is .clang-format's (install-deps.sh
# installs clang-format; without it there is nothing to check with).
find_program(PROXIMA_CLANG_FORMAT NAMES clang-format clang-format-14)
if(PROXIMA_CLANG_FORMAT AND NOT PROXIMA_SANITIZE)
  set(formatted)
  foreach(folder models estimation control calibration datasets apps test)
    file(GLOB_RECURSE folder_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.h
         ${PROJECT_SOURCE_DIR}/${folder}/*.cc)
    list(APPEND formatted ${folder_sources})
  endforeach()
  add_test(NAME format.clang_format
    COMMAND ${PROXIMA_CLANG_FORMAT} --dry-run --Werror ${formatted}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(format.clang_format PROPERTIES LABELS unit)
endif()

# The consumer is not built with the sanitizers, and it links the libraries
# under apps/ too.
if(NOT PROXIMA_SANITIZE AND PROXIMA_BUILD_APPS)
  add_subdirectory(packaging)
endif()
if(PROXIMA_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(PROXIMA_FUZZ)
  add_subdirectory(fuzz)
endif()
