#include "proxima/models/integrators.h"

namespace proxima {

bool IntegratorOptions::IsValid(std::string* error) const {
  if (steps_per_interval < 1) {
    *error = "steps_per_interval must be >= 1, got " +
             std::to_string(steps_per_interval);
    return false;
  }
  if (max_newton_iterations < 1) {
    *error = "max_newton_iterations must be >= 1, got " +
             std::to_string(max_newton_iterations);
    return false;
  }
  if (!(newton_tolerance > 0.0)) {
    *error = "newton_tolerance must be > 0, got " +
             std::to_string(newton_tolerance);
    return false;
  }
  return true;
}

}  // namespace proxima
