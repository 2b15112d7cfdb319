// libFuzzer target: the YAML inputs (a vehicle file, an estimator config, a
// command's config file applied to every subcommand) must never crash on
// any bytes; bad input is an InputError or a CLI::ConfigError that names the
// place, never another exception.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "proxima/datasets/input_error.h"
#include "proxima/offline/estimator_config.h"
#include "proxima/offline/vehicle_file.h"
#include "yaml_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    std::istringstream in(text);
    proxima::ParseVehicleYaml(in, "fuzz.yaml");
  } catch (const proxima::InputError&) {
  }
  try {
    std::istringstream in(text);
    proxima::EstimatorOptions options = proxima::DefaultEstimatorOptions();
    proxima::ParseEstimatorConfig(in, "fuzz.yaml", &options);
  } catch (const proxima::InputError&) {
  }
  CLI::App app;
  // The commands own the storage the options write into: keep them.
  const std::vector<proxima::cli::Command> commands = proxima::cli::AddCommands(&app);
  for (CLI::App* command : app.get_subcommands({})) {
    try {
      std::istringstream in(text);
      proxima::cli::ApplyYamlConfig(command, in, "fuzz.yaml",
                                    {{"estimator", [](const YAML::Node&, const std::string&) {}}});
    } catch (const CLI::ConfigError&) {
    }
  }
  return 0;
}
