#ifndef PROXIMA_APPS_CLI_COMMANDS_H_
#define PROXIMA_APPS_CLI_COMMANDS_H_

#include <vector>

#include <CLI/CLI.hpp>

#include "command.h"

namespace proxima::cli {

/// Sets up the proxima command line on `app` (its subcommands, options,
/// version flag): what main parses, and what the parser's fuzz target
/// parses without running anything. The commands own the storage their
/// options write into: keep them alive while `app` parses.
std::vector<Command> AddCommands(CLI::App* app);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_COMMANDS_H_
