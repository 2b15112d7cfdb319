proxima_add_library(models
  SOURCES
    src/battery.cc
    src/discrete_dynamics_accelerometer.cc
    src/discrete_dynamics_force_rate.cc
    src/discrete_dynamics_gauss_markov.cc
    src/discrete_dynamics_translational.cc
    src/integrator_options.cc
    src/motion_capture.cc
    src/multirotor_plant.cc
    src/parallel_for.cc
    src/proximity_effect.cc
    src/rotation.cc
    src/statistics.cc
    src/string_printf.cc
    src/thrust_model.cc
    src/vehicle_parameters.cc
  DEPENDS Eigen3::Eigen Ceres::ceres)
