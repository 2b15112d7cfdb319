#ifndef PROXIMA_APPS_CLI_YAML_CONFIG_H_
#define PROXIMA_APPS_CLI_YAML_CONFIG_H_

#include <string>

#include <CLI/CLI.hpp>

namespace proxima::cli {

/// Adds `--config FILE.yaml` to a subcommand; the path lands in *path.
void AddConfigOption(CLI::App* app, std::string* path);

/// Applies a YAML config to a parsed subcommand: a flat map from long option
/// names (without dashes) to a scalar or a list. Options given on the
/// command line win. Values pass the options' own validators. An unknown
/// key, a nested map, a bad value or a YAML syntax error throws
/// CLI::ConfigError reading "file:line:column: rule".
void ApplyYamlConfig(CLI::App* app, const std::string& path);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_YAML_CONFIG_H_
