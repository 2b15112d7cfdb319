#ifndef PROXIMA_CONTROL_POSITION_REFERENCE_H_
#define PROXIMA_CONTROL_POSITION_REFERENCE_H_

#include <Eigen/Core>

namespace proxima {

/// A set-point of the outer loops (PID and NMPC): where to be, with
/// feed-forward velocity and acceleration, and the heading.
struct PositionReference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< feed-forward [m/s]
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< feed-forward [m/s^2]
  double yaw = 0.0;                                        ///< [rad]
};

}  // namespace proxima

#endif  // PROXIMA_CONTROL_POSITION_REFERENCE_H_
