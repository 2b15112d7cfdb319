#ifndef PROXIMA_MODELS_VEHICLE_PARAMETERS_H_
#define PROXIMA_MODELS_VEHICLE_PARAMETERS_H_

#include <array>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "proxima/models/rotor_drag.h"
#include "proxima/models/thrust_model.h"

namespace proxima {

/// Physical description of an X-layout quadrotor (defaults: DJI F450 class,
/// docs/design.md). Body frame forward-left-up.
struct VehicleParameters {
  double mass = 1.4;                             ///< [kg]
  double arm_length = 0.225;                     ///< centre to rotor axis [m]
  double rotor_radius = 0.12;                    ///< [m]
  Eigen::Vector3d inertia{0.014, 0.014, 0.026};  ///< diagonal of J [kg m^2]
  double thrust_coefficient = 1.12e-5;           ///< k_f: T = k_f w^2 [N/(rad/s)^2]
  double torque_to_thrust = 0.0152;              ///< k_m / k_f: drag torque per thrust [m]
  double max_rotor_thrust = 10.0;                ///< free-air thrust at full speed [N]
  double motor_time_constant = 0.02;             ///< first-order motor lag [s]
  double top_offset = 0.06;                      ///< vehicle top above the rotor plane [m]
  RotorDrag drag;                                ///< body-frame rotor drag
  /// Throttle-to-thrust map, for logs that have throttle but no thrust
  /// (unset until calibrated).
  ThrustModel thrust_model;

  /// Rotor speed that gives max_rotor_thrust in free air [rad/s].
  double MaxRotorSpeed() const;

  bool IsValid(std::string* error) const;
};

/// Rotor positions and spin directions of the X layout.
///
/// Rotor order: front-right, rear-left, front-left, rear-right (PX4's quad X).
/// A spin direction of +1 means the rotor's drag torque on the body is +z.
struct RotorGeometry {
  static constexpr int kNumRotors = 4;
  std::array<Eigen::Vector3d, kNumRotors> positions;  ///< body frame [m]
  std::array<double, kNumRotors> yaw_torque_sign;

  static RotorGeometry QuadX(double arm_length);
};

// Inline: the NMPC's proximity prediction builds it in every evaluation of
// the ceiling's factors, where a call cost 4 % of its step.
inline RotorGeometry RotorGeometry::QuadX(double arm_length) {
  const double a = arm_length / std::sqrt(2.0);
  RotorGeometry g;
  g.positions = {Eigen::Vector3d(a, -a, 0.0), Eigen::Vector3d(-a, a, 0.0),
                 Eigen::Vector3d(a, a, 0.0), Eigen::Vector3d(-a, -a, 0.0)};
  g.yaw_torque_sign = {1.0, 1.0, -1.0, -1.0};
  return g;
}

}  // namespace proxima

#endif  // PROXIMA_MODELS_VEHICLE_PARAMETERS_H_
