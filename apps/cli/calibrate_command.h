#ifndef PROXIMA_APPS_CLI_CALIBRATE_COMMAND_H_
#define PROXIMA_APPS_CLI_CALIBRATE_COMMAND_H_

#include "command.h"

namespace proxima::cli {

/// `proxima calibrate LOG... -o VEHICLE.yaml`: fits mass and thrust
/// parameters to logged flights with NLopt.
Command AddCalibrateCommand(CLI::App* app);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_CALIBRATE_COMMAND_H_
