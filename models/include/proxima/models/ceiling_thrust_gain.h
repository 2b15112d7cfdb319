#ifndef PROXIMA_MODELS_CEILING_THRUST_GAIN_H_
#define PROXIMA_MODELS_CEILING_THRUST_GAIN_H_

#include <array>
#include <cmath>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "proxima/models/proximity_effect.h"
#include "proxima/models/vehicle_parameters.h"

namespace proxima {

/// What a controller or an estimator knows of a ceiling above the vehicle:
/// where it is, its model (form, alpha, clamps; ProximityEffectOptions, of
/// which the ground effect is not used) and the rotors' layout, an X
/// quadrotor's (VehicleParameters' arm and rotor radius).
struct CeilingKnowledge {
  double height = 0.0;  ///< world z of the ceiling [m]
  ProximityEffectOptions proximity;
  double rotor_radius = 0.12;  ///< [m]
  double arm_length = 0.225;   ///< centre to rotor axis [m]

  bool IsValid(std::string* error) const;
};

/// Each rotor's k_c under the ceiling, in RotorGeometry's order, at the
/// centre height z [m] and the roll and pitch (ZYX Euler) [rad]: each
/// rotor's distance to the ceiling is the plant's (its plane at its arm's
/// end). Templated so that the NMPC's Jacobians run through the predicted
/// height and tilt.
template <typename T>
std::array<T, RotorGeometry::kNumRotors> CeilingRotorFactors(const CeilingKnowledge& ceiling,
                                                             const T& z, const T& roll,
                                                             const T& pitch) {
  using std::cos;
  using std::sin;
  const RotorGeometry geometry = RotorGeometry::QuadX(ceiling.arm_length);
  const T down = sin(pitch), side = cos(pitch) * sin(roll);  // rotor z per body x, y
  std::array<T, RotorGeometry::kNumRotors> factors;
  for (int i = 0; i < RotorGeometry::kNumRotors; ++i) {
    const T rotor_z = z - down * geometry.positions[i].x() + side * geometry.positions[i].y();
    const T s = (ceiling.height - rotor_z) / ceiling.rotor_radius;
    factors[i] = CeilingFactor(ceiling.proximity.ceiling_model, s, T(ceiling.proximity.alpha),
                               ceiling.proximity);
  }
  return factors;
}

/// The collective thrust's gain under the ceiling at fixed rotor speeds,
/// the mean of CeilingRotorFactors: the thrust along body z is the
/// free-air thrust times it (equal rotor thrusts: the attitude loop's
/// differences are small).
template <typename T>
T CeilingThrustGain(const CeilingKnowledge& ceiling, const T& z, const T& roll, const T& pitch) {
  T sum = T(0.0);
  for (const T& factor : CeilingRotorFactors(ceiling, z, roll, pitch)) sum += factor;
  return sum / double(RotorGeometry::kNumRotors);
}

/// CeilingThrustGain and its derivatives, in closed form: what the NMPC's
/// linearisation chains through at every node (a fifth of the cost of
/// pushing Jets through the template; equal to them to rounding).
struct CeilingGainWithGradient {
  double gain = 1.0;
  /// d gain / d(z, roll, pitch) [1/m, 1/rad, 1/rad]; zero where a rotor's
  /// distance is clamped, as the template's Jets are.
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
};
CeilingGainWithGradient CeilingThrustGainAndGradient(const CeilingKnowledge& ceiling, double z,
                                                     double roll, double pitch);

/// CeilingRotorFactors over their mean at the centre height z [m] and the
/// attitude: what a mixer divides by so that the ceiling's differences
/// between the rotors do not become a torque.
Eigen::Vector4d CeilingRelativeRotorGains(const CeilingKnowledge& ceiling, double z,
                                          const Eigen::Quaterniond& attitude);

}  // namespace proxima

#endif  // PROXIMA_MODELS_CEILING_THRUST_GAIN_H_
