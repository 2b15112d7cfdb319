#ifndef PROXIMA_CONTROL_POSITION_PID_H_
#define PROXIMA_CONTROL_POSITION_PID_H_

#include <string>

#include <Eigen/Core>

#include "proxima/control/position_reference.h"
#include "proxima/control/thrust_direction.h"

namespace proxima {

/// Gains and limits of the cascaded position controller. Defaults are PX4's
/// multicopter position controller (MPC_*_P, MPC_*_VEL_*_ACC, tilt and
/// velocity limits); thrust limits are in newtons.
struct PositionPidOptions {
  double xy_position_p = 0.95;     ///< MPC_XY_P [1/s]
  double z_position_p = 1.0;       ///< MPC_Z_P [1/s]
  double xy_velocity_p = 1.8;      ///< MPC_XY_VEL_P_ACC [1/s]
  double xy_velocity_i = 0.4;      ///< MPC_XY_VEL_I_ACC [1/s^2]
  double xy_velocity_d = 0.2;      ///< MPC_XY_VEL_D_ACC [-]
  double z_velocity_p = 4.0;       ///< MPC_Z_VEL_P_ACC [1/s]
  double z_velocity_i = 2.0;       ///< MPC_Z_VEL_I_ACC [1/s^2]
  double z_velocity_d = 0.0;       ///< MPC_Z_VEL_D_ACC [-]
  double max_xy_velocity = 12.0;   ///< MPC_XY_VEL_MAX [m/s]
  double max_up_velocity = 3.0;    ///< MPC_Z_VEL_MAX_UP [m/s]
  double max_down_velocity = 1.5;  ///< MPC_Z_VEL_MAX_DN [m/s]
  double max_tilt = 0.785;         ///< MPC_TILTMAX_AIR [rad]
  double derivative_cutoff = 5.0;  ///< low-pass on the D term, MPC_VELD_LP [Hz]
  double min_thrust = 2.0;         ///< collective thrust limits [N]
  double max_thrust = 40.0;

  bool IsValid(std::string* error) const;
};

/// The PID baseline of the paper: P on position -> velocity set-point, PID on
/// velocity -> acceleration set-point, then thrust and attitude set-points
/// u = [thrust, roll, pitch, yaw] for the attitude loop, as PX4 does. The
/// integral stops growing while the thrust or tilt limit is active.
class PositionPid {
 public:
  /// Throws std::invalid_argument if the options or the mass are invalid.
  PositionPid(PositionPidOptions options, double mass);

  /// Set-point u = [thrust N, roll, pitch, yaw rad] for the measured
  /// position and velocity (world, z up), dt [s] since the last call.
  Eigen::Vector4d Update(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                         const PositionReference& reference, double dt);

  void Reset();

 private:
  PositionPidOptions options_;
  double mass_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d filtered_acceleration_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_velocity_ = Eigen::Vector3d::Zero();
  bool has_previous_ = false;
};

}  // namespace proxima

#endif  // PROXIMA_CONTROL_POSITION_PID_H_
