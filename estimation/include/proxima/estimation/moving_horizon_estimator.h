#ifndef PROXIMA_ESTIMATION_MOVING_HORIZON_ESTIMATOR_H_
#define PROXIMA_ESTIMATION_MOVING_HORIZON_ESTIMATOR_H_

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "proxima/estimation/arrival_cost_update.h"
#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/estimator_summary.h"
#include "proxima/estimation/residuals.h"
#include "proxima/estimation/window_normal_equations.h"
#include "proxima/models/translational_model.h"

namespace proxima {

/// Nonlinear moving-horizon estimator on Ceres (the paper's Section IV).
///
/// The window holds up to N nodes; the decision variables of every node are
/// its state x_k AND its input u_k (the measured inputs are estimated too).
/// Residual blocks: the measurement y_k = [measured states, inputs] of every
/// node, the process noise x_{k+1} - F(x_k, u_k; dt_k) of every interval,
/// and the arrival cost on the first node. State bounds are Ceres parameter
/// bounds on every node.
///
/// The window is solved by Gauss-Newton on those residual blocks with its
/// block-tridiagonal normal equations (WindowSolver::kGaussNewton, the
/// default), or by ceres::Solve (kCeres); see WindowSolver.
///
/// One persistent ceres::Problem is kept: it grows while the window fills,
/// then sliding only shifts the nodes' values and data (warm start from the
/// shifted solution, the new node predicted by the model); its structure is
/// rebuilt only on a reset. Samples need not be on a grid: each interval
/// carries its own dt, process weights scale as a random walk (dt / dt_k),
/// and a gap longer than options.max_gap (or non-increasing time) resets.
///
/// Model needs kNumStates, kNumInputs, kNumParameters, kNumMeasuredStates
/// and the templated operator() of TranslationalModel.
template <class Model>
class BasicMovingHorizonEstimator {
 public:
  static constexpr int kNx = Model::kNumStates;
  static_assert(kNx <= kMaxEstimatorStates, "a summary holds at most kMaxEstimatorStates");
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kNm = Model::kNumMeasuredStates;
  static constexpr int kNy = kNm + kNu;
  using Measurement = Eigen::Matrix<double, kNy, 1>;
  using StateVector = Eigen::Matrix<double, kNx, 1>;
  using InputVector = Eigen::Matrix<double, kNu, 1>;
  using StateMatrix = Eigen::Matrix<double, kNx, kNx>;

  /// Throws std::invalid_argument if the options do not fit the model or the
  /// parameters (np values, e.g. [mass, drag]) are not finite.
  BasicMovingHorizonEstimator(const EstimatorOptions& options,
                              const Eigen::VectorXd& parameters,
                              Model model = Model());

  /// Adds the sample y (at `time` [s]) and re-estimates the window.
  EstimatorSummary Update(double time, const Measurement& y);

  /// Adds the sample without solving (the new node is the model's
  /// prediction); for offline smoothing, which solves every few samples.
  /// Returns false if the sample restarted the estimator (then it solved).
  bool Push(double time, const Measurement& y);

  /// Re-estimates the window as it is.
  EstimatorSummary Solve() { return SolveWindow(EstimatorStatus::kConverged); }

  /// Forgets everything; the next sample restarts the estimator.
  void Reset();

  int window_size() const { return static_cast<int>(nodes_.size()); }
  const EstimatorOptions& options() const { return options_; }
  /// Estimate of node k of the window (0 is the oldest).
  StateVector NodeState(int k) const {
    return Eigen::Map<const StateVector>(nodes_.at(k).x);
  }
  InputVector NodeInput(int k) const {
    return Eigen::Map<const InputVector>(nodes_.at(k).u);
  }
  /// Time of node k [s].
  double NodeTime(int k) const { return nodes_[k].data.time; }
  /// The window's problem, for inspection (Problem::Evaluate, bounds): its
  /// parameter blocks are the nodes' x and u, oldest first. Adding or
  /// removing blocks, or changing values, is not supported.
  ceres::Problem& problem() { return *problem_; }

 private:
  struct Node {
    double x[kNx];
    double u[kNu];
    NodeData<kNy> data;
    ProcessResidual<Model>* process = nullptr;  // owned by the problem
    ceres::ResidualBlockId measurement_block = nullptr;
    ceres::ResidualBlockId process_block = nullptr;  // to the next node
  };
  using NormalEquations = WindowNormalEquations<kNx, kNu>;
  static constexpr int kNz = NormalEquations::kNz;

