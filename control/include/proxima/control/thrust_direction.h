#ifndef PROXIMA_CONTROL_THRUST_DIRECTION_H_
#define PROXIMA_CONTROL_THRUST_DIRECTION_H_

#include <Eigen/Core>

namespace proxima {

/// Roll and pitch [rad] of the attitude whose body z axis is `thrust_direction`
/// (world, need not be unit) at heading `yaw`: how the PID and the NMPC turn
/// a thrust vector into attitude set-points.
Eigen::Vector2d TiltForThrustDirection(const Eigen::Vector3d& thrust_direction, double yaw);

}  // namespace proxima

#endif  // PROXIMA_CONTROL_THRUST_DIRECTION_H_
