#ifndef PROXIMA_APPS_CLI_COMMAND_H_
#define PROXIMA_APPS_CLI_COMMAND_H_

#include <functional>

#include <CLI/CLI.hpp>

namespace proxima::cli {

/// A registered subcommand and the job to run once it has been parsed (after
/// the YAML config, if any, has been applied).
struct Command {
  CLI::App* app;
  std::function<void()> run;
};

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_COMMAND_H_
