find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)

# The command's pieces as a library, so the tests can link them too.
add_library(proxima_cli_commands STATIC
  batch_command.cc
  calibrate_command.cc
  calibrate_options.cc
  commands.cc
  estimate_command.cc
  estimate_options.cc
  experiment_command.cc
  flight_options.cc
  log_commands.cc
  log_input.cc
  monte_carlo_command.cc
  plot_script.cc
  progress.cc
  run_command_line.cc
  simulate_command.cc
  yaml_config.cc)
target_include_directories(proxima_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(proxima_cli_commands
  PUBLIC proxima::closed_loop proxima::offline proxima::calibration CLI11::CLI11 yaml-cpp)
target_compile_options(proxima_cli_commands PRIVATE ${PROXIMA_WARNINGS})
# CLI11 and yaml-cpp are header-only here: every unit that includes them
# compiles their inline code again (8 to 10 s a unit). Two unity units
# compile it twice in all, one on each core.
set_target_properties(proxima_cli_commands PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# The commands parse, check and print; the work they start runs in the
# libraries, at the build's own optimisation. -O1 compiles that glue 35 %
# faster than -O3.
target_compile_options(proxima_cli_commands PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
# Where `experiment` finds its figure script: the sources, else the install.
target_compile_definitions(proxima_cli_commands PRIVATE
  PROXIMA_SOURCE_PLOT_DIR="${PROJECT_SOURCE_DIR}/apps/plot"
  PROXIMA_INSTALLED_PLOT_DIR="${CMAKE_INSTALL_FULL_DATADIR}/proxima/plot")

add_executable(proxima main.cc)
target_link_libraries(proxima PRIVATE proxima_cli_commands)
target_compile_options(proxima PRIVATE ${PROXIMA_WARNINGS})
install(TARGETS proxima RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ../plot/plot_flight.py ../plot/plot_estimate.py ../plot/plot_experiment.py
  ../plot/plot_monte_carlo.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/proxima/plot)
