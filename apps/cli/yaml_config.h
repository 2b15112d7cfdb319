#ifndef PROXIMA_APPS_CLI_YAML_CONFIG_H_
#define PROXIMA_APPS_CLI_YAML_CONFIG_H_

#include <functional>
#include <istream>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

namespace proxima::cli {

/// Adds `--config FILE.yaml` to a subcommand; the path lands in *path.
void AddConfigOption(CLI::App* app, std::string* path);

/// Handles a named map in a config file: (node, file path).
using ConfigSection = std::function<void(const YAML::Node&, const std::string&)>;

/// Applies a YAML config to a parsed subcommand: a map from long option
/// names (without dashes) to a scalar or a list, plus the named `sections`
/// (maps handed to their handler). Options given on the command line win.
/// Values pass the options' own validators. An unknown key, a misplaced
/// map, a bad value or a YAML syntax error throws CLI::ConfigError reading
/// "file:line:column: rule".
void ApplyYamlConfig(CLI::App* app, const std::string& path,
                     const std::map<std::string, ConfigSection>& sections = {});
/// The same from a stream; `source` names it in errors.
void ApplyYamlConfig(CLI::App* app, std::istream& input, const std::string& source,
                     const std::map<std::string, ConfigSection>& sections = {});

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_YAML_CONFIG_H_
