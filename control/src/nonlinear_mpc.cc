#include "proxima/control/nonlinear_mpc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "proxima/control/thrust_direction.h"
#include "proxima/models/constants.h"

namespace proxima {

const char* NmpcStatusName(NmpcStatus status) {
  switch (status) {
    case NmpcStatus::kSolved:
      return "solved";
    case NmpcStatus::kIterationLimit:
      return "iteration_limit";
    case NmpcStatus::kQpFailure:
      return "qp_failure";
    case NmpcStatus::kModelFailure:
      return "model_failure";
  }
  return "unknown";
}

NonlinearMpc::NonlinearMpc(const NmpcOptions& options, double mass, const RotorDrag& drag)
    : options_(options),
      mass_(mass),
      drag_(drag),
      dynamics_(options.integrator, IntegratorOptions::WithSteps(options.integrator_steps)),
      qp_(std::max(options.horizon, 1), options.qp) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  if (!(mass > 0.0) || !std::isfinite(mass)) throw std::invalid_argument("NMPC needs mass > 0");
  if (!drag.IsValid(&error)) throw std::invalid_argument(error);
  parameters_.setZero();  // the force, after the model's parameters
  const auto model = MakeModelParameters(mass, drag);
  for (int i = 0; i < parameter::kSize; ++i) parameters_[i] = model[i];
  const double weight_unit = mass * kGravity;
  input_weight_ = options_.InputWeightInInputOrder();
  input_weight_[0] /= weight_unit * weight_unit;
  const int n = options_.horizon;
  x_.assign(n + 1, State::Zero());
  reference_.assign(n + 1, State::Zero());
  reference_yaw_.assign(n + 1, 0.0);
  u_.assign(n, Eigen::Vector4d::Zero());
  lower_.assign(n, Eigen::Vector4d::Zero());
  upper_.assign(n, Eigen::Vector4d::Zero());
  x_trial_.assign(n + 1, State::Zero());
  u_trial_.assign(n, Eigen::Vector4d::Zero());
  for (int k = 1; k <= n; ++k) {  // the bounds move with the linearisation
    qp_.state_box(k).soft_l1.setConstant(options_.state_bound_l1);
    qp_.state_box(k).soft_l2.setConstant(options_.state_bound_l2);
  }
  for (QpStage<6, 4>& s : qp_.stages()) {  // the weights do not
    s.Q = options_.state_weight.asDiagonal();
    s.R = input_weight_.asDiagonal();
  }
  qp_.terminal_Q() = options_.terminal_weight.asDiagonal();
}

void NonlinearMpc::SetReference(int k, const State& state, double yaw) {
  reference_.at(k) = state;
  reference_yaw_.at(k) = yaw;
  prepared_ = false;
}

void NonlinearMpc::SetSetpoint(const State& state, double yaw) {
  for (int k = 0; k <= options_.horizon; ++k) SetReference(k, state, yaw);
}

void NonlinearMpc::SetForce(const Eigen::Vector3d& force) {
  parameters_.tail<3>() = force;
  prepared_ = false;
}

void NonlinearMpc::SetCeiling(const std::optional<CeilingKnowledge>& ceiling) {
  std::string error;
  if (ceiling && !ceiling->IsValid(&error)) throw std::invalid_argument(error);
  if (ceiling) {
    ceiling_dynamics_.emplace(dynamics_, *ceiling);
  } else {
    ceiling_dynamics_.reset();
  }
  prepared_ = false;
}

bool NonlinearMpc::Step(const State& x, const Eigen::Vector4d& u, State* next) const {
  return ceiling_dynamics_
             ? ceiling_dynamics_->Step(x.data(), u.data(), parameters_.data(), options_.dt,
                                       next->data())
             : dynamics_.Step(x.data(), u.data(), parameters_.data(), options_.dt, next->data());
}

bool NonlinearMpc::LinearizeInterval(const State& x, const Eigen::Vector4d& u, State* next,
                                     Jacobians* jacobians) {
  return ceiling_dynamics_
             ? ceiling_dynamics_->LinearizeStateInput(x.data(), u.data(), parameters_.data(),
                                                      options_.dt, next->data(), jacobians,
                                                      &interval_cache_)
             : dynamics_.LinearizeStateInput(x.data(), u.data(), parameters_.data(), options_.dt,
                                             next->data(), jacobians, &interval_cache_);
}

