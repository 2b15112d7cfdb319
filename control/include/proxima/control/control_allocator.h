#ifndef PROXIMA_CONTROL_CONTROL_ALLOCATOR_H_
#define PROXIMA_CONTROL_CONTROL_ALLOCATOR_H_

#include <Eigen/Core>

#include "proxima/models/vehicle_parameters.h"

namespace proxima {

/// Rotor commands for a demanded collective thrust and body torque.
struct Allocation {
  Eigen::Vector4d rotor_thrusts = Eigen::Vector4d::Zero();  ///< [N]
  Eigen::Vector4d rotor_speeds = Eigen::Vector4d::Zero();   ///< [rad/s]
  /// The demand could not be met within [0, max_rotor_thrust] per rotor and
  /// was reduced: roll/pitch torque first kept, then collective thrust, then
  /// yaw torque (attitude has priority, as in PX4's mixer).
  bool saturated = false;
};

/// The mixer of an X quadrotor: inverts [F; tau] = M T and maps rotor thrust
/// to speed with the free-air coefficient (it knows nothing of ceilings).
class ControlAllocator {
 public:
  /// Throws std::invalid_argument if the parameters are invalid.
  explicit ControlAllocator(const VehicleParameters& vehicle);

  /// Rotor thrusts and speeds for collective thrust [N] and body torque [N m].
  Allocation Allocate(double collective_thrust, const Eigen::Vector3d& torque) const;
  /// The same where each rotor gives `relative_gains[i]` times the thrust
  /// of the rotors' mean at its speed (near a ceiling, a rotor closer to it
  /// more): the speeds are set for thrust / gain, so the differences do not
  /// become a torque that tilts the vehicle further towards the ceiling.
  /// Speeds are clamped to the rotors' maximum (then `saturated`).
  Allocation Allocate(double collective_thrust, const Eigen::Vector3d& torque,
                      const Eigen::Vector4d& relative_gains) const;

  /// [F; tau] produced by the given rotor thrusts.
  Eigen::Vector4d Wrench(const Eigen::Vector4d& rotor_thrusts) const;

 private:
  VehicleParameters vehicle_;
  Eigen::Matrix4d effectiveness_;  // [F; tau] = effectiveness_ * T
  Eigen::Matrix4d inverse_;
};

}  // namespace proxima

#endif  // PROXIMA_CONTROL_CONTROL_ALLOCATOR_H_
