proxima_add_library(closed_loop
  SOURCES
    src/ceiling_approach.cc
    src/nmpc_outer_loop.cc
    src/simulation.cc
  DEPENDS proxima::control proxima::estimation proxima::datasets)
