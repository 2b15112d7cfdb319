#include "commands.h"

#include "calibrate_command.h"
#include "estimate_command.h"
#include "experiment_command.h"
#include "log_commands.h"
#include "simulate_command.h"

namespace proxima::cli {

std::vector<Command> AddCommands(CLI::App* app) {
  app->require_subcommand(1);
  app->set_version_flag("--version", "proxima 0.1.0");
  return {AddSimulateCommand(app), AddEstimateCommand(app), AddExperimentCommand(app),
          AddInfoCommand(app),     AddConvertCommand(app),  AddCalibrateCommand(app)};
}

}  // namespace proxima::cli