Eigen::Vector4d NonlinearMpc::NominalInputAt(int k) const {
  const double yaw = reference_yaw_[k];
  if (options_.nominal_input == NominalInput::kHover) {
    return {mass_ * kGravity, 0.0, 0.0, yaw};
  }
  const Eigen::Vector3d balance = Eigen::Vector3d(0, 0, mass_ * kGravity) - parameters_.tail<3>();
  Eigen::Vector3d thrust = balance;
  // With a rotor drag, also the drag at the node's reference velocity; it
  // depends on the tilt that the thrust sets (a few fixed-point steps).
  const Eigen::Vector3d velocity = reference_[k].tail<3>();
  for (int i = 0; i < 3 && !(drag_.IsZero() || velocity.isZero()); ++i) {
    const Eigen::Vector3d body_z = thrust.normalized();
    Eigen::Vector3d drag;
    RotorDragForce(body_z.data(), velocity.data(), drag_.horizontal, drag_.vertical, drag.data());
    thrust = balance - drag;
  }
  const Eigen::Vector2d tilt = TiltForThrustDirection(thrust, yaw);
  // Under a known ceiling the rotors give more than commanded there.
  const double gain = ceiling_dynamics_
                          ? CeilingThrustGain(ceiling_dynamics_->ceiling(),
                                              reference_[k][state::kPz], tilt[0], tilt[1])
                          : 1.0;
  return {thrust.norm() / gain, tilt[0], tilt[1], yaw};
}

void NonlinearMpc::InitializeGuess(const State& x0) {
  for (auto& x : x_) x = x0;
  for (int k = 0; k < options_.horizon; ++k) u_[k] = NominalInputAt(k);
  initialized_ = true;
}

bool NonlinearMpc::Linearize() {
  auto& stages = qp_.stages();
  const double unit = mass_ * kGravity;
  Jacobians jac;
  Eigen::Vector4d nominal = Eigen::Vector4d::Zero();
  for (int k = 0; k < options_.horizon; ++k) {
    QpStage<6, 4>& s = stages[k];
    State next;
    if (!LinearizeInterval(x_[k], u_[k], &next, &jac)) return false;
    s.A = jac.state;
    s.B = jac.input;
    s.b = next - x_[k + 1];
    s.q = options_.state_weight.cwiseProduct(x_[k] - reference_[k]);
    // A node's nominal input depends on its reference alone (the model's
    // parameters are the horizon's): a set-point's nodes share one.
    if (k == 0 || reference_[k] != reference_[k - 1] ||
        reference_yaw_[k] != reference_yaw_[k - 1]) {
      nominal = NominalInputAt(k);
    }
    s.r = input_weight_.cwiseProduct(u_[k] - nominal);
    const double yaw = reference_yaw_[k];
    lower_[k] << options_.min_thrust * unit, -options_.max_tilt, -options_.max_tilt,
        yaw - options_.max_yaw_error;
    upper_[k] << options_.max_thrust * unit, options_.max_tilt, options_.max_tilt,
        yaw + options_.max_yaw_error;
    s.lower = lower_[k] - u_[k];
    s.upper = upper_[k] - u_[k];
    Box<6>& box = qp_.state_box(k + 1);
    box.lower = options_.state_lower - x_[k + 1];
    box.upper = options_.state_upper - x_[k + 1];
  }
  const int n = options_.horizon;
  qp_.terminal_q() = options_.terminal_weight.cwiseProduct(x_[n] - reference_[n]);
  return true;
}

void NonlinearMpc::Preparation() {
  if (!initialized_) return;  // the first Feedback() initialises from x0
  // Shift by one interval; the last node repeats its input.
  const int n = options_.horizon;
  for (int k = 0; k < n; ++k) x_[k] = x_[k + 1];
  for (int k = 0; k + 1 < n; ++k) u_[k] = u_[k + 1];
  State last;
  if (!Step(x_[n - 1], u_[n - 1], &last)) {
    last = x_[n - 1];
  }
  x_[n] = last;
  qp_.ShiftActiveSet(1);  // the last solution's active bounds, one node on
  prepared_ = Linearize() && qp_.Prepare() == QpStatus::kSolved;
}

double NonlinearMpc::Merit(double alpha, double rho) {
  const int n = options_.horizon;
  x_trial_[0] = x_[0];
  for (int k = 0; k < n; ++k) {
    x_trial_[k + 1] = x_[k + 1] + alpha * qp_.x(k + 1);
    u_trial_[k] = u_[k] + alpha * qp_.u(k);
  }
  double merit = 0.0;
  for (int k = 0; k < n; ++k) {
    const State e = x_trial_[k] - reference_[k];
    const Eigen::Vector4d de = u_trial_[k] - NominalInputAt(k);
    merit += 0.5 * (e.dot(options_.state_weight.cwiseProduct(e)) +
                    de.dot(input_weight_.cwiseProduct(de)));
    State next;
    if (!Step(x_trial_[k], u_trial_[k], &next)) {
      return std::numeric_limits<double>::infinity();
    }
    merit += rho * (next - x_trial_[k + 1]).lpNorm<1>() + StateBoundPenalty(x_trial_[k + 1]);
  }
  const State e = x_trial_[n] - reference_[n];
  return merit + 0.5 * e.dot(options_.terminal_weight.cwiseProduct(e));
}

