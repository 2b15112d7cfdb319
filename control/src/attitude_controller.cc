#include "proxima/control/attitude_controller.h"

#include <stdexcept>

namespace proxima {

bool AttitudeControllerOptions::IsValid(std::string* error) const {
  if ((attitude_p.array() <= 0.0).any() || (rate_p.array() <= 0.0).any() ||
      (rate_i.array() < 0.0).any() || (rate_d.array() < 0.0).any() ||
      (max_rate.array() <= 0.0).any() || !(integral_limit >= 0.0)) {
    *error =
        "attitude gains: attitude_p, rate_p and max_rate must be > 0, rate_i, "
        "rate_d and integral_limit >= 0";
    return false;
  }
  return true;
}

AttitudeController::AttitudeController(AttitudeControllerOptions options,
                                       const Eigen::Vector3d& inertia)
    : options_(options), inertia_(inertia) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

void AttitudeController::Reset() {
  integral_.setZero();
  has_previous_ = false;
}

Eigen::Vector3d AttitudeController::Update(const Eigen::Quaterniond& desired,
                                           const Eigen::Quaterniond& attitude,
                                           const Eigen::Vector3d& body_rates, double dt) {
  // Error rotation in the body frame, taken the short way round.
  Eigen::Quaterniond error = attitude.conjugate() * desired;
  if (error.w() < 0.0) error.coeffs() *= -1.0;
  const Eigen::Vector3d rate_setpoint = (2.0 * options_.attitude_p.cwiseProduct(error.vec()))
                                            .cwiseMax(-options_.max_rate)
                                            .cwiseMin(options_.max_rate);
  const Eigen::Vector3d rate_error = rate_setpoint - body_rates;
  integral_ = (integral_ + dt * options_.rate_i.cwiseProduct(rate_error))
                  .cwiseMax(-options_.integral_limit)
                  .cwiseMin(options_.integral_limit);
  Eigen::Vector3d rate_derivative = Eigen::Vector3d::Zero();
  if (has_previous_ && dt > 0.0) {
    rate_derivative = (body_rates - previous_rates_) / dt;
  }
  previous_rates_ = body_rates;
  has_previous_ = true;
  const Eigen::Vector3d angular_acceleration = options_.rate_p.cwiseProduct(rate_error) +
                                               integral_ -
                                               options_.rate_d.cwiseProduct(rate_derivative);
  return inertia_.cwiseProduct(angular_acceleration) +
         body_rates.cross(inertia_.cwiseProduct(body_rates));
}

}  // namespace proxima
