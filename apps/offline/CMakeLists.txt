find_package(yaml-cpp REQUIRED)

proxima_add_library(offline
  SOURCES
    src/batch_estimation.cc
    src/batch_calibration.cc
    src/batch_support.cc
    src/drag_choice.cc
    src/estimator_config.cc
    src/log_estimation.cc
    src/log_file_calibration.cc
    src/log_file_calibration_report.cc
    src/log_file_estimation.cc
    src/log_file_estimation_report.cc
    src/log_preparation.cc
    src/log_samples.cc
    src/plausibility.cc
    src/log_tuning.cc
    src/vehicle_file.cc
  DEPENDS proxima::estimation proxima::calibration proxima::datasets yaml-cpp)
