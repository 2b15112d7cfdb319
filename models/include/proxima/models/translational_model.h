#ifndef PROXIMA_MODELS_TRANSLATIONAL_MODEL_H_
#define PROXIMA_MODELS_TRANSLATIONAL_MODEL_H_

#include <array>
#include <cmath>

#include "proxima/models/constants.h"
#include "proxima/models/rotor_drag.h"
#include "proxima/models/state_layout.h"

namespace proxima {

/// R = Rz(yaw) Ry(pitch) Rx(roll), the body-to-world rotation of u's ZYX
/// angles, row-major into `r` (its columns are the body axes in the world).
template <typename T>
void BodyToWorld(const T* u, T* r) {
  using std::cos;
  using std::sin;
  const T cr = cos(u[input::kRoll]), sr = sin(u[input::kRoll]);
  const T cp = cos(u[input::kPitch]), sp = sin(u[input::kPitch]);
  const T cy = cos(u[input::kYaw]), sy = sin(u[input::kYaw]);
  const T rows[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                        {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                        {-sp, cp * sr, cp * cr}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[3 * i + j] = rows[i][j];
  }
}

/// The translational part every force model shares (the paper's Section
/// III): p' = v and m v' = R(roll, pitch, yaw) [0, 0, thrust]^T - m g e_z
/// + F_drag + F, with R the ZYX (yaw, pitch, roll) body-to-world rotation,
/// world z up and F_drag the rotor drag of p (RotorDragForce). Fills
/// xdot[0..5]; false if the mass is not positive.
template <typename T>
bool TranslationalDerivative(const T* x, const T* u, const T* p, T* xdot) {
  using std::cos;
  using std::sin;
  const T& mass = p[parameter::kMass];
  if (!(mass > T(0.0))) return false;
  const T cr = cos(u[input::kRoll]), sr = sin(u[input::kRoll]);
  const T cp = cos(u[input::kPitch]), sp = sin(u[input::kPitch]);
  const T cy = cos(u[input::kYaw]), sy = sin(u[input::kYaw]);
  // Third column of R = Rz(yaw) Ry(pitch) Rx(roll): the body z axis.
  const T body_z[3] = {cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr};
  T drag[3];
  RotorDragForce(body_z, x + state::kVelocity, p[parameter::kDragHorizontal],
                 p[parameter::kDragVertical], drag);
  for (int i = 0; i < 3; ++i) {
    xdot[state::kPosition + i] = x[state::kVelocity + i];
    xdot[state::kVelocity + i] =
        (u[input::kThrust] * body_z[i] + x[state::kForce + i] + drag[i]) / mass;
  }
  xdot[state::kVz] -= T(kGravity);
  return true;
}

/// Whether the state Jacobian of TranslationalDerivative is free of the
/// input at p: without rotor drag, whose force turns with the body axis
/// that the attitude sets (see StateJacobianFreeOfInput in integrators.h).
inline bool TranslationalJacobianFreeOfInput(const double* p) {
  return p[parameter::kDragHorizontal] == 0.0 && p[parameter::kDragVertical] == 0.0;
}

/// The augmented translational dynamics of the paper: x = [p, v, F] with the
/// force a random walk, F' = 0 (its change is the process noise).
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
  /// df/dx is free of the input without rotor drag (StateJacobianFreeOfInput).
  bool StateJacobianFreeOfInput(const double* p) const {
    return TranslationalJacobianFreeOfInput(p);
  }
  /// The body axes, where the drag and so df/dx are free of the input (StateFrame).
  template <typename T>
  void StateFrame(const T* u, T* rotation) const {
    BodyToWorld(u, rotation);
  }

  /// Evaluates xdot = f(x, u, p). Returns false if the mass is not positive.
  template <typename T>
  bool operator()(const T* x, const T* u, const T* p, T* xdot) const {
    for (int i = 0; i < 3; ++i) xdot[state::kForce + i] = T(0.0);
    return TranslationalDerivative(x, u, p, xdot);
  }
};

/// A smoothly varying force: x = [p, v, F, dF] with F' = dF and dF' = 0, the
/// force rate a random walk (the force an integrated random walk), for
/// gusts and oscillations that a random-walk force lags.
struct ForceRateModel {
  static constexpr int kNumStates = state::kSize + 3;
  static constexpr int kNumInputs = input::kSize;
  static constexpr int kNumParameters = parameter::kSize;
  static constexpr int kNumMeasuredStates = 6;
  static constexpr bool kLinearInState = true;
  /// df/dx is free of the input without rotor drag (StateJacobianFreeOfInput).
  bool StateJacobianFreeOfInput(const double* p) const {
    return TranslationalJacobianFreeOfInput(p);
  }
  /// The body axes, where the drag and so df/dx are free of the input (StateFrame).
  template <typename T>
  void StateFrame(const T* u, T* rotation) const {
    BodyToWorld(u, rotation);
  }
  static constexpr int kForceRate = state::kSize;  ///< first index of dF [N/s]

  template <typename T>
  bool operator()(const T* x, const T* u, const T* p, T* xdot) const {
    for (int i = 0; i < 3; ++i) {
      xdot[state::kForce + i] = x[kForceRate + i];
      xdot[kForceRate + i] = T(0.0);
    }
    return TranslationalDerivative(x, u, p, xdot);
  }
};

/// A force that returns to zero: x = [p, v, F] with F' = -F / tau, a
/// first-order Gauss-Markov process (with the process noise), for
/// disturbances that come and go around no mean.
struct GaussMarkovForceModel {
  static constexpr int kNumStates = state::kSize;
  static constexpr int kNumInputs = input::kSize;
  static constexpr int kNumParameters = parameter::kSize;
  static constexpr int kNumMeasuredStates = 6;
  static constexpr bool kLinearInState = true;
  /// df/dx is free of the input without rotor drag (StateJacobianFreeOfInput).
  bool StateJacobianFreeOfInput(const double* p) const {
    return TranslationalJacobianFreeOfInput(p);
  }
  /// The body axes, where the drag and so df/dx are free of the input (StateFrame).
  template <typename T>
  void StateFrame(const T* u, T* rotation) const {
    BodyToWorld(u, rotation);
  }

  double time_constant = 1.0;  ///< tau [s], > 0

  template <typename T>
  bool operator()(const T* x, const T* u, const T* p, T* xdot) const {
    if (!(time_constant > 0.0)) return false;
    for (int i = 0; i < 3; ++i) {
      xdot[state::kForce + i] = -x[state::kForce + i] / T(time_constant);
    }
    return TranslationalDerivative(x, u, p, xdot);
  }
};

/// Model parameters p for a vehicle of the given mass and rotor drag.
inline std::array<double, parameter::kSize> MakeModelParameters(double mass,
                                                                const RotorDrag& drag = {}) {
  std::array<double, parameter::kSize> p{};
  p[parameter::kMass] = mass;
  p[parameter::kDragHorizontal] = drag.horizontal;
  p[parameter::kDragVertical] = drag.vertical;
  return p;
}

}  // namespace proxima

#endif  // PROXIMA_MODELS_TRANSLATIONAL_MODEL_H_
