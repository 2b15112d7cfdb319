#ifndef PROXIMA_APPS_CLI_LOG_COMMANDS_H_
#define PROXIMA_APPS_CLI_LOG_COMMANDS_H_

#include "command.h"

namespace proxima::cli {

/// `proxima info LOG`: what a PX4 ULog (or v1 CSV) log holds.
Command AddInfoCommand(CLI::App* app);

/// `proxima convert LOG.ulg -o LOG.csv`: a PX4 ULog as a v1 CSV.
Command AddConvertCommand(CLI::App* app);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_LOG_COMMANDS_H_
