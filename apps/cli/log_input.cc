#include "log_input.h"

#include "number_checks.h"
#include "proxima/offline/vehicle_file.h"

namespace proxima::cli {

void AddVehicleOptions(CLI::App* app, LogInputArguments* args) {
  app->add_option("--vehicle", args->vehicle_file,
                  "Vehicle YAML (mass, drag, thrust model), e.g. from proxima calibrate")
      ->check(CLI::ExistingFile);
  app->add_option("--mass", args->mass, "Vehicle mass, overrides --vehicle [kg]")->check(kPositive);
}

VehicleSource VehicleSourceOf(const LogInputArguments& args) {
  return ReadVehicleSource(args.vehicle_file,
                           args.mass > 0.0 ? std::optional<double>(args.mass) : std::nullopt,
                           "--mass");
}

PreparedLog LoadLog(const LogInputArguments& args, bool need_thrust) {
  try {
    return PrepareFlightLog(args.path, VehicleSourceOf(args), need_thrust);
  } catch (const UnknownThrustError& e) {
    throw InputError(
        e.file(), e.line(), e.column(),
        e.rule() + (e.mass_would_help() ? " (--vehicle FILE.yaml with a thrust model, e.g. the "
                                          "output of proxima calibrate; --mass KG)"
                                        : " (--vehicle FILE.yaml with a thrust model, e.g. the "
                                          "output of proxima calibrate)"));
  }
}

}  // namespace proxima::cli
