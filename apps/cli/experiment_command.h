#ifndef PROXIMA_APPS_CLI_EXPERIMENT_COMMAND_H_
#define PROXIMA_APPS_CLI_EXPERIMENT_COMMAND_H_

#include <vector>

#include "command.h"

namespace proxima::cli {

/// `proxima experiment ceiling` (the paper's Section VI sweep, with tables,
/// logs and figures) and `proxima experiment monte-carlo`.
std::vector<Command> AddExperimentCommands(CLI::App* app);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_EXPERIMENT_COMMAND_H_
