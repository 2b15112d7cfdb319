#include "proxima/models/thrust_model.h"

#include <cmath>

namespace proxima {

bool ThrustModel::IsValid(std::string* error) const {
  if (!(max_thrust > 0.0) || !std::isfinite(max_thrust)) {
    *error = "thrust model max_thrust must be > 0 N";
    return false;
  }
  if (!(curve >= 0.0 && curve <= 1.0)) {
    *error = "thrust model curve (THR_MDL_FAC) must be in [0, 1], got " + std::to_string(curve);
    return false;
  }
  if (!(reference_voltage >= 0.0)) {
    *error = "thrust model reference_voltage must be >= 0 V";
    return false;
  }
  return true;
}

double ThrustModel::Throttle(double thrust, double voltage) const {
  double normalised = thrust / max_thrust;
  if (reference_voltage > 0.0 && voltage > 0.0) {
    const double ratio = voltage / reference_voltage;
    normalised /= ratio * ratio;
  }
  // Root of f u^2 + (1 - f) u - normalised = 0 that is >= 0 for thrust >= 0.
  if (curve < 1e-12) return normalised;
  const double b = 1.0 - curve;
  return (-b + std::sqrt(b * b + 4.0 * curve * normalised)) / (2.0 * curve);
}

}  // namespace proxima
