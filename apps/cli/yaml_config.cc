#include "yaml_config.h"

#include <fstream>
#include <vector>

namespace proxima::cli {
namespace {

std::string Where(const std::string& file, const YAML::Mark& mark) {
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": ";
}

std::vector<std::string> Values(const std::string& file, const std::string& key,
                                const YAML::Node& value) {
  if (value.IsScalar()) return {value.as<std::string>()};
  if (!value.IsSequence()) {
    throw CLI::ConfigError(Where(file, value.Mark()) + "value of '" + key +
                           "' must be a scalar or a list");
  }
  std::vector<std::string> values;
  for (const auto& element : value) {
    if (!element.IsScalar()) {
      throw CLI::ConfigError(Where(file, element.Mark()) + "list elements of '" + key +
                             "' must be scalars");
    }
    values.push_back(element.as<std::string>());
  }
  return values;
}

}  // namespace

void AddConfigOption(CLI::App* app, std::string* path) {
  app->add_option("--config", *path,
                  "Read options from a YAML file (option-name: value); "
                  "command-line flags override it")
      ->check(CLI::ExistingFile);
}

void ApplyYamlConfig(CLI::App* app, const std::string& path,
                     const std::map<std::string, ConfigSection>& sections) {
  if (path.empty()) return;
  std::ifstream input(path);
  if (!input) throw CLI::ConfigError(path + ": cannot open config file");
  ApplyYamlConfig(app, input, path, sections);
}

void ApplyYamlConfig(CLI::App* app, std::istream& input, const std::string& path,
                     const std::map<std::string, ConfigSection>& sections) {
  YAML::Node root;
  try {
    root = YAML::Load(input);
  } catch (const YAML::Exception& e) {
    throw CLI::ConfigError(Where(path, e.mark) + e.msg);
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) {
    throw CLI::ConfigError(Where(path, root.Mark()) +
                           "a config file must be a map of option: value");
  }
  for (const auto& entry : root) {
    const std::string where = Where(path, entry.first.Mark());
    if (!entry.first.IsScalar()) throw CLI::ConfigError(where + "an option name must be a word");
    const std::string key = entry.first.as<std::string>();
    if (const auto section = sections.find(key); section != sections.end()) {
      if (!entry.second.IsMap()) {
        throw CLI::ConfigError(where + "'" + key + "' must be a map");
      }
      section->second(entry.second, path);
      continue;
    }
    CLI::Option* option = app->get_option_no_throw("--" + key);
    if (option == nullptr || key == "config" || key == "help") {
      throw CLI::ConfigError(where + "unknown option '" + key + "' for '" + app->get_name() +
                             "' (see --help)");
    }
    if (option->count() > 0) continue;  // the command line wins
    std::vector<std::string> values = Values(path, key, entry.second);
    if (option->get_expected_min() == 0) {  // a flag: true/false
      if (values.size() != 1 || (values[0] != "true" && values[0] != "false")) {
        throw CLI::ConfigError(where + "flag '" + key + "' takes true or false");
      }
      if (values[0] == "false") continue;
      values[0] = "true";
    }
    try {
      option->add_result(values);
      option->run_callback();
    } catch (const CLI::ParseError& e) {
      throw CLI::ConfigError(where + e.what());
    }
  }
}

}  // namespace proxima::cli
