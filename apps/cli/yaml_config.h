#ifndef PROXIMA_APPS_CLI_YAML_CONFIG_H_
#define PROXIMA_APPS_CLI_YAML_CONFIG_H_

#include <CLI/CLI.hpp>

namespace proxima::cli {

/// Lets a subcommand read its options from a YAML file (`--config FILE`):
/// a flat map from long option names (without dashes) to a scalar or a
/// list. Flags on the command line override the file. An unknown key, a
/// nested map or a YAML syntax error is a CLI::ConfigError naming the file,
/// line and column.
class YamlConfig : public CLI::Config {
 public:
  explicit YamlConfig(const CLI::App* app) : app_(app) {}
  std::string to_config(const CLI::App* app, bool default_also,
                        bool write_description,
                        std::string prefix) const override;
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override;

 private:
  const CLI::App* app_;
};

/// Adds `--config FILE.yaml` to a subcommand.
void AddYamlConfigOption(CLI::App* app);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_YAML_CONFIG_H_
