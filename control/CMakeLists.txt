proxima_add_library(control
  SOURCES
    src/attitude_controller.cc
    src/ceiling_prediction.cc
    src/control_allocator.cc
    src/delay_compensation.cc
    src/force_parameterized_dynamics.cc
    src/nmpc_options.cc
    src/nmpc_outer_loop.cc
    src/nonlinear_mpc.cc
    src/position_pid.cc
    src/structured_qp.cc
    src/thrust_direction.cc
  DEPENDS proxima::models)
