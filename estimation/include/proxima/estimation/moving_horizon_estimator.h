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

 private:
  struct Node {
    double x[kNx];
    double u[kNu];
    NodeData<kNy> data;
    ProcessResidual<Model>* process = nullptr;  // owned by the problem
  };

  // Adds the sample; true if it restarted the estimator (with *reason).
  bool AddSample(double time, const Measurement& y, std::string* reason);
  void Rebuild();
  void AddNode(double time, const Measurement& y, const double* x_guess);
  void Slide(double time, const Measurement& y, const double* x_guess);
  void UpdateArrivalCost();
  EstimatorSummary SolveWindow(EstimatorStatus default_status);
  void FillSummary(EstimatorSummary* summary) const;
  StateMatrix NewestCovariance() const;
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
  ceres::Solver::Options solver_options_;
};

/// The paper's estimator: the translational model x = [p, v, F].
using MovingHorizonEstimator = BasicMovingHorizonEstimator<TranslationalModel>;
extern template class BasicMovingHorizonEstimator<TranslationalModel>;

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
      dynamics_(options.integrator, EstimatorIntegratorOptions(options), model) {
  CheckEstimatorSetup(options_, parameters_, kNx, kNy, Model::kNumParameters);
  measurement_sqrt_weight_ = options_.measurement_weight.cwiseSqrt();
  process_sqrt_weight_ = options_.process_weight.cwiseSqrt();
  initial_arrival_.sqrt_information =
      options_.arrival_weight.cwiseSqrt().asDiagonal();
  internal::ConfigureEstimatorSolver(options_.max_iterations, &solver_options_);
  nodes_.reserve(options_.window);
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
  problem_->AddResidualBlock(
      new MeasurementResidual<Model>(&node.data, measurement_sqrt_weight_), loss,
      node.x, node.u);
  if (nodes_.size() == 1) {
    problem_->AddResidualBlock(new ArrivalResidual<kNx>(&arrival_), nullptr, node.x);
    return;
  }
  Node& previous = nodes_[nodes_.size() - 2];
  previous.data.dt_next = time - previous.data.time;
  previous.process = new ProcessResidual<Model>(
      &previous.data, &dynamics_, parameters_.data(), process_sqrt_weight_, options_.dt);
  problem_->AddResidualBlock(previous.process, nullptr, previous.x, previous.u,
                             node.x);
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
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options_, problem_.get(), &ceres_summary);
  EstimatorSummary summary;
  summary.status = default_status;
  if (!ceres_summary.IsSolutionUsable()) {
    summary.status = EstimatorStatus::kSolverFailure;
    std::copy(guess, guess + kNx, newest.x);
  } else if (default_status != EstimatorStatus::kReset) {
    summary.status = ceres_summary.termination_type == ceres::CONVERGENCE
                         ? EstimatorStatus::kConverged
                         : EstimatorStatus::kIterationLimit;
  }
  summary.message = ceres_summary.message;
  summary.iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  FillSummary(&summary);
  summary.solve_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::FillSummary(EstimatorSummary* summary) const {
  const Node& newest = nodes_.back();
  summary->time = newest.data.time;
  summary->state = Eigen::Map<const Eigen::VectorXd>(newest.x, kNx);
  summary->input = Eigen::Map<const Eigen::VectorXd>(newest.u, kNu);
  summary->window_size = window_size();
  summary->active_bounds = Eigen::VectorXi::Zero(kNx);
  for (int i = 0; i < kNx; ++i) {
    const double tolerance = 1e-9 * (1.0 + std::abs(newest.x[i]));
    if (newest.x[i] <= options_.state_lower[i] + tolerance) summary->active_bounds[i] = -1;
    if (newest.x[i] >= options_.state_upper[i] - tolerance) summary->active_bounds[i] = 1;
  }
  summary->on_bound = summary->active_bounds.cwiseAbs().sum() > 0;
  if (options_.compute_covariance) summary->covariance = NewestCovariance();
}

// The Gauss-Newton Hessian of the window is block tridiagonal in the nodes'
// z_k = [x_k, u_k]; eliminating the nodes from the oldest forward leaves the
// newest node's information matrix, whose inverse is its marginal covariance.
template <class Model>
typename BasicMovingHorizonEstimator<Model>::StateMatrix
BasicMovingHorizonEstimator<Model>::NewestCovariance() const {
  constexpr int nz = kNx + kNu;
  using Block = Eigen::Matrix<double, nz, nz>;
  Block measurement_information = Block::Zero();
  for (int i = 0; i < kNm; ++i) {
    measurement_information(i, i) = options_.measurement_weight[i];
  }
  for (int i = 0; i < kNu; ++i) {
    measurement_information(kNx + i, kNx + i) = options_.measurement_weight[kNm + i];
  }
  Block schur = measurement_information;
  schur.template topLeftCorner<kNx, kNx>() +=
      arrival_.sqrt_information.transpose() * arrival_.sqrt_information;
  for (int k = 0; k + 1 < window_size(); ++k) {
    const Node& node = nodes_[k];
    typename DiscreteDynamics<Model>::Jacobians d;
    double predicted[kNx];
    Eigen::Matrix<double, kNx, nz> jz;  // d r / d z_k (unweighted: -[A B])
    if (dynamics_.LinearizeStateInput(node.x, node.u, parameters_.data(), node.data.dt_next,
                            predicted, &d)) {
      jz << -d.state, -d.input;
    } else {
      jz.setZero();
    }
    const Eigen::Matrix<double, kNx, 1> w = node.process->ScaledSqrtWeight().array().square();
    // Residual r = x_{k+1} - F(z_k), information diag(w).
    schur += jz.transpose() * w.asDiagonal() * jz;
    const Eigen::Matrix<double, nz, kNx> coupling = jz.transpose() * w.asDiagonal();
    Block next = measurement_information;
    next.template topLeftCorner<kNx, kNx>() += Eigen::Matrix<double, kNx, kNx>(w.asDiagonal());
    next.template topLeftCorner<kNx, kNx>() -=
        coupling.transpose() * schur.ldlt().solve(coupling);
    schur = next;
  }
  const Block covariance = schur.ldlt().solve(Block::Identity());
  return covariance.template topLeftCorner<kNx, kNx>();
}

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_MOVING_HORIZON_ESTIMATOR_H_
