#ifndef PROXIMA_CALIBRATION_VEHICLE_CALIBRATION_H_
#define PROXIMA_CALIBRATION_VEHICLE_CALIBRATION_H_

#include <optional>
#include <string>
#include <vector>

#include "proxima/calibration/calibration.h"
#include "proxima/datasets/flight_log.h"
#include "proxima/models/vehicle_parameters.h"

namespace proxima {

/// Starts the options from what is known of the vehicle: the mass (when
/// known) as the mass's value, the drag, the thrust model (when set) as the
/// map's first guess, and the rotor radius, arm length and top offset the
/// ceiling model needs. Which parameters are fitted is left as it is.
void StartFromVehicle(const VehicleParameters& vehicle, std::optional<double> mass,
                      CalibrationOptions* options);

/// The hover-throttle shortcut as a result: T_max from the log's hover
/// throttle at the options' mass and curve, every other value as the
/// options hold it, nothing fitted (no uncertainty). nullopt if the log
/// never hovers.
std::optional<CalibrationResult> HoverShortcut(const FlightLog& log,
                                               const CalibrationOptions& options);

/// The vehicle with the calibrated values written in: mass, drag, T_max,
/// the curve and the options' reference voltage.
VehicleParameters CalibratedVehicle(VehicleParameters vehicle, const CalibrationResult& result,
                                    const CalibrationOptions& options);

/// One line per fitted parameter, "name = value +- sigma (1 sigma)", for a
/// calibrated vehicle file's comments.
std::vector<std::string> FittedParameterLines(const CalibrationResult& result,
                                              const CalibrationOptions& options);

}  // namespace proxima

#endif  // PROXIMA_CALIBRATION_VEHICLE_CALIBRATION_H_
