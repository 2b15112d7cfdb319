#ifndef PROXIMA_APPS_CLI_ESTIMATE_COMMAND_H_
#define PROXIMA_APPS_CLI_ESTIMATE_COMMAND_H_

#include "command.h"

namespace proxima::cli {

/// Registers `proxima estimate LOG -o OUT.csv`: the external force over a log.
Command AddEstimateCommand(CLI::App* app);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_ESTIMATE_COMMAND_H_
