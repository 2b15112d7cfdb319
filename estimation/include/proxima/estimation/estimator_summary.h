#ifndef PROXIMA_ESTIMATION_ESTIMATOR_SUMMARY_H_
#define PROXIMA_ESTIMATION_ESTIMATOR_SUMMARY_H_

#include <string>

#include <Eigen/Core>

namespace proxima {

/// Outcome of one estimator update.
enum class EstimatorStatus {
  kConverged,       ///< the solver met its tolerances
  kIterationLimit,  ///< stopped by the iteration cap (normal in real-time mode)
  kReset,           ///< (re)initialised from this sample: first one, or a gap
  kSolverFailure,   ///< the solve failed; the estimate is the model prediction
};

/// "converged", "iteration_limit", "reset" or "solver_failure".
std::string EstimatorStatusName(EstimatorStatus status);

/// What an update returns: the newest estimate and how it was obtained.
struct EstimatorSummary {
  EstimatorStatus status = EstimatorStatus::kReset;
  std::string message;  ///< solver report or the reason for a reset/failure
  double time = 0.0;    ///< time of the newest sample [s]
  Eigen::VectorXd state;  ///< newest state estimate (nx)
  Eigen::VectorXd input;  ///< newest input estimate (nu; the EKF's is the measured one)
  /// Covariance of the newest state (nx x nx), empty unless requested. For
  /// the MHE it is the Gauss-Newton (Laplace) covariance of the window's
  /// least-squares problem, ignoring active bounds.
  Eigen::MatrixXd covariance;
  /// Per state: -1 on its lower bound, +1 on its upper bound, 0 inside.
  Eigen::VectorXi active_bounds;
  bool on_bound = false;  ///< any state of the newest node on a bound
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int window_size = 0;      ///< nodes in the window
  double solve_time = 0.0;  ///< wall time of the update [s]
};

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_ESTIMATOR_SUMMARY_H_