double NonlinearMpc::StateBoundPenalty(const State& x) const {
  const State violation =
      (options_.state_lower - x).cwiseMax(x - options_.state_upper).cwiseMax(0.0);
  return options_.state_bound_l1 * violation.sum() +
         0.5 * options_.state_bound_l2 * violation.squaredNorm();
}

void NonlinearMpc::ApplyStep(bool line_search) {
  double alpha = 1.0;
  if (line_search) {
    double rho = 1.0;
    for (int k = 1; k <= options_.horizon; ++k) {
      rho = std::max(rho, 2.0 * qp_.costate(k).cwiseAbs().maxCoeff());
    }
    const double current = Merit(0.0, rho);
    while (alpha > 1e-3 && !(Merit(alpha, rho) < current)) alpha *= 0.5;
  }
  for (int k = 0; k < options_.horizon; ++k) {
    x_[k + 1] += alpha * qp_.x(k + 1);
    u_[k] += alpha * qp_.u(k);
  }
}

NmpcSummary NonlinearMpc::Fallback(NmpcSummary summary, const State& x0) {
  summary.fallback_used = true;
  // The previous plan's input for now, clipped; then start afresh.
  Eigen::Vector4d u = initialized_ ? u_[0] : NominalInputAt(0);
  if (!u.allFinite()) u = NominalInputAt(0);
  summary.input = u.cwiseMax(lower_[0]).cwiseMin(upper_[0]);
  if (!summary.input.allFinite()) summary.input = NominalInputAt(0);
  if (x0.allFinite()) {
    InitializeGuess(x0);
  } else {
    initialized_ = false;
  }
  prepared_ = false;
  return summary;
}

NmpcSummary NonlinearMpc::Feedback(const State& x0) {
  NmpcSummary summary;
  if (!x0.allFinite()) {
    summary.status = NmpcStatus::kModelFailure;
    return Fallback(summary, x0);
  }
  if (!initialized_) InitializeGuess(x0);
  if (!prepared_) {
    prepared_ = Linearize() && qp_.Prepare() == QpStatus::kSolved;
    if (!prepared_) {
      summary.status = NmpcStatus::kModelFailure;
      return Fallback(summary, x0);
    }
  }
  for (int iteration = 0; iteration < options_.max_sqp_iterations; ++iteration) {
    const State dx0 = iteration == 0 ? State(x0 - x_[0]) : State::Zero();
    if (iteration > 0 && !(Linearize() && qp_.Prepare() == QpStatus::kSolved)) {
      summary.status = NmpcStatus::kModelFailure;
      return Fallback(summary, x0);
    }
    // Feedback: the remembered active set's solution where it still holds,
    // the unconstrained one where no bound binds, else the interior point.
    const QpStatus qp_status = qp_.Feedback(dx0);
    summary.constraints_active = summary.constraints_active || qp_.constraints_active();
    summary.qp_status = qp_status;
    summary.qp_iterations += qp_.iterations();
    ++summary.sqp_iterations;
    if (qp_status != QpStatus::kSolved) {
      summary.status = NmpcStatus::kQpFailure;
      return Fallback(summary, x0);
    }
    double norm = 0.0;
    for (int k = 0; k < options_.horizon; ++k) {
      norm = std::max({norm, qp_.u(k).cwiseAbs().maxCoeff(), qp_.x(k + 1).cwiseAbs().maxCoeff()});
    }
    summary.step_norm = norm;
    x_[0] = x0;
    ApplyStep(options_.max_sqp_iterations > 1);
    if (!std::isfinite(norm)) {
      summary.status = NmpcStatus::kModelFailure;
      return Fallback(summary, x0);
    }
    if (options_.max_sqp_iterations > 1 && norm <= options_.sqp_tolerance) break;
    if (iteration + 1 == options_.max_sqp_iterations && options_.max_sqp_iterations > 1) {
      summary.status = NmpcStatus::kIterationLimit;
    }
  }
  prepared_ = false;
  summary.input = u_[0];
  return summary;
}

}  // namespace proxima
