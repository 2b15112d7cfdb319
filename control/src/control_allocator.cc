#include "proxima/control/control_allocator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace proxima {

ControlAllocator::ControlAllocator(const VehicleParameters& vehicle) : vehicle_(vehicle) {
  std::string error;
  if (!vehicle.IsValid(&error)) throw std::invalid_argument(error);
  const RotorGeometry geometry = RotorGeometry::QuadX(vehicle.arm_length);
  for (int i = 0; i < RotorGeometry::kNumRotors; ++i) {
    const Eigen::Vector3d& r = geometry.positions[i];
    effectiveness_(0, i) = 1.0;
    effectiveness_(1, i) = r.y();   // roll torque of +z thrust at r
    effectiveness_(2, i) = -r.x();  // pitch torque
    effectiveness_(3, i) = geometry.yaw_torque_sign[i] * vehicle.torque_to_thrust;
  }
  inverse_ = effectiveness_.inverse();
}

Eigen::Vector4d ControlAllocator::Wrench(const Eigen::Vector4d& rotor_thrusts) const {
  return effectiveness_ * rotor_thrusts;
}

Allocation ControlAllocator::Allocate(double collective_thrust,
                                      const Eigen::Vector3d& torque) const {
  const double t_max = vehicle_.max_rotor_thrust;
  Eigen::Vector4d collective = inverse_.col(0) * collective_thrust;
  Eigen::Vector4d roll_pitch = inverse_.col(1) * torque.x() + inverse_.col(2) * torque.y();
  const Eigen::Vector4d yaw = inverse_.col(3) * torque.z();
  Allocation out;

  // 1. Roll and pitch alone must fit in the thrust range.
  const double spread = roll_pitch.maxCoeff() - roll_pitch.minCoeff();
  if (spread > t_max) {
    roll_pitch *= t_max / spread;
    out.saturated = true;
  }
  // 2. Shift the collective (equal on all rotors) so roll/pitch fit.
  const double per_rotor = collective[0];
  const double shifted =
      std::clamp(per_rotor, -roll_pitch.minCoeff(), t_max - roll_pitch.maxCoeff());
  if (shifted != per_rotor) {
    collective.setConstant(shifted);
    out.saturated = true;
  }
  // 3. Keep as much yaw torque as still fits.
  const Eigen::Vector4d base = collective + roll_pitch;
  double yaw_scale = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (yaw[i] > 0.0) yaw_scale = std::min(yaw_scale, (t_max - base[i]) / yaw[i]);
    if (yaw[i] < 0.0) yaw_scale = std::min(yaw_scale, -base[i] / yaw[i]);
  }
  yaw_scale = std::max(yaw_scale, 0.0);
  if (yaw_scale < 1.0) out.saturated = true;

  out.rotor_thrusts = (base + yaw_scale * yaw).cwiseMax(0.0).cwiseMin(t_max);
  out.rotor_speeds = (out.rotor_thrusts / vehicle_.thrust_coefficient).cwiseSqrt();
  return out;
}

Allocation ControlAllocator::Allocate(double collective_thrust, const Eigen::Vector3d& torque,
                                      const Eigen::Vector4d& relative_gains) const {
  Allocation out = Allocate(collective_thrust, torque);
  const double max_speed = vehicle_.MaxRotorSpeed();
  for (int i = 0; i < 4; ++i) {
    const double speed =
        std::sqrt(out.rotor_thrusts[i] / (vehicle_.thrust_coefficient * relative_gains[i]));
    out.saturated = out.saturated || speed > max_speed;
    out.rotor_speeds[i] = std::min(speed, max_speed);
  }
  return out;
}

}  // namespace proxima
