#ifndef PROXIMA_CONTROL_FORCE_PARAMETERIZED_MODEL_H_
#define PROXIMA_CONTROL_FORCE_PARAMETERIZED_MODEL_H_

#include "proxima/models/ceiling_thrust_gain.h"
#include "proxima/models/translational_model.h"

namespace proxima {

/// The controller's prediction model: the paper's translational model with
/// the external force held as a parameter over the horizon (Force-NMPC; zero
/// for the nominal NMPC). x = [p, v], u = [thrust, roll, pitch, yaw],
/// p = [the model parameters (mass, rotor drag), Fx, Fy, Fz]. Evaluates
/// TranslationalModel, so the drag is predicted with the velocity.
struct ForceParameterizedModel {
  static constexpr int kNumStates = 6;
  static constexpr int kNumInputs = input::kSize;
  static constexpr int kForceParameter = parameter::kSize;  ///< index of Fx in p
  static constexpr int kNumParameters = kForceParameter + 3;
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

  template <typename T>
  bool operator()(const T* x, const T* u, const T* p, T* xdot) const {
    T full[state::kSize], full_dot[state::kSize];
    for (int i = 0; i < kNumStates; ++i) full[i] = x[i];
    for (int i = 0; i < 3; ++i) full[state::kForce + i] = p[kForceParameter + i];
    if (!TranslationalModel()(full, u, p, full_dot)) return false;
    for (int i = 0; i < kNumStates; ++i) xdot[i] = full_dot[i];
    return true;
  }
};

/// ForceParameterizedModel under a known ceiling: the thrust along body z
/// is the commanded (free-air) thrust times CeilingThrustGain at the
/// state's height and the commanded tilt, so the ceiling's pull grows with
/// each node's predicted approach, and the force parameter is what the
/// ceiling does not explain. Nonlinear in the height.
struct ProximityAwareModel {
  static constexpr int kNumStates = ForceParameterizedModel::kNumStates;
  static constexpr int kNumInputs = ForceParameterizedModel::kNumInputs;
  static constexpr int kNumParameters = ForceParameterizedModel::kNumParameters;

  CeilingKnowledge ceiling;

  template <typename T>
  bool operator()(const T* x, const T* u, const T* p, T* xdot) const {
    const T gain = CeilingThrustGain(ceiling, x[state::kPz], u[input::kRoll], u[input::kPitch]);
    const T thrust_under_ceiling[input::kSize] = {u[input::kThrust] * gain, u[input::kRoll],
                                                  u[input::kPitch], u[input::kYaw]};
    return ForceParameterizedModel()(x, thrust_under_ceiling, p, xdot);
  }
};

}  // namespace proxima

#endif  // PROXIMA_CONTROL_FORCE_PARAMETERIZED_MODEL_H_
