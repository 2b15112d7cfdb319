#include "proxima/models/integrator_options.h"

#include <stdexcept>

namespace proxima {

IntegratorKind ParseIntegratorKind(const std::string& name) {
  if (name == IntegratorKindName(IntegratorKind::kGaussLegendre4)) {
    return IntegratorKind::kGaussLegendre4;
  }
  if (name == IntegratorKindName(IntegratorKind::kRk4)) return IntegratorKind::kRk4;
  throw std::invalid_argument("unknown integrator '" + name + "' (expected gl4 or rk4)");
}

std::string IntegratorKindName(IntegratorKind kind) {
  return kind == IntegratorKind::kRk4 ? "rk4" : "gl4";
}

bool IntegratorOptions::IsValid(std::string* error) const {
  if (steps_per_interval < 1) {
    *error = "steps_per_interval must be >= 1, got " + std::to_string(steps_per_interval);
    return false;
  }
  if (max_newton_iterations < 1) {
    *error = "max_newton_iterations must be >= 1, got " + std::to_string(max_newton_iterations);
    return false;
  }
  if (!(newton_tolerance > 0.0)) {
    *error = "newton_tolerance must be > 0, got " + std::to_string(newton_tolerance);
    return false;
  }
  return true;
}

}  // namespace proxima
