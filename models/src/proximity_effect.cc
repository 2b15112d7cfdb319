#include "proxima/models/proximity_effect.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace proxima {

CeilingModel ParseCeilingModel(const std::string& name) {
  if (name == "none") return CeilingModel::kNone;
  if (name == "momentum") return CeilingModel::kMomentumTheory;
  if (name == "stress") return CeilingModel::kInvertedCheesemanBennett;
  throw std::invalid_argument("unknown ceiling model '" + name +
                              "' (expected none, momentum or stress)");
}

std::string CeilingModelName(CeilingModel model) {
  switch (model) {
    case CeilingModel::kNone:
      return "none";
    case CeilingModel::kMomentumTheory:
      return "momentum";
    case CeilingModel::kInvertedCheesemanBennett:
      return "stress";
  }
  return "unknown";
}

bool ProximityEffectOptions::IsValid(std::string* error) const {
  if (!(alpha >= 0.0) || !std::isfinite(alpha)) {
    *error = "ceiling alpha must be finite and >= 0, got " +
             std::to_string(alpha);
    return false;
  }
  if (!(min_ceiling_ratio > 0.0)) {
    *error = "min_ceiling_ratio must be > 0";
    return false;
  }
  if (!(min_stress_ratio > 0.25)) {
    *error = "min_stress_ratio must be > 0.25 (the stress model's pole), got " +
             std::to_string(min_stress_ratio);
    return false;
  }
  if (!(min_ground_ratio > 0.25)) {
    *error = "min_ground_ratio must be > 0.25 (the ground model's pole), got " +
             std::to_string(min_ground_ratio);
    return false;
  }
  return true;
}

double CeilingThrustFactor(double distance, double rotor_radius,
                           const ProximityEffectOptions& options) {
  return CeilingFactor(options.ceiling_model, distance / rotor_radius, options.alpha, options);
}

double GroundThrustFactor(double height, double rotor_radius,
                          const ProximityEffectOptions& options) {
  if (!options.ground_effect) return 1.0;
  const double z = std::max(height / rotor_radius, options.min_ground_ratio);
  const double q = 1.0 / (4.0 * z);
  return 1.0 / (1.0 - q * q);
}

}  // namespace proxima
