#include "commands.h"

namespace proxima::cli {

std::vector<Command> AddCommands(CLI::App* app) {
  app->require_subcommand(1);
  app->set_version_flag("--version", "proxima 0.1.0");
  std::vector<Command> commands = {AddSimulateCommand(app), AddEstimateCommand(app)};
  for (Command& command : AddExperimentCommands(app)) commands.push_back(std::move(command));
  for (Command command : {AddInfoCommand(app), AddConvertCommand(app), AddCalibrateCommand(app),
                          AddBatchCommand(app)}) {
    commands.push_back(std::move(command));
  }
  return commands;
}

}  // namespace proxima::cli
