#ifndef PROXIMA_MODELS_ROTATION_H_
#define PROXIMA_MODELS_ROTATION_H_

#include <Eigen/Geometry>

namespace proxima {

/// ZYX Euler angles [roll, pitch, yaw] of a body-to-world rotation, with
/// R = Rz(yaw) Ry(pitch) Rx(roll). Pitch is in [-pi/2, pi/2].
Eigen::Vector3d EulerZyxFromQuaternion(const Eigen::Quaterniond& q);

/// The body-to-world rotation of the ZYX Euler angles [roll, pitch, yaw].
Eigen::Quaterniond QuaternionFromEulerZyx(double roll, double pitch, double yaw);

/// Wraps an angle to (-pi, pi].
double WrapAngle(double angle);

}  // namespace proxima

#endif  // PROXIMA_MODELS_ROTATION_H_
