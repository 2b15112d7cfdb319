// The moving-horizon estimator's own window solver: projected Gauss-Newton
// on the window's block-banded normal equations.
#ifndef PROXIMA_ESTIMATION_INTERNAL_MOVING_HORIZON_ESTIMATOR_GAUSS_NEWTON_H_
#define PROXIMA_ESTIMATION_INTERNAL_MOVING_HORIZON_ESTIMATOR_GAUSS_NEWTON_H_

#include <algorithm>
#include <cmath>

#include "proxima/estimation/internal/moving_horizon_estimator_core.h"

namespace proxima::internal {

// Projected Gauss-Newton iterations (Bertsekas): each holds the states on an
// active bound, solves the normal equations at the current values for the
// rest, projects the step onto the bounds and halves it until the cost does
// not rise. Converged when the step would lower the cost by less than
// a relative 1e-12. The linearisation at the accepted point is what the next
// iteration uses; the last iteration only evaluates the cost (the covariance
// comes from its factorisation).
template <class Model>
void MovingHorizonEstimatorImpl<Model>::SolveWithGaussNewton(EstimatorSummary* summary) {
  constexpr double kRelativeTolerance = 1e-12;
  // The cost is a sum of whitened squared residuals (some ny per node on
  // consistent data): a decrease below this is rounding, e.g. on a
  // noise-free log whose cost is already ~0.
  constexpr double kAbsoluteTolerance = 1e-12;
  constexpr int kMaxHalvings = 8;
  auto report = [summary](EstimatorStatus status, const char* message) {
    summary->status = status;
    summary->message = message;
  };
  report(EstimatorStatus::kIterationLimit, "Gauss-Newton: iteration limit");
  double cost = 0.0;
  if (!EvaluateWindow(true, &cost)) {
    report(EstimatorStatus::kSolverFailure,
           "Gauss-Newton: a residual failed to evaluate at the warm start");
    return;
  }
  summary->initial_cost = cost;
  int iteration = 0;
  for (; iteration < options_.max_iterations; ++iteration) {
    const bool held = FixActiveBounds() > 0;
    if (!normal_equations_.Solve()) {
      report(EstimatorStatus::kSolverFailure,
             "Gauss-Newton: normal equations not positive definite");
      break;
    }
    step_covariance_ = !held;
    if (normal_equations_.PredictedDecrease() <= kRelativeTolerance * cost + kAbsoluteTolerance) {
      report(EstimatorStatus::kConverged, "Gauss-Newton: converged");
      break;
    }
    SaveValues();
    const bool linearize = iteration + 1 < options_.max_iterations;
    double alpha = 1.0, new_cost = 0.0;
    bool accepted = false;
    for (int halving = 0; halving <= kMaxHalvings && !accepted; ++halving, alpha *= 0.5) {
      ApplyStep(alpha);
      accepted = EvaluateWindow(linearize, &new_cost) && new_cost <= cost;
    }
    if (!accepted) {
      RestoreValues();
      report(EstimatorStatus::kSolverFailure, "Gauss-Newton: no decrease along the step");
      break;
    }
    const double decrease = cost - new_cost;
    cost = new_cost;
    if (decrease <= kRelativeTolerance * cost + kAbsoluteTolerance) {
      ++iteration;
      report(EstimatorStatus::kConverged, "Gauss-Newton: converged");
      break;
    }
  }
  summary->iterations = iteration;
  summary->final_cost = cost;
}

// Half the robustified squared norm of a block's residual r (rows), with r
// and the Jacobians (row-major, block b columns[b] wide; null ones skipped)
// scaled so that the Gauss-Newton normal equations are the robustified
// problem's, as Ceres's Corrector does (Triggs et al., "Bundle adjustment: a modern
// synthesis", sec. 4.3): with s = |r|^2 and rho's derivatives, J becomes
// sqrt(rho') (I - a r r' / s) J and r becomes sqrt(rho') / (1 - a) r,
// a = 1 - sqrt(1 + 2 s rho'' / rho') where rho'' > 0 (else a = 0).
inline double RobustifyBlock(const ceres::LossFunction* loss, int rows, double* r, int blocks,
                             double** jacobians, const int* columns) {
  double s = 0.0;
  for (int i = 0; i < rows; ++i) s += r[i] * r[i];
  if (loss == nullptr) return 0.5 * s;
  double rho[3];
  loss->Evaluate(s, rho);
  const double sqrt_rho1 = std::sqrt(rho[1]);
  double alpha = 0.0;
  if (s > 0.0 && rho[2] > 0.0) alpha = 1.0 - std::sqrt(1.0 + 2.0 * s * rho[2] / rho[1]);
  // In the loss's quadratic region (Huber's inside its threshold: rho' = 1,
  // rho'' = 0) the block is as it is.
  if (rho[1] == 1.0 && alpha == 0.0) return 0.5 * rho[0];
  if (jacobians != nullptr) {
    for (int b = 0; b < blocks; ++b) {
      double* j = jacobians[b];
      if (j == nullptr) continue;
      const int n = columns[b];
      for (int c = 0; c < n; ++c) {
        double rj = 0.0;  // r' J's column c
        for (int i = 0; i < rows; ++i) rj += r[i] * j[i * n + c];
        const double projection = alpha == 0.0 ? 0.0 : alpha / s * rj;
        for (int i = 0; i < rows; ++i) {
          j[i * n + c] = sqrt_rho1 * (j[i * n + c] - projection * r[i]);
        }
      }
    }
  }
  const double scaling = sqrt_rho1 / (1.0 - alpha);
  for (int i = 0; i < rows; ++i) r[i] *= scaling;
  return 0.5 * rho[0];
}

template <class Model>
bool MovingHorizonEstimatorImpl<Model>::EvaluateWindow(bool linearize, double* cost) {
  const int n = window_size();
  if (linearize) normal_equations_.Reset(n);
  *cost = 0.0;
  double block_cost = 0.0;
  JacobianBlock<kNy, kNx> measurement_x;
  JacobianBlock<kNy, kNu> measurement_u;
  Eigen::Matrix<double, kNy, 1> measurement_r;
  JacobianBlock<kNx, kNx> process_x, arrival_x;
  JacobianBlock<kNx, kNu> process_u;
  Eigen::Matrix<double, kNx, 1> process_r, arrival_r;
  double* measurement_jacobians[] = {measurement_x.data(), measurement_u.data()};
  // The process residual's Jacobian in x_{k+1} is its diagonal weight
  // (ProcessResidual, no loss): not evaluated, taken from the residual.
  double* process_jacobians[] = {process_x.data(), process_u.data(), nullptr};
  double* arrival_jacobians[] = {arrival_x.data()};
  // Each block's cost function directly, on the node variables it was
  // added with (Problem::EvaluateResidualBlock would add a validity scan of
  // every output and its own dispatch, a tenth of the step); a robust loss
  // is applied as Ceres applies it (RobustifyBlock).
  auto evaluate = [&](ceres::ResidualBlockId block, const double* const* parameters, int rows,
                      double* r, int blocks, double** jacobians, const int* columns) {
    const ceres::CostFunction* function = problem_->GetCostFunctionForResidualBlock(block);
    if (!function->Evaluate(parameters, r, linearize ? jacobians : nullptr)) return false;
    block_cost = RobustifyBlock(problem_->GetLossFunctionForResidualBlock(block), rows, r, blocks,
                                linearize ? jacobians : nullptr, columns);
    *cost += block_cost;
    return std::isfinite(block_cost);
  };
  const int arrival_columns[] = {kNx};
  const int measurement_columns[] = {kNx, kNu};
  const int process_columns[] = {kNx, kNu, kNx};
  const double* arrival_parameters[] = {nodes_[0].x};
  if (!evaluate(arrival_block_, arrival_parameters, kNx, arrival_r.data(), 1, arrival_jacobians,
                arrival_columns)) {
    return false;
  }
  if (linearize) {
    Eigen::Matrix<double, kNx, kNz> jz;
    jz << arrival_x, Eigen::Matrix<double, kNx, kNu>::Zero();
    normal_equations_.AddNode(0, jz, arrival_r);
  }
  for (int k = 0; k < n; ++k) {
    const Node& node = nodes_[k];
    const double* measurement_parameters[] = {node.x, node.u};
    if (!evaluate(node.measurement_block, measurement_parameters, kNy, measurement_r.data(), 2,
                  measurement_jacobians, measurement_columns)) {
      return false;
    }
    if (linearize) {
      Eigen::Matrix<double, kNy, kNz> jz;
      jz << measurement_x, measurement_u;
      normal_equations_.AddNode(k, jz, measurement_r);
    }
    if (k + 1 == n) break;
    const double* process_parameters[] = {node.x, node.u, nodes_[k + 1].x};
    if (!evaluate(node.process_block, process_parameters, kNx, process_r.data(), 3,
                  process_jacobians, process_columns)) {
      return false;
    }
    if (linearize) {
      Eigen::Matrix<double, kNx, kNz> jz;
      jz << process_x, process_u;
      normal_equations_.AddInterval(k, jz, node.process->ScaledSqrtWeight(), process_r);
    }
  }
  return true;
}

template <class Model>
int MovingHorizonEstimatorImpl<Model>::FixActiveBounds() {
  int held = 0;
  for (int k = 0; k < window_size(); ++k) {
    const typename NormalEquations::NodeVector& gradient = normal_equations_.gradient(k);
    for (int i = 0; i < kNx; ++i) {
      const double x = nodes_[k].x[i];
      const double tolerance = 1e-12 * (1.0 + std::abs(x));
      if ((x <= options_.state_lower[i] + tolerance && gradient[i] > 0.0) ||
          (x >= options_.state_upper[i] - tolerance && gradient[i] < 0.0)) {
        normal_equations_.Fix(k, i);
        ++held;
      }
    }
  }
  return held;
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::SaveValues() {
  for (int k = 0; k < window_size(); ++k) {
    double* saved = &saved_values_[static_cast<size_t>(k) * kNz];
    std::copy(nodes_[k].x, nodes_[k].x + kNx, saved);
    std::copy(nodes_[k].u, nodes_[k].u + kNu, saved + kNx);
  }
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::RestoreValues() {
  for (int k = 0; k < window_size(); ++k) {
    const double* saved = &saved_values_[static_cast<size_t>(k) * kNz];
    std::copy(saved, saved + kNx, nodes_[k].x);
    std::copy(saved + kNx, saved + kNz, nodes_[k].u);
  }
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::ApplyStep(double alpha) {
  for (int k = 0; k < window_size(); ++k) {
    const double* saved = &saved_values_[static_cast<size_t>(k) * kNz];
    const typename NormalEquations::NodeVector& step = normal_equations_.step(k);
    for (int i = 0; i < kNx; ++i) {
      nodes_[k].x[i] = std::min(std::max(saved[i] + alpha * step[i], options_.state_lower[i]),
                                options_.state_upper[i]);
    }
    for (int i = 0; i < kNu; ++i) nodes_[k].u[i] = saved[kNx + i] + alpha * step[kNx + i];
  }
}

}  // namespace proxima::internal

#endif  // PROXIMA_ESTIMATION_INTERNAL_MOVING_HORIZON_ESTIMATOR_GAUSS_NEWTON_H_
