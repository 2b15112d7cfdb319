proxima_add_library(closed_loop
  SOURCES
    src/ceiling_approach.cc
    src/ceiling_experiment.cc
    src/experiment_report.cc
    src/experiment_statistics.cc
    src/monte_carlo.cc
    src/monte_carlo_report.cc
    src/simulation.cc
    src/simulation_report.cc
  DEPENDS proxima::control proxima::estimation proxima::datasets)
