#include "proxima/models/vehicle_parameters.h"

#include <cmath>
#include <sstream>

#include "proxima/models/constants.h"

namespace proxima {
namespace {

bool RequirePositive(const char* name, double value, std::string* error) {
  if (value > 0.0 && std::isfinite(value)) return true;
  std::ostringstream message;
  message << "vehicle parameter " << name << " must be positive and finite, got " << value;
  *error = message.str();
  return false;
}

}  // namespace

double VehicleParameters::MaxRotorSpeed() const {
  return std::sqrt(max_rotor_thrust / thrust_coefficient);
}

bool VehicleParameters::IsValid(std::string* error) const {
  if (!RequirePositive("mass", mass, error) || !RequirePositive("arm_length", arm_length, error) ||
      !RequirePositive("rotor_radius", rotor_radius, error) ||
      !RequirePositive("inertia.x", inertia.x(), error) ||
      !RequirePositive("inertia.y", inertia.y(), error) ||
      !RequirePositive("inertia.z", inertia.z(), error) ||
      !RequirePositive("thrust_coefficient", thrust_coefficient, error) ||
      !RequirePositive("torque_to_thrust", torque_to_thrust, error) ||
      !RequirePositive("max_rotor_thrust", max_rotor_thrust, error) ||
      !RequirePositive("motor_time_constant", motor_time_constant, error)) {
    return false;
  }
  if (!(top_offset >= 0.0)) {
    *error = "vehicle parameter top_offset must be >= 0";
    return false;
  }
  if (!drag.IsValid(error)) return false;
  if (thrust_model.IsSet() && !thrust_model.IsValid(error)) return false;
  if (4.0 * max_rotor_thrust <= mass * kGravity) {
    std::ostringstream message;
    message << "vehicle cannot hover: 4 * max_rotor_thrust = " << 4.0 * max_rotor_thrust
            << " N <= m g = " << mass * kGravity << " N";
    *error = message.str();
    return false;
  }
  return true;
}

}  // namespace proxima
