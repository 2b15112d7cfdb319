#ifndef PROXIMA_APPS_CLI_CALIBRATE_OPTIONS_H_
#define PROXIMA_APPS_CLI_CALIBRATE_OPTIONS_H_

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "proxima/offline/log_file_calibration.h"

namespace proxima::cli {

/// The fit's options of `calibrate` and `batch calibrate`, as parsed.
struct CalibrateOptionArguments {
  std::vector<std::string> fit = {"max_thrust", "thrust_curve"};
  std::vector<std::string> fixes, priors, bounds;
  std::string objective = "output-error";
  std::string algorithm = "slsqp";
  bool hover_shortcut = false;
  bool force_write = false;
  CalibrationOptions options;
  PlausibilityLimits limits;
};

/// Adds --fit, --fix, --prior, --bounds, --objective, --algorithm, --global,
/// --force-write, --hover-shortcut, the fit's settings (--segment ...) and the --max-* limits.
void AddCalibrateOptions(CLI::App* app, CalibrateOptionArguments* args);

/// The job's options, without the vehicle and payloads (the caller's);
/// names and NAME=VALUE assignments parsed (CLI::ValidationError naming
/// the option).
LogFileCalibrationOptions CalibrationJobOptions(const CalibrateOptionArguments& args);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_CALIBRATE_OPTIONS_H_
