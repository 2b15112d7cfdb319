#ifndef PROXIMA_CONTROL_ATTITUDE_CONTROLLER_H_
#define PROXIMA_CONTROL_ATTITUDE_CONTROLLER_H_

#include <string>

#include <Eigen/Geometry>

namespace proxima {

/// Gains of the attitude loop (the paper's second stage; PX4-like cascade).
struct AttitudeControllerOptions {
  Eigen::Vector3d attitude_p{6.5, 6.5, 2.8};  ///< rate set-point per error [1/s]
  Eigen::Vector3d rate_p{18.0, 18.0, 8.0};    ///< angular accel. per rate error [1/s]
  Eigen::Vector3d rate_i{10.0, 10.0, 3.0};    ///< [1/s^2]
  Eigen::Vector3d rate_d{0.1, 0.1, 0.0};      ///< [-]
  Eigen::Vector3d max_rate{3.8, 3.8, 3.5};    ///< rate set-point limit [rad/s]
  /// Limit of the integral term as an angular acceleration [rad/s^2].
  double integral_limit = 5.0;

  bool IsValid(std::string* error) const;
};

/// P on attitude -> body-rate set-point, PID on body rates -> torque, with
/// gyroscopic feed-forward. Gains act on angular acceleration and are
/// scaled by the inertia, so they carry across vehicles.
class AttitudeController {
 public:
  /// Throws std::invalid_argument if the options are invalid.
  AttitudeController(AttitudeControllerOptions options, const Eigen::Vector3d& inertia);

  /// Body torque [N m] that drives `attitude` (body to world) to `desired`.
  Eigen::Vector3d Update(const Eigen::Quaterniond& desired, const Eigen::Quaterniond& attitude,
                         const Eigen::Vector3d& body_rates, double dt);

  void Reset();

 private:
  AttitudeControllerOptions options_;
  Eigen::Vector3d inertia_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_rates_ = Eigen::Vector3d::Zero();
  bool has_previous_ = false;
};

}  // namespace proxima

#endif  // PROXIMA_CONTROL_ATTITUDE_CONTROLLER_H_
