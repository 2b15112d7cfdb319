#ifndef PROXIMA_MODELS_TRANSLATIONAL_MODEL_H_
#define PROXIMA_MODELS_TRANSLATIONAL_MODEL_H_

#include <array>
#include <cmath>

#include "proxima/models/constants.h"
#include "proxima/models/state_layout.h"

namespace proxima {

/// The augmented translational dynamics of the paper (Section III):
///
///   p' = v
///   m v' = R(roll, pitch, yaw) [0, 0, thrust]^T - m g e_z - d v + F
///   F' = 0
///
/// with R the ZYX (yaw, pitch, roll) body-to-world rotation and world z up.
/// Templated on the scalar so that ceres::Jet gives exact Jacobians; the one
/// functor the estimator, the controller and calibration share.
struct TranslationalModel {
  static constexpr int kNumStates = state::kSize;
  static constexpr int kNumInputs = input::kSize;
  static constexpr int kNumParameters = parameter::kSize;
  /// Estimators measure the first kNumMeasuredStates states (p, v) directly.
  static constexpr int kNumMeasuredStates = 6;
  /// xdot is affine in x for fixed u and p (see IsLinearInState).
  static constexpr bool kLinearInState = true;

  /// Evaluates xdot = f(x, u, p). Returns false if the mass is not positive.
  template <typename T>
  bool operator()(const T* x, const T* u, const T* p, T* xdot) const {
    using std::cos;
    using std::sin;
    const T& mass = p[parameter::kMass];
    if (!(mass > T(0.0))) return false;
    const T cr = cos(u[input::kRoll]), sr = sin(u[input::kRoll]);
    const T cp = cos(u[input::kPitch]), sp = sin(u[input::kPitch]);
    const T cy = cos(u[input::kYaw]), sy = sin(u[input::kYaw]);
    // Third column of R = Rz(yaw) Ry(pitch) Rx(roll): the body z axis.
    const T body_z[3] = {cy * sp * cr + sy * sr, sy * sp * cr - cy * sr,
                         cp * cr};
    const T& drag = p[parameter::kLinearDrag];
    for (int i = 0; i < 3; ++i) {
      xdot[state::kPosition + i] = x[state::kVelocity + i];
      xdot[state::kVelocity + i] =
          (u[input::kThrust] * body_z[i] + x[state::kForce + i] -
           drag * x[state::kVelocity + i]) /
          mass;
      xdot[state::kForce + i] = T(0.0);
    }
    xdot[state::kVz] -= T(kGravity);
    return true;
  }
};

/// Model parameters p for a vehicle of the given mass and drag.
inline std::array<double, parameter::kSize> MakeModelParameters(
    double mass, double linear_drag = 0.0) {
  std::array<double, parameter::kSize> p{};
  p[parameter::kMass] = mass;
  p[parameter::kLinearDrag] = linear_drag;
  return p;
}

}  // namespace proxima

#endif  // PROXIMA_MODELS_TRANSLATIONAL_MODEL_H_
