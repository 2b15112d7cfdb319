#ifndef PROXIMA_MODELS_STATE_LAYOUT_H_
#define PROXIMA_MODELS_STATE_LAYOUT_H_

namespace proxima {

/// Indices into the augmented state x = [p, v, F] (world frame, z up, SI).
namespace state {
inline constexpr int kPx = 0;  ///< position [m]
inline constexpr int kPy = 1;
inline constexpr int kPz = 2;
inline constexpr int kVx = 3;  ///< velocity [m/s]
inline constexpr int kVy = 4;
inline constexpr int kVz = 5;
inline constexpr int kFx = 6;  ///< lumped external force [N]
inline constexpr int kFy = 7;
inline constexpr int kFz = 8;
inline constexpr int kPosition = kPx;  ///< first index of the position block
inline constexpr int kVelocity = kVx;  ///< first index of the velocity block
inline constexpr int kForce = kFx;     ///< first index of the force block
inline constexpr int kSize = 9;
}  // namespace state

/// Indices into the input u = [thrust, roll, pitch, yaw].
namespace input {
inline constexpr int kThrust = 0;  ///< collective thrust along body z [N]
inline constexpr int kRoll = 1;    ///< ZYX Euler angles [rad]
inline constexpr int kPitch = 2;
inline constexpr int kYaw = 3;
inline constexpr int kSize = 4;
}  // namespace input

/// Indices into the model parameters p.
namespace parameter {
inline constexpr int kMass = 0;            ///< vehicle mass [kg]
inline constexpr int kDragHorizontal = 1;  ///< rotor drag along body x and y [N s/m]
inline constexpr int kDragVertical = 2;    ///< rotor drag along body z [N s/m]
inline constexpr int kSize = 3;
}  // namespace parameter

}  // namespace proxima

#endif  // PROXIMA_MODELS_STATE_LAYOUT_H_
