#ifndef PROXIMA_APPS_CLI_BATCH_COMMAND_H_
#define PROXIMA_APPS_CLI_BATCH_COMMAND_H_

#include "command.h"

namespace proxima::cli {

/// Registers `proxima batch estimate LOG_OR_DIR... -o DIR`: many logs on
/// all cores, resumable, with one summary table.
Command AddBatchCommand(CLI::App* app);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_BATCH_COMMAND_H_
