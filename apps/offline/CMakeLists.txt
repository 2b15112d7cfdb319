proxima_add_library(offline
  SOURCES
    src/batch_estimation.cc
    src/batch_summary.cc
    src/log_estimation.cc
    src/log_file_estimation.cc
    src/log_file_estimation_report.cc
    src/log_preparation.cc
    src/log_samples.cc
    src/plausibility.cc
    src/log_tuning.cc
  DEPENDS proxima::estimation proxima::datasets)
