#include "proxima/models/proximity_effect.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "proxima/models/ceiling_thrust_gain.h"
#include "proxima/models/name_table.h"
#include "proxima/models/rotation.h"

namespace proxima {

namespace {

const NameTable<CeilingModel> kCeilingModelNames = {
    {"none", CeilingModel::kNone},
    {"momentum", CeilingModel::kMomentumTheory},
    {"stress", CeilingModel::kInvertedCheesemanBennett}};

}  // namespace

CeilingModel ParseCeilingModel(const std::string& name) {
  return ParseName(name, kCeilingModelNames, "ceiling model");
}

std::string CeilingModelName(CeilingModel model) { return NameOf(model, kCeilingModelNames); }

std::vector<std::string> CeilingModelNames() { return NamesOf(kCeilingModelNames); }

bool ProximityEffectOptions::IsValid(std::string* error) const {
  if (!(alpha >= 0.0) || !std::isfinite(alpha)) {
    *error = "ceiling alpha must be finite and >= 0, got " + std::to_string(alpha);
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

bool CeilingKnowledge::IsValid(std::string* error) const {
  if (!std::isfinite(height)) {
    *error = "the ceiling's height must be finite";
    return false;
  }
  if (!(rotor_radius > 0.0) || !(arm_length > 0.0)) {
    *error = "the ceiling prediction needs a rotor radius and an arm length > 0 m";
    return false;
  }
  return proximity.IsValid(error);
}

Eigen::Vector4d CeilingRelativeRotorGains(const CeilingKnowledge& ceiling, double z,
                                          const Eigen::Quaterniond& attitude) {
  const Eigen::Vector3d euler = EulerZyxFromQuaternion(attitude.normalized());
  const auto factors = CeilingRotorFactors(ceiling, z, euler.x(), euler.y());
  const Eigen::Vector4d gains(factors[0], factors[1], factors[2], factors[3]);
  return gains / gains.mean();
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
