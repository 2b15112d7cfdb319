#ifndef PROXIMA_APPS_CLI_LOG_INPUT_H_
#define PROXIMA_APPS_CLI_LOG_INPUT_H_

#include <string>

#include <CLI/CLI.hpp>

#include "proxima/offline/log_preparation.h"

namespace proxima::cli {

/// A flight log named on the command line with the vehicle it flew.
struct LogInputArguments {
  std::string path;
  std::string vehicle_file;
  double mass = 0.0;
};

/// Adds `--vehicle FILE.yaml` and `--mass KG` to a command.
void AddVehicleOptions(CLI::App* app, LogInputArguments* args);

/// The vehicle file (read) and mass of the command line.
VehicleSource VehicleSourceOf(const LogInputArguments& args);

/// PrepareFlightLog with the vehicle file and mass of the command line; a
/// log without newtons is told which options give them.
PreparedLog LoadLog(const LogInputArguments& args, bool need_thrust);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_LOG_INPUT_H_
