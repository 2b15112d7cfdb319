find_package(NLopt REQUIRED)
proxima_add_library(estimation
  SOURCES
    src/box_search.cc
    src/ekf_observer.cc
    src/estimator_options.cc
    src/estimator_summary.cc
    src/force_estimator.cc
    src/moving_horizon_estimator.cc
    src/moving_horizon_estimator_accelerometer.cc
    src/moving_horizon_estimator_force_rate.cc
    src/moving_horizon_estimator_gauss_markov.cc
    src/noise_levels.cc
    src/noise_tuning.cc
    src/tuning_findings.cc
    src/tuning_samples.cc
  DEPENDS proxima::models Ceres::ceres)
target_link_libraries(proxima_estimation PRIVATE NLopt::nlopt)
