#ifndef PROXIMA_APPS_CLI_SIMULATE_COMMAND_H_
#define PROXIMA_APPS_CLI_SIMULATE_COMMAND_H_

#include "command.h"

namespace proxima::cli {

/// Registers `proxima simulate`: one closed-loop flight under a ceiling.
Command AddSimulateCommand(CLI::App* app);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_SIMULATE_COMMAND_H_
