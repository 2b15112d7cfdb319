#include "yaml_config.h"

#include <memory>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace proxima::cli {
namespace {

std::string Where(const std::string& file, const YAML::Mark& mark) {
  return file + ":" + std::to_string(mark.line + 1) + ":" +
         std::to_string(mark.column + 1) + ": ";
}

}  // namespace

std::string YamlConfig::to_config(const CLI::App* app, bool default_also,
                                  bool /*write_description*/,
                                  std::string /*prefix*/) const {
  YAML::Emitter out;
  out << YAML::BeginMap;
  for (const CLI::Option* option : app->get_options()) {
    const std::string name = option->get_single_name();
    if (option->get_lnames().empty() || name == "help" || name == "config") {
      continue;
    }
    std::string value;
    if (option->count() > 0) {
      value = option->results().empty() ? "true" : option->results().back();
    } else if (default_also) {
      value = option->get_default_str();
    }
    if (!value.empty()) out << YAML::Key << name << YAML::Value << value;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::vector<CLI::ConfigItem> YamlConfig::from_config(std::istream& input) const {
  const CLI::Option* config_option = app_->get_config_ptr();
  const std::string file = config_option && !config_option->results().empty()
                               ? config_option->results().front()
                               : "config";
  YAML::Node root;
  try {
    root = YAML::Load(input);
  } catch (const YAML::Exception& e) {
    throw CLI::ConfigError(Where(file, e.mark) + e.msg);
  }
  std::vector<CLI::ConfigItem> parsed;
  if (root.IsNull()) return parsed;
  if (!root.IsMap()) {
    throw CLI::ConfigError(Where(file, root.Mark()) +
                           "a config file must be a map of option: value");
  }
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    const YAML::Node& value = entry.second;
    if (app_->get_option_no_throw("--" + key) == nullptr || key == "config") {
      throw CLI::ConfigError(Where(file, entry.first.Mark()) +
                             "unknown option '" + key + "' for '" +
                             app_->get_name() + "' (see --help)");
    }
    CLI::ConfigItem item;
    item.name = key;
    if (value.IsScalar()) {
      item.inputs.push_back(value.as<std::string>());
    } else if (value.IsSequence()) {
      for (const auto& element : value) {
        if (!element.IsScalar()) {
          throw CLI::ConfigError(Where(file, element.Mark()) +
                                 "list elements of '" + key +
                                 "' must be scalars");
        }
        item.inputs.push_back(element.as<std::string>());
      }
    } else {
      throw CLI::ConfigError(Where(file, value.Mark()) + "value of '" + key +
                             "' must be a scalar or a list");
    }
    parsed.push_back(std::move(item));
  }
  return parsed;
}

void AddYamlConfigOption(CLI::App* app) {
  app->set_config("--config", "", "Read options from a YAML file (flat map)");
  app->config_formatter(std::make_shared<YamlConfig>(app));
  app->allow_config_extras(CLI::config_extras_mode::error);
}

}  // namespace proxima::cli
