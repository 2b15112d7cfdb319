proxima_add_library(closed_loop
  SOURCES
    src/ceiling_approach.cc
    src/simulation.cc
  DEPENDS proxima::control proxima::datasets)
