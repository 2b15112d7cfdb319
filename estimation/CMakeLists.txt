proxima_add_library(estimation
  SOURCES
    src/ekf_observer.cc
    src/estimator_options.cc
    src/estimator_summary.cc
    src/moving_horizon_estimator.cc
  DEPENDS proxima::models Ceres::ceres)
