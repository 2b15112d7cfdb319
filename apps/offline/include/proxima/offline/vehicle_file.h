#ifndef PROXIMA_OFFLINE_VEHICLE_FILE_H_
#define PROXIMA_OFFLINE_VEHICLE_FILE_H_

#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "proxima/models/vehicle_parameters.h"
#include "proxima/offline/log_preparation.h"

namespace proxima {

/// Reads a vehicle YAML: a flat map whose keys are VehicleParameters fields
/// (mass, arm_length, rotor_radius, inertia: [x, y, z], thrust_coefficient,
/// torque_to_thrust, max_rotor_thrust, motor_time_constant, top_offset,
/// drag_horizontal, drag_vertical (RotorDrag; an older file's linear_drag
/// sets both), and the throttle map throttle_max_thrust, throttle_curve,
/// throttle_reference_voltage); absent keys keep their defaults. Throws InputError
/// naming the file, line and column of an unknown key, a non-number, or a
/// value that breaks VehicleParameters::IsValid.
VehicleParameters ReadVehicleFile(const std::string& path, VehicleParameters defaults = {});
/// The same from a stream; `source` names it in errors.
VehicleParameters ParseVehicleYaml(std::istream& input, const std::string& source,
                                   VehicleParameters defaults = {});

/// What a front end knows of a log's vehicle: a vehicle file (read, named
/// as its origin; none when the path is empty) and a mass that overrides it
/// (none when unset; `mass_origin` names where it came from).
VehicleSource ReadVehicleSource(const std::string& vehicle_file, std::optional<double> mass,
                                const std::string& mass_origin);

/// Writes every key ReadVehicleFile() reads, after `comments` as # lines.
/// Throws std::runtime_error naming the path if it cannot be written.
void WriteVehicleFile(const std::string& path, const VehicleParameters& vehicle,
                      const std::vector<std::string>& comments = {});

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_VEHICLE_FILE_H_
