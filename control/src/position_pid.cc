#include "proxima/control/position_pid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "proxima/models/constants.h"

namespace proxima {

bool PositionPidOptions::IsValid(std::string* error) const {
  const double positive[] = {xy_position_p,     z_position_p,    xy_velocity_p,     z_velocity_p,
                             max_xy_velocity,   max_up_velocity, max_down_velocity, max_tilt,
                             derivative_cutoff, max_thrust};
  for (double v : positive) {
    if (!(v > 0.0)) {
      *error =
          "position PID gains, velocity limits, max_tilt, "
          "derivative_cutoff and max_thrust must be > 0";
      return false;
    }
  }
  if (!(xy_velocity_i >= 0.0) || !(z_velocity_i >= 0.0) || !(xy_velocity_d >= 0.0) ||
      !(z_velocity_d >= 0.0)) {
    *error = "position PID integral and derivative gains must be >= 0";
    return false;
  }
  if (!(min_thrust >= 0.0 && min_thrust < max_thrust)) {
    *error = "position PID needs 0 <= min_thrust < max_thrust";
    return false;
  }
  if (!(max_tilt < M_PI / 2.0)) {
    *error = "position PID max_tilt must be below pi/2";
    return false;
  }
  return true;
}

PositionPid::PositionPid(PositionPidOptions options, double mass) : options_(options), mass_(mass) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  if (!(mass > 0.0)) {
    throw std::invalid_argument("position PID mass must be > 0, got " + std::to_string(mass));
  }
}

void PositionPid::Reset() {
  integral_.setZero();
  filtered_acceleration_.setZero();
  has_previous_ = false;
}

Eigen::Vector4d PositionPid::Update(const Eigen::Vector3d& position,
                                    const Eigen::Vector3d& velocity,
                                    const PositionReference& reference, double dt) {
  const PositionPidOptions& o = options_;
  const Eigen::Vector3d position_p(o.xy_position_p, o.xy_position_p, o.z_position_p);
  const Eigen::Vector3d velocity_p(o.xy_velocity_p, o.xy_velocity_p, o.z_velocity_p);
  const Eigen::Vector3d velocity_i(o.xy_velocity_i, o.xy_velocity_i, o.z_velocity_i);
  const Eigen::Vector3d velocity_d(o.xy_velocity_d, o.xy_velocity_d, o.z_velocity_d);

  Eigen::Vector3d velocity_setpoint =
      reference.velocity + position_p.cwiseProduct(reference.position - position);
  const double xy_speed = velocity_setpoint.head<2>().norm();
  if (xy_speed > o.max_xy_velocity) {
    velocity_setpoint.head<2>() *= o.max_xy_velocity / xy_speed;
  }
  velocity_setpoint.z() =
      std::clamp(velocity_setpoint.z(), -o.max_down_velocity, o.max_up_velocity);

  // Low-passed derivative of the measured velocity (PX4: MPC_VELD_LP).
  if (has_previous_ && dt > 0.0) {
    const double a = dt / (dt + 1.0 / (2.0 * M_PI * o.derivative_cutoff));
    filtered_acceleration_ += a * ((velocity - previous_velocity_) / dt - filtered_acceleration_);
  }
  previous_velocity_ = velocity;
  has_previous_ = true;

  const Eigen::Vector3d velocity_error = velocity_setpoint - velocity;
  const Eigen::Vector3d acceleration = reference.acceleration +
                                       velocity_p.cwiseProduct(velocity_error) + integral_ -
                                       velocity_d.cwiseProduct(filtered_acceleration_);

  // Thrust vector, tilt-limited, then collective thrust within its limits.
  Eigen::Vector3d thrust_vector = mass_ * (acceleration + Eigen::Vector3d(0, 0, kGravity));
  thrust_vector.z() = std::max(thrust_vector.z(), 1e-3 * mass_ * kGravity);
  bool limited = false;
  const double max_horizontal = thrust_vector.z() * std::tan(o.max_tilt);
  const double horizontal = thrust_vector.head<2>().norm();
  if (horizontal > max_horizontal) {
    thrust_vector.head<2>() *= max_horizontal / horizontal;
    limited = true;
  }
  const double wanted = thrust_vector.norm();
  const double thrust = std::clamp(wanted, o.min_thrust, o.max_thrust);
  limited = limited || thrust != wanted;

  // Conditional integration: no wind-up against a limit.
  if (!limited) integral_ += dt * velocity_i.cwiseProduct(velocity_error);

  const Eigen::Vector2d tilt = TiltForThrustDirection(thrust_vector, reference.yaw);
  return {thrust, tilt[0], tilt[1], reference.yaw};
}

}  // namespace proxima