  // Adds the sample; true if it restarted the estimator (with *reason).
  bool AddSample(double time, const Measurement& y, std::string* reason);
  void Rebuild();
  void AddNode(double time, const Measurement& y, const double* x_guess);
  void Slide(double time, const Measurement& y, const double* x_guess);
  void UpdateArrivalCost();
  EstimatorSummary SolveWindow(EstimatorStatus default_status);
  void SolveWithCeres(EstimatorSummary* summary);
  void SolveWithGaussNewton(EstimatorSummary* summary);
  // The window's cost at the current values and, with `linearize`, its
  // normal equations. False if a residual block fails to evaluate.
  bool EvaluateWindow(bool linearize, double* cost);
  // Fixes the states that sit on a bound the gradient pushes them against;
  // returns how many.
  int FixActiveBounds();
  // Nodes' values = saved values + alpha * step, projected onto the bounds.
  void ApplyStep(double alpha);
  void SaveValues();
  void RestoreValues();
  void FillSummary(EstimatorSummary* summary);
  void InitialGuess(const Measurement& y, double* x) const;

  EstimatorOptions options_;
  Eigen::VectorXd parameters_;
  DiscreteDynamics<Model> dynamics_;
  Eigen::Matrix<double, kNy, 1> measurement_sqrt_weight_;
  Eigen::Matrix<double, kNx, 1> process_sqrt_weight_;
  ArrivalCost<kNx> initial_arrival_;
  ArrivalCost<kNx> arrival_;
  std::vector<Node> nodes_;  // reserved to the window: never reallocates
  std::unique_ptr<ceres::Problem> problem_;
  ceres::ResidualBlockId arrival_block_ = nullptr;
  ceres::Solver::Options solver_options_;
  NormalEquations normal_equations_;
  // normal_equations_ hold the factorisation of the last Gauss-Newton step
  // with no state held on a bound: its newest block is the covariance.
  bool step_covariance_ = false;
  std::vector<double> saved_values_;  // kNz per node
};

/// The paper's estimator: the translational model x = [p, v, F].
using MovingHorizonEstimator = BasicMovingHorizonEstimator<TranslationalModel>;
extern template class BasicMovingHorizonEstimator<TranslationalModel>;
extern template class BasicMovingHorizonEstimator<ForceRateModel>;
extern template class BasicMovingHorizonEstimator<GaussMarkovForceModel>;

// ---------------------------------------------------------------------------
// Implementation.

namespace internal {
/// Sets the options' linear solver: sparse Cholesky where available.
void ConfigureEstimatorSolver(int max_iterations, ceres::Solver::Options* options);
}  // namespace internal

template <class Model>
BasicMovingHorizonEstimator<Model>::BasicMovingHorizonEstimator(
    const EstimatorOptions& options, const Eigen::VectorXd& parameters, Model model)
    : options_(options),
      parameters_(parameters),
      dynamics_(options.integrator, EstimatorIntegratorOptions(options), model),
      normal_equations_(std::max(options.window, 1)) {
  CheckEstimatorSetup(options_, parameters_, kNx, kNy, Model::kNumParameters);
  measurement_sqrt_weight_ = options_.measurement_weight.cwiseSqrt();
  process_sqrt_weight_ = options_.process_weight.cwiseSqrt();
  initial_arrival_.sqrt_information =
      options_.arrival_weight.cwiseSqrt().asDiagonal();
  internal::ConfigureEstimatorSolver(options_.max_iterations, &solver_options_);
  nodes_.reserve(options_.window);
  saved_values_.resize(static_cast<size_t>(options_.window) * kNz);
  Rebuild();
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::Reset() {
  nodes_.clear();
  Rebuild();
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::Rebuild() {
  ceres::Problem::Options problem_options;
  problem_options.enable_fast_removal = false;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::InitialGuess(const Measurement& y,
                                                      double* x) const {
  for (int i = 0; i < kNx; ++i) {
    const double guess = i < kNm ? y[i] : 0.0;
    x[i] = std::min(std::max(guess, options_.state_lower[i]), options_.state_upper[i]);
  }
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::AddNode(double time, const Measurement& y,
                                                 const double* x_guess) {
  nodes_.emplace_back();
  Node& node = nodes_.back();
  std::copy(x_guess, x_guess + kNx, node.x);
  for (int i = 0; i < kNu; ++i) node.u[i] = y[kNm + i];
  node.data.measurement = y;
  node.data.time = time;
  problem_->AddParameterBlock(node.x, kNx);
  problem_->AddParameterBlock(node.u, kNu);
  for (int i = 0; i < kNx; ++i) {
    if (std::isfinite(options_.state_lower[i])) {
      problem_->SetParameterLowerBound(node.x, i, options_.state_lower[i]);
    }
    if (std::isfinite(options_.state_upper[i])) {
      problem_->SetParameterUpperBound(node.x, i, options_.state_upper[i]);
    }
  }
  ceres::LossFunction* loss = nullptr;
  if (options_.loss == RobustLoss::kHuber) loss = new ceres::HuberLoss(options_.loss_scale);
  if (options_.loss == RobustLoss::kCauchy) loss = new ceres::CauchyLoss(options_.loss_scale);
  node.measurement_block = problem_->AddResidualBlock(
      new MeasurementResidual<Model>(&node.data, measurement_sqrt_weight_), loss,
      node.x, node.u);
  if (nodes_.size() == 1) {
    arrival_block_ =
        problem_->AddResidualBlock(new ArrivalResidual<kNx>(&arrival_), nullptr, node.x);
    return;
  }
  Node& previous = nodes_[nodes_.size() - 2];
  previous.data.dt_next = time - previous.data.time;
  previous.process = new ProcessResidual<Model>(
      &previous.data, &dynamics_, parameters_.data(), process_sqrt_weight_, options_.dt);
  previous.process_block = problem_->AddResidualBlock(previous.process, nullptr,
                                                      previous.x, previous.u, node.x);
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::UpdateArrivalCost() {
  const Node& first = nodes_[0];
  if (options_.arrival_update == ArrivalCostUpdate::kFrozen) {
    arrival_.sqrt_information = initial_arrival_.sqrt_information;
    arrival_.center = Eigen::Map<const Eigen::Matrix<double, kNx, 1>>(nodes_[1].x);
    return;
  }
  ArrivalCost<kNx> next;
  if (MarginalizeFirstNode(dynamics_, parameters_.data(), arrival_, first.x, first.u,
                           first.data.measurement, measurement_sqrt_weight_,
                           first.process->ScaledSqrtWeight(), first.data.dt_next,
                           &next)) {
    arrival_ = next;
  } else {
    // The model failed at the estimate: keep the information, move the centre.
    arrival_.center = Eigen::Map<const Eigen::Matrix<double, kNx, 1>>(nodes_[1].x);
  }
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::Slide(double time, const Measurement& y,
                                               const double* x_guess) {
  UpdateArrivalCost();
  const int n = window_size();
  for (int k = 0; k + 1 < n; ++k) {
    std::copy(nodes_[k + 1].x, nodes_[k + 1].x + kNx, nodes_[k].x);
    std::copy(nodes_[k + 1].u, nodes_[k + 1].u + kNu, nodes_[k].u);
    nodes_[k].data = nodes_[k + 1].data;
  }
  Node& newest = nodes_[n - 1];
  nodes_[n - 2].data.dt_next = time - nodes_[n - 2].data.time;
  std::copy(x_guess, x_guess + kNx, newest.x);
  for (int i = 0; i < kNu; ++i) newest.u[i] = y[kNm + i];
  newest.data.measurement = y;
  newest.data.time = time;
}

template <class Model>
bool BasicMovingHorizonEstimator<Model>::AddSample(double time, const Measurement& y,
                                                   std::string* reason) {
  if (!y.allFinite() || !std::isfinite(time)) {
    throw std::invalid_argument("estimator sample at t = " + std::to_string(time) +
                                " is not finite");
  }
  reason->clear();
  if (nodes_.empty()) {
    *reason = "first sample";
  } else {
    const double dt = time - nodes_.back().data.time;
    if (!(dt > 0.0)) {
      *reason = "time did not increase (dt = " + std::to_string(dt) + " s)";
    } else if (dt > options_.max_gap) {
      *reason = "gap of " + std::to_string(dt) + " s > max_gap";
    }
  }
  if (!reason->empty()) {
    Reset();
    arrival_ = initial_arrival_;
    double x0[kNx];
    InitialGuess(y, x0);
    arrival_.center = Eigen::Map<const StateVector>(x0);
    AddNode(time, y, x0);
    return true;
  }
  const Node& last = nodes_.back();
  double guess[kNx];
  if (!dynamics_.Step(last.x, last.u, parameters_.data(), time - last.data.time,
                      guess)) {
    std::copy(last.x, last.x + kNx, guess);
  }
  for (int i = 0; i < kNx; ++i) {
    guess[i] = std::min(std::max(guess[i], options_.state_lower[i]),
                        options_.state_upper[i]);
  }
  if (window_size() < options_.window) {
    AddNode(time, y, guess);
  } else {
    Slide(time, y, guess);
  }
  return false;
}

template <class Model>
EstimatorSummary BasicMovingHorizonEstimator<Model>::Update(double time,
                                                            const Measurement& y) {
  const auto start = std::chrono::steady_clock::now();
  std::string reset_reason;
  const bool reset = AddSample(time, y, &reset_reason);
  EstimatorSummary summary =
      SolveWindow(reset ? EstimatorStatus::kReset : EstimatorStatus::kConverged);
  if (reset) summary.message = "reset: " + reset_reason;
  summary.solve_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

template <class Model>
bool BasicMovingHorizonEstimator<Model>::Push(double time, const Measurement& y) {
  std::string reset_reason;
  if (!AddSample(time, y, &reset_reason)) return true;
  SolveWindow(EstimatorStatus::kReset);
  return false;
}

template <class Model>
EstimatorSummary BasicMovingHorizonEstimator<Model>::SolveWindow(
    EstimatorStatus default_status) {
  const auto start = std::chrono::steady_clock::now();
  // Keep the warm start: a failed solve falls back to it, and says so.
  Node& newest = nodes_.back();
  double guess[kNx];
  std::copy(newest.x, newest.x + kNx, guess);
  EstimatorSummary summary;
  step_covariance_ = false;
  if (options_.solver == WindowSolver::kCeres) {
    SolveWithCeres(&summary);
  } else {
    SolveWithGaussNewton(&summary);
  }
  if (summary.status == EstimatorStatus::kSolverFailure) {
    std::copy(guess, guess + kNx, newest.x);
    step_covariance_ = false;
  } else if (default_status == EstimatorStatus::kReset) {
    summary.status = EstimatorStatus::kReset;
  }
  FillSummary(&summary);
  summary.solve_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::SolveWithCeres(EstimatorSummary* summary) {
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options_, problem_.get(), &ceres_summary);
  if (!ceres_summary.IsSolutionUsable()) {
    summary->status = EstimatorStatus::kSolverFailure;
  } else {
    summary->status = ceres_summary.termination_type == ceres::CONVERGENCE
                          ? EstimatorStatus::kConverged
                          : EstimatorStatus::kIterationLimit;
  }
  summary->message = ceres_summary.message;
  summary->iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
  summary->initial_cost = ceres_summary.initial_cost;
  summary->final_cost = ceres_summary.final_cost;
}

// Projected Gauss-Newton iterations (Bertsekas): each holds the states on an
// active bound, solves the normal equations at the current values for the
// rest, projects the step onto the bounds and halves it until the cost does
// not rise. Converged when the step would lower the cost by less than
// a relative 1e-12. The linearisation at the accepted point is what the next
// iteration uses; the last iteration only evaluates the cost (the covariance
// comes from its factorisation).
template <class Model>
void BasicMovingHorizonEstimator<Model>::SolveWithGaussNewton(EstimatorSummary* summary) {
  constexpr double kRelativeTolerance = 1e-12;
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
    if (normal_equations_.PredictedDecrease() <= kRelativeTolerance * cost) {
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
    if (decrease <= kRelativeTolerance * cost) {
      ++iteration;
      report(EstimatorStatus::kConverged, "Gauss-Newton: converged");
      break;
    }
  }
  summary->iterations = iteration;
  summary->final_cost = cost;
}

template <class Model>
bool BasicMovingHorizonEstimator<Model>::EvaluateWindow(bool linearize, double* cost) {
  const int n = window_size();
  if (linearize) normal_equations_.Reset(n);
  *cost = 0.0;
  double block_cost = 0.0;
  JacobianBlock<kNy, kNx> measurement_x;
  JacobianBlock<kNy, kNu> measurement_u;
  Eigen::Matrix<double, kNy, 1> measurement_r;
  JacobianBlock<kNx, kNx> process_x, process_next, arrival_x;
  JacobianBlock<kNx, kNu> process_u;
  Eigen::Matrix<double, kNx, 1> process_r, arrival_r;
  double* measurement_jacobians[] = {measurement_x.data(), measurement_u.data()};
  double* process_jacobians[] = {process_x.data(), process_u.data(), process_next.data()};
  double* arrival_jacobians[] = {arrival_x.data()};
  auto evaluate = [&](ceres::ResidualBlockId block, double* r, double** jacobians) {
    const bool ok = problem_->EvaluateResidualBlock(block, true, &block_cost, r,
                                                    linearize ? jacobians : nullptr);
    *cost += block_cost;
    return ok && std::isfinite(block_cost);
  };
  if (!evaluate(arrival_block_, arrival_r.data(), arrival_jacobians)) return false;
  if (linearize) {
    Eigen::Matrix<double, kNx, kNz> jz;
    jz << arrival_x, Eigen::Matrix<double, kNx, kNu>::Zero();
    normal_equations_.AddNode(0, jz, arrival_r);
  }
  for (int k = 0; k < n; ++k) {
    const Node& node = nodes_[k];
    if (!evaluate(node.measurement_block, measurement_r.data(), measurement_jacobians)) {
      return false;
    }
    if (linearize) {
      Eigen::Matrix<double, kNy, kNz> jz;
      jz << measurement_x, measurement_u;
      normal_equations_.AddNode(k, jz, measurement_r);
    }
    if (k + 1 == n) break;
    if (!evaluate(node.process_block, process_r.data(), process_jacobians)) return false;
    if (linearize) {
      Eigen::Matrix<double, kNx, kNz> jz;
      jz << process_x, process_u;
      normal_equations_.AddInterval(k, jz, Eigen::Matrix<double, kNx, kNx>(process_next),
                                    process_r);
    }
  }
  return true;
}

template <class Model>
int BasicMovingHorizonEstimator<Model>::FixActiveBounds() {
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
void BasicMovingHorizonEstimator<Model>::SaveValues() {
  for (int k = 0; k < window_size(); ++k) {
    double* saved = &saved_values_[static_cast<size_t>(k) * kNz];
    std::copy(nodes_[k].x, nodes_[k].x + kNx, saved);
    std::copy(nodes_[k].u, nodes_[k].u + kNu, saved + kNx);
  }
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::RestoreValues() {
  for (int k = 0; k < window_size(); ++k) {
    const double* saved = &saved_values_[static_cast<size_t>(k) * kNz];
    std::copy(saved, saved + kNx, nodes_[k].x);
    std::copy(saved + kNx, saved + kNz, nodes_[k].u);
  }
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::ApplyStep(double alpha) {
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

template <class Model>
void BasicMovingHorizonEstimator<Model>::FillSummary(EstimatorSummary* summary) {
  const Node& newest = nodes_.back();
  summary->time = newest.data.time;
  summary->state = Eigen::Map<const Eigen::Matrix<double, kNx, 1>>(newest.x);
  summary->input = Eigen::Map<const Eigen::Matrix<double, kNu, 1>>(newest.u);
  summary->window_size = window_size();
  summary->active_bounds.setZero(kNx);
  for (int i = 0; i < kNx; ++i) {
    const double tolerance = 1e-9 * (1.0 + std::abs(newest.x[i]));
    if (newest.x[i] <= options_.state_lower[i] + tolerance) summary->active_bounds[i] = -1;
    if (newest.x[i] >= options_.state_upper[i] - tolerance) summary->active_bounds[i] = 1;
  }
  summary->on_bound = summary->active_bounds.cwiseAbs().sum() > 0;
  if (!options_.compute_covariance) return;
  // The Gauss-Newton (Laplace) covariance: the newest node's block of the
  // inverse normal matrix of the last step (linearised where that step
  // started), or re-linearised at the estimate after Ceres or a step that
  // held states on a bound.
  double cost = 0.0;
  if (step_covariance_ || (EvaluateWindow(true, &cost) && normal_equations_.Solve())) {
    summary->covariance =
        normal_equations_.NewestCovariance().template topLeftCorner<kNx, kNx>();
  } else {
    summary->covariance.setConstant(kNx, kNx, std::nan(""));
  }
  step_covariance_ = false;
}

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_MOVING_HORIZON_ESTIMATOR_H_
