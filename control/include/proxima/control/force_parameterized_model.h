#ifndef PROXIMA_CONTROL_FORCE_PARAMETERIZED_MODEL_H_
#define PROXIMA_CONTROL_FORCE_PARAMETERIZED_MODEL_H_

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

}  // namespace proxima

#endif  // PROXIMA_CONTROL_FORCE_PARAMETERIZED_MODEL_H_
