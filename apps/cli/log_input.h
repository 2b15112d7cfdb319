#ifndef PROXIMA_APPS_CLI_LOG_INPUT_H_
#define PROXIMA_APPS_CLI_LOG_INPUT_H_

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "proxima/datasets/flight_log.h"
#include "proxima/models/vehicle_parameters.h"

namespace proxima::cli {

/// A flight log named on the command line with the vehicle it flew.
struct LogInputArguments {
  std::string path;
  std::string vehicle_file;
  double mass = 0.0;
};

/// True if the file starts with the ULog magic bytes.
bool IsULogFile(const std::string& path);

/// Adds `--vehicle FILE.yaml` and `--mass KG` to a command.
void AddVehicleOptions(CLI::App* app, LogInputArguments* args);

/// A log in the v1 schema, with the vehicle and mass that go with it.
struct LoadedLog {
  FlightLog log;
  VehicleParameters vehicle;  ///< from --vehicle, else the defaults
  bool vehicle_given = false;
  std::optional<double> mass;  ///< --mass, else --vehicle, else the log's
  std::string mass_source;
  /// What was done to read it (ULog conversion, thrust source), one line each.
  std::vector<std::string> notes;
};

/// Reads a v1 CSV or a PX4 ULog (recognised by its magic bytes, converted
/// to the v1 schema). With `need_thrust`, a log with only `throttle` gets
/// `thrust` from the vehicle's thrust model, else, for a ULog with a known
/// mass, from its hover throttle (F = m g u / u_hover, linear as PX4's
/// THR_MDL_FAC linearises it), else it fails naming what to give. Without
/// it, thrust is added when one of those is available. Throws LogFormatError,
/// ULogFormatError or InputFileError naming the file.
LoadedLog LoadLog(const LogInputArguments& args, bool need_thrust);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_LOG_INPUT_H_
