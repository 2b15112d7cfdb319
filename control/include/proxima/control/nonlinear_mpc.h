#ifndef PROXIMA_CONTROL_NONLINEAR_MPC_H_
#define PROXIMA_CONTROL_NONLINEAR_MPC_H_

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "proxima/control/ceiling_prediction.h"
#include "proxima/control/force_parameterized_model.h"
#include "proxima/control/nmpc_options.h"
#include "proxima/control/structured_qp.h"
#include "proxima/models/integrators.h"
#include "proxima/models/rotor_drag.h"

namespace proxima {

/// Outcome of an NMPC step.
enum class NmpcStatus {
  kSolved,          ///< the step's QP(s) solved (and, iterating, SQP converged)
  kIterationLimit,  ///< SQP stopped at max_sqp_iterations before its tolerance
  kQpFailure,       ///< the QP failed: the fallback input was applied
  kModelFailure,    ///< the model or the state was not finite: fallback applied
};
/// "solved", "iteration_limit", "qp_failure" or "model_failure".
const char* NmpcStatusName(NmpcStatus status);

/// What a feedback step returns (no allocation: fixed-size members only).
struct NmpcSummary {
  NmpcStatus status = NmpcStatus::kSolved;
  QpStatus qp_status = QpStatus::kSolved;
  Eigen::Vector4d input = Eigen::Vector4d::Zero();  ///< u_0 to apply
  /// On failure the input is the previous plan's next input, clipped to
  /// the bounds, and the guess is reset to hover at the measured state.
  bool fallback_used = false;
  /// A bound binds in the QP (solved by the active set where qp_iterations
  /// is 0, else by the interior point).
  bool constraints_active = false;
  int sqp_iterations = 0;
  int qp_iterations = 0;
  double step_norm = 0.0;  ///< max |delta| of the last SQP step
};

/// Multiple-shooting Gauss-Newton SQP NMPC of the paper (Section V), with
/// real-time iterations split into a preparation phase (shift the previous
/// solution, linearise the model along it, factorise the unconstrained
/// Riccati recursion) and a feedback phase (one forward sweep from the new
/// state; the interior point only when a bound would be violated). Input
/// bounds are hard, optional state bounds soft (NmpcOptions).
/// The least-squares cost makes the Gauss-Newton Hessian exact; iterating to
/// convergence uses a backtracking line search on an l1 merit function. All
/// memory
/// is allocated at construction: Preparation() and Feedback() allocate
/// nothing.
class NonlinearMpc {
 public:
  using State = Eigen::Matrix<double, 6, 1>;

  /// Throws std::invalid_argument for invalid options, mass or drag. The
  /// prediction model has the vehicle's rotor drag (zero: none).
  NonlinearMpc(const NmpcOptions& options, double mass, const RotorDrag& drag = {});

  /// Reference of node k (0..N): state [p, v] and yaw.
  void SetReference(int k, const State& state, double yaw);
  /// The same set-point at every node.
  void SetSetpoint(const State& state, double yaw);
  /// External force held over the horizon (world frame) [N]; zero for the
  /// nominal NMPC. With a ceiling (SetCeiling) the force the ceiling does
  /// not explain.
  void SetForce(const Eigen::Vector3d& force);
  /// Predicts under a known ceiling (CeilingIntervalDynamics): its pull over
  /// the horizon follows each node's predicted height and tilt, exact in the
  /// Jacobians, and the equilibrium input has it; nullopt (the default) for
  /// the force alone, as the paper's. Throws std::invalid_argument for an
  /// invalid ceiling.
  void SetCeiling(const std::optional<CeilingKnowledge>& ceiling);
  bool HasCeiling() const { return ceiling_dynamics_.has_value(); }

  /// Shifts the last solution by one interval and linearises along it.
  /// Called after Feedback() (or before the first one, which starts from
  /// hover at the first state if no guess exists).
  void Preparation();
  /// Solves for the measured state x0 and returns the input to apply. Runs
  /// Preparation() first if the current linearisation is stale.
  NmpcSummary Feedback(const State& x0);

  /// Forgets the trajectory; the next Feedback() starts from hover at x0.
  void Reset() {
    initialized_ = false;
    prepared_ = false;
  }

  const State& PredictedState(int k) const { return x_[k]; }
  const Eigen::Vector4d& PlannedInput(int k) const { return u_[k]; }
  const NmpcOptions& options() const { return options_; }
  int horizon() const { return options_.horizon; }
  /// Input bounds of node k in the current linearisation.
  Eigen::Vector4d InputLower(int k) const { return lower_[k]; }
  Eigen::Vector4d InputUpper(int k) const { return upper_[k]; }
  /// The nominal input of node k (hover or equilibrium).
  Eigen::Vector4d NominalInputAt(int k) const;
  /// The last feedback's QP (in deviations from the linearisation: its
  /// data, solution and multipliers), for inspection.
  const StructuredQpSolver<6, 4>& qp() const { return qp_; }

 private:
  void InitializeGuess(const State& x0);
  bool Linearize();  // builds the QP along (x_, u_); false on model failure
  // Takes the QP step: full in real-time mode; iterating, the largest of
  // 1, 1/2, 1/4, ... that decreases the l1 merit cost + rho |defects|.
  void ApplyStep(bool line_search);
  double Merit(double alpha, double rho);
  // The soft state bounds' penalty at x.
  double StateBoundPenalty(const State& x) const;
  NmpcSummary Fallback(NmpcSummary summary, const State& x0);
  // One interval of the prediction model (with the ceiling where known),
  // and with its Jacobians.
  using Jacobians = DiscreteDynamics<ForceParameterizedModel>::Jacobians;
  bool Step(const State& x, const Eigen::Vector4d& u, State* next) const;
  bool LinearizeInterval(const State& x, const Eigen::Vector4d& u, State* next,
                         Jacobians* jacobians);

  NmpcOptions options_;
  double mass_;
  RotorDrag drag_;
  // [mass, drag (horizontal, vertical), F]
  Eigen::Matrix<double, ForceParameterizedModel::kNumParameters, 1> parameters_;
  DiscreteDynamics<ForceParameterizedModel> dynamics_;
  std::optional<CeilingIntervalDynamics> ceiling_dynamics_;
  // What the horizon's intervals share (one dt, one set of parameters).
  DiscreteDynamics<ForceParameterizedModel>::IntervalCache interval_cache_;
  StructuredQpSolver<6, 4> qp_;
  Eigen::Vector4d input_weight_;  // R on [thrust N, roll, pitch, yaw]
  std::vector<State> x_, reference_;
  std::vector<double> reference_yaw_;
  std::vector<Eigen::Vector4d> u_, lower_, upper_;
  std::vector<State> x_trial_;
  std::vector<Eigen::Vector4d> u_trial_;
  bool initialized_ = false;
  bool prepared_ = false;
};

// The controller's discretisation, compiled once in control/src.
PROXIMA_DISCRETE_DYNAMICS_INSTANCE(extern, ForceParameterizedModel);

}  // namespace proxima

#endif  // PROXIMA_CONTROL_NONLINEAR_MPC_H_
