#include "proxima/calibration/vehicle_calibration.h"

#include <cstdio>

namespace proxima {

void StartFromVehicle(const VehicleParameters& vehicle, std::optional<double> mass,
                      CalibrationOptions* options) {
  CalibrationOptions& o = *options;
  if (mass) o[CalibrationParameter::kMass].value = *mass;
  o[CalibrationParameter::kDragHorizontal].value = vehicle.drag.horizontal;
  o[CalibrationParameter::kDragVertical].value = vehicle.drag.vertical;
  if (vehicle.thrust_model.IsSet()) {
    o[CalibrationParameter::kMaxThrust].value = vehicle.thrust_model.max_thrust;
    o[CalibrationParameter::kThrustCurve].value = vehicle.thrust_model.curve;
  }
  o.rotor_radius = vehicle.rotor_radius;
  o.top_offset = vehicle.top_offset;
  o.arm_length = vehicle.arm_length;
}

std::optional<CalibrationResult> HoverShortcut(const FlightLog& log,
                                               const CalibrationOptions& options) {
  const double curve = options[CalibrationParameter::kThrustCurve].value;
  const std::optional<double> hover = HoverThrottle(log, curve);
  const double mass = options[CalibrationParameter::kMass].value;
  if (!hover || !(mass > 0.0)) return std::nullopt;
  CalibrationResult result;
  result.status = CalibrationStatus::kConverged;
  result.message = "T_max from the hover throttle alone, nothing fitted";
  for (int i = 0; i < kNumCalibrationParameters; ++i)
    result.values[i] = options.parameters[i].value;
  result.values[static_cast<int>(CalibrationParameter::kMaxThrust)] =
      MaxThrustFromHover(*hover, mass, curve);
  return result;
}

VehicleParameters CalibratedVehicle(VehicleParameters vehicle, const CalibrationResult& result,
                                    const CalibrationOptions& options) {
  vehicle.mass = result.value(CalibrationParameter::kMass);
  vehicle.drag = {result.value(CalibrationParameter::kDragHorizontal),
                  result.value(CalibrationParameter::kDragVertical)};
  vehicle.thrust_model.max_thrust = result.value(CalibrationParameter::kMaxThrust);
  vehicle.thrust_model.curve = result.value(CalibrationParameter::kThrustCurve);
  vehicle.thrust_model.reference_voltage = options.reference_voltage;
  return vehicle;
}

std::vector<std::string> FittedParameterLines(const CalibrationResult& result,
                                              const CalibrationOptions& options) {
  std::vector<std::string> lines;
  for (int i = 0; i < kNumCalibrationParameters; ++i) {
    const auto p = static_cast<CalibrationParameter>(i);
    if (!options[p].fit) continue;
    char line[128];
    std::snprintf(line, sizeof(line), "%s = %.6g +- %.3g (1 sigma)",
                  CalibrationParameterName(p).c_str(), result.value(p), result.sigma(p));
    lines.push_back(line);
  }
  return lines;
}

}  // namespace proxima
