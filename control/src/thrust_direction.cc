#include "proxima/control/thrust_direction.h"

#include <cmath>

#include <Eigen/Geometry>

namespace proxima {

Eigen::Vector2d TiltForThrustDirection(const Eigen::Vector3d& thrust_direction, double yaw) {
  // Rz(yaw) Ry(pitch) Rx(roll) e_z = b3  <=>  Ry(pitch) Rx(roll) e_z = c with
  // c = Rz(-yaw) b3 = [sin(pitch) cos(roll), -sin(roll), cos(pitch) cos(roll)].
  const Eigen::Vector3d c =
      Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * thrust_direction.normalized();
  const double roll = std::atan2(-c.y(), std::hypot(c.x(), c.z()));
  const double pitch = std::atan2(c.x(), c.z());
  return {roll, pitch};
}

}  // namespace proxima
