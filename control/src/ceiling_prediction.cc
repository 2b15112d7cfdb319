#include "proxima/control/ceiling_prediction.h"

namespace proxima {

Eigen::Vector4d CeilingIntervalDynamics::DeliveredInput(const double* x, const double* u) const {
  Eigen::Vector4d delivered(u[0], u[1], u[2], u[3]);
  delivered[input::kThrust] *=
      CeilingThrustGain(ceiling_, x[state::kPz], u[input::kRoll], u[input::kPitch]);
  return delivered;
}

bool CeilingIntervalDynamics::Step(const double* x, const double* u, const double* p, double dt,
                                   double* x_next) const {
  const Eigen::Vector4d delivered = DeliveredInput(x, u);
  return dynamics_.Step(x, delivered.data(), p, dt, x_next);
}

bool CeilingIntervalDynamics::LinearizeStateInput(const double* x, const double* u, const double* p,
                                                  double dt, double* x_next, Jacobians* jacobians,
                                                  Dynamics::IntervalCache* cache) const {
  const CeilingGainWithGradient gain =
      CeilingThrustGainAndGradient(ceiling_, x[state::kPz], u[input::kRoll], u[input::kPitch]);
  const double delivered[input::kSize] = {u[input::kThrust] * gain.gain, u[input::kRoll],
                                          u[input::kPitch], u[input::kYaw]};
  if (!dynamics_.LinearizeStateInput(x, delivered, p, dt, x_next, jacobians, cache)) return false;
  const Eigen::Matrix<double, ForceParameterizedModel::kNumStates, 1> per_thrust =
      jacobians->input.col(input::kThrust);
  const double thrust = u[input::kThrust];
  jacobians->input.col(input::kThrust) = gain.gain * per_thrust;
  jacobians->state.col(state::kPz) += thrust * gain.gradient[0] * per_thrust;
  jacobians->input.col(input::kRoll) += thrust * gain.gradient[1] * per_thrust;
  jacobians->input.col(input::kPitch) += thrust * gain.gradient[2] * per_thrust;
  return true;
}

}  // namespace proxima
