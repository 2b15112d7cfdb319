#ifndef PROXIMA_MODELS_ACCELEROMETER_MODEL_H_
#define PROXIMA_MODELS_ACCELEROMETER_MODEL_H_

#include <cmath>

#include <Eigen/Core>

#include "proxima/models/constants.h"
#include "proxima/models/state_layout.h"
#include "proxima/models/translational_model.h"

namespace proxima {

/// The translational model with an accelerometer: x = [p, v, F, b], the
/// force a random walk (as TranslationalModel's) and b the accelerometer's
/// bias, a slow random walk. Its outputs are y = [p, v, a] with a the body
/// specific force the accelerometer measures (body frame forward-left-up,
/// +g on z at rest):
///   a = ([0, 0, thrust] + R^T (F - d v)) / m + b.
/// The accelerometer sees thrust + F directly, where position and velocity
/// see it only through two integrations; the bias is separable from F
/// because F moves the vehicle and b does not.
struct AccelerometerModel {
  static constexpr int kNumStates = state::kSize + 3;
  static constexpr int kNumInputs = input::kSize;
  static constexpr int kNumParameters = parameter::kSize;
  /// Outputs begin with the directly measured states p and v.
  static constexpr int kNumMeasuredStates = 6;
  static constexpr int kNumOutputs = 9;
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
  static constexpr int kBias = state::kSize;  ///< first index of b [m/s^2]
  static constexpr int kSpecificForce = 6;    ///< first output of a [m/s^2]

  template <typename T>
  bool operator()(const T* x, const T* u, const T* p, T* xdot) const {
    for (int i = 0; i < 3; ++i) {
      xdot[state::kForce + i] = T(0.0);
      xdot[kBias + i] = T(0.0);
    }
    return TranslationalDerivative(x, u, p, xdot);
  }

  /// y = [p, v, a]. Returns false if the mass is not positive.
  template <typename T>
  bool Output(const T* x, const T* u, const T* p, T* y) const {
    const T& mass = p[parameter::kMass];
    if (!(mass > T(0.0))) return false;
    for (int i = 0; i < kNumMeasuredStates; ++i) y[i] = x[i];
    T r[9];  // R, body to world: its columns are the body axes
    BodyToWorld(u, r);
    const T body_z[3] = {r[2], r[5], r[8]};
    T world[3];
    RotorDragForce(body_z, x + state::kVelocity, p[parameter::kDragHorizontal],
                   p[parameter::kDragVertical], world);
    for (int i = 0; i < 3; ++i) world[i] += x[state::kForce + i];
    for (int j = 0; j < 3; ++j) {
      T body = r[j] * world[0] + r[3 + j] * world[1] + r[6 + j] * world[2];
      if (j == 2) body += u[input::kThrust];
      y[kSpecificForce + j] = body / mass + x[kBias + j];
    }
    return true;
  }

  /// Output() with its Jacobians in closed form, what LinearizeOutputs
  /// uses for this model (the Jets of 16 it replaces were a fifth of the
  /// accelerometer MHE's step). In the body frame the drag is -K v_b, K =
  /// diag(k_h, k_h, k_v), so a = (e_z thrust + R^T F - K R^T v) / m + b.
  /// Returns false if the mass is not positive.
  bool LinearizeOutput(const double* x, const double* u, const double* p, double* y,
                       Eigen::Matrix<double, kNumOutputs, kNumStates>* state_jacobian,
                       Eigen::Matrix<double, kNumOutputs, kNumInputs>* input_jacobian) const;
};

}  // namespace proxima

#endif  // PROXIMA_MODELS_ACCELEROMETER_MODEL_H_
