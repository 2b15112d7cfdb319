#ifndef PROXIMA_APPS_CLI_FLIGHT_OPTIONS_H_
#define PROXIMA_APPS_CLI_FLIGHT_OPTIONS_H_

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "proxima/closed_loop/simulation.h"

namespace proxima::cli {

/// The options of a simulated ceiling flight that `simulate` and
/// `experiment ceiling` share: vehicle, ceiling model, flight profile,
/// sensors, rates and the NMPC's settings.
struct FlightArguments {
  SimulationOptions options;
  std::string ceiling_model = "momentum";
  std::string vehicle_file;
  double mass = 0.0;
  bool no_ground_effect = false;
  std::string nominal_input = "equilibrium";
  std::string r_order = "paper";
  double nmpc_clearance = -1.0;  // < 0: no soft height bound
  std::string nmpc_force = "constant";
  std::string estimator_config;  // the Force-NMPC's MHE, e.g. a tuned config
};

/// Registers the shared options on a subcommand, bound to *args (which must
/// outlive the parse).
void AddFlightOptions(CLI::App* app, FlightArguments* args);

/// Controller names (already checked by the option) as kinds.
std::vector<ControllerKind> ParseControllers(const std::vector<std::string>& names);

/// The simulation options once the command line and config are parsed:
/// vehicle file and mass applied, names resolved, the NMPC's dt set to the
/// control period and its soft height bound to the clearance asked for,
/// the Force-NMPC's MHE the fast preset for the vehicle's mass with the
/// --estimator-config file's `estimator:` section on top. The caller
/// validates the result. Throws InputError for a bad vehicle or
/// estimator config file and std::invalid_argument for a bad name.
SimulationOptions ResolveFlightOptions(const FlightArguments& args);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_FLIGHT_OPTIONS_H_
