#include "proxima/models/thrust_model.h"

#include <cmath>

namespace proxima {

bool ThrustModel::IsValid(std::string* error) const {
  if (!(max_thrust > 0.0) || !std::isfinite(max_thrust)) {
    *error = "thrust model max_thrust must be > 0 N";
    return false;
  }
  if (!(curve >= 0.0 && curve <= 1.0)) {
    *error = "thrust model curve (THR_MDL_FAC) must be in [0, 1], got " +
             std::to_string(curve);
    return false;
  }
  if (!(reference_voltage >= 0.0)) {
    *error = "thrust model reference_voltage must be >= 0 V";
    return false;
  }
  return true;
}

}  // namespace proxima
