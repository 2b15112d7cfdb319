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

using Array4 = Eigen::Array<double, RotorGeometry::kNumRotors, 1>;

// k_c(s) of `model` and dk_c/ds at each rotor's s = d / R, clamped as
// CeilingFactor clamps (a zero slope there); the four rotors at once.
void CeilingFactorsAndSlopes(CeilingModel model, const Array4& s, double alpha,
                             const ProximityEffectOptions& options, Array4* factors,
                             Array4* slopes) {
  switch (model) {
    case CeilingModel::kNone:
      break;
    case CeilingModel::kMomentumTheory: {
      // k = 1/2 + 1/2 sqrt(1 + q), q = alpha / (8 s^2): dk/ds = -q / (2 s sqrt(1 + q)).
      const auto free = s > options.min_ceiling_ratio;
      const Array4 c = free.select(s, options.min_ceiling_ratio);
      const Array4 q = alpha / (8.0 * c * c);
      const Array4 root = (1.0 + q).sqrt();
      *factors = 0.5 + 0.5 * root;
      *slopes = free.select(-q / (2.0 * c * root), 0.0);
      return;
    }
    case CeilingModel::kInvertedCheesemanBennett: {
      // k = 1 / (1 - q^2), q = 1 / (4 s): dk/ds = -2 q^2 k^2 / s.
      const auto free = s > options.min_stress_ratio;
      const Array4 c = free.select(s, options.min_stress_ratio);
      const Array4 q = 1.0 / (4.0 * c);
      *factors = 1.0 / (1.0 - q * q);
      *slopes = free.select(-2.0 * q * q * factors->square() / c, 0.0);
      return;
    }
  }
  factors->setOnes();
  slopes->setZero();
}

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

CeilingGainWithGradient CeilingThrustGainAndGradient(const CeilingKnowledge& ceiling, double z,
                                                     double roll, double pitch) {
  const RotorGeometry geometry = RotorGeometry::QuadX(ceiling.arm_length);
  Array4 x, y;
  for (int i = 0; i < RotorGeometry::kNumRotors; ++i) {
    x[i] = geometry.positions[i].x();
    y[i] = geometry.positions[i].y();
  }
  const double sin_pitch = std::sin(pitch), cos_pitch = std::cos(pitch);
  const double sin_roll = std::sin(roll), cos_roll = std::cos(roll);
  const double down = sin_pitch, side = cos_pitch * sin_roll;  // as CeilingRotorFactors
  const Array4 rotor_z = z - down * x + side * y;
  Array4 factors, slopes;
  CeilingFactorsAndSlopes(ceiling.proximity.ceiling_model,
                          (ceiling.height - rotor_z) / ceiling.rotor_radius,
                          ceiling.proximity.alpha, ceiling.proximity, &factors, &slopes);
  // s falls as a rotor rises, ds = -d(rotor_z) / R, with d(rotor_z) / d(z,
  // roll, pitch) = (1, cos(pitch) cos(roll) y, -cos(pitch) x - sin(pitch) sin(roll) y).
  const double per_rotor = 1.0 / (RotorGeometry::kNumRotors * ceiling.rotor_radius);
  const double slope_x = (slopes * x).sum(), slope_y = (slopes * y).sum();
  CeilingGainWithGradient result;
  result.gain = factors.mean();
  result.gradient =
      -per_rotor * Eigen::Vector3d(slopes.sum(), cos_pitch * cos_roll * slope_y,
                                   -cos_pitch * slope_x - sin_pitch * sin_roll * slope_y);
  return result;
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
