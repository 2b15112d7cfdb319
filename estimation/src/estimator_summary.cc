#include "proxima/estimation/estimator_summary.h"

namespace proxima {

std::string EstimatorStatusName(EstimatorStatus status) {
  switch (status) {
    case EstimatorStatus::kConverged:
      return "converged";
    case EstimatorStatus::kIterationLimit:
      return "iteration_limit";
    case EstimatorStatus::kReset:
      return "reset";
    case EstimatorStatus::kSolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

}  // namespace proxima
