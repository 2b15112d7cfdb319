// The moving-horizon estimator's implementation: the window, the arrival
// cost, the Ceres solve and the summary (the Gauss-Newton solve is in
// moving_horizon_estimator_gauss_newton.h). Include it to instantiate the
// estimator for a model of your own; the library instantiates its three.
#ifndef PROXIMA_ESTIMATION_INTERNAL_MOVING_HORIZON_ESTIMATOR_IMPL_H_
#define PROXIMA_ESTIMATION_INTERNAL_MOVING_HORIZON_ESTIMATOR_IMPL_H_

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "proxima/estimation/internal/moving_horizon_estimator_core.h"
#include "proxima/estimation/internal/moving_horizon_estimator_gauss_newton.h"

namespace proxima::internal {

template <class Model>
MovingHorizonEstimatorImpl<Model>::MovingHorizonEstimatorImpl(const EstimatorOptions& options,
                                                              const Eigen::VectorXd& parameters,
                                                              Model model)
    : options_(options),
      parameters_(parameters),
      dynamics_(options.integrator, EstimatorIntegratorOptions(options), model),
      normal_equations_(std::max(options.window, 1)) {
  CheckEstimatorSetup(options_, parameters_, kNx, kNy, Model::kNumParameters);
  measurement_sqrt_weight_ = options_.measurement_weight.cwiseSqrt();
  process_sqrt_weight_ = options_.process_weight.cwiseSqrt();
  initial_arrival_.sqrt_information = options_.arrival_weight.cwiseSqrt().asDiagonal();
  internal::ConfigureEstimatorSolver(options_.max_iterations, &solver_options_);
  nodes_.reserve(options_.window);
  interval_caches_.resize(options_.window);
  saved_values_.resize(static_cast<size_t>(options_.window) * kNz);
  Rebuild();
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::Reset() {
  nodes_.clear();
  Rebuild();
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::Rebuild() {
  ceres::Problem::Options problem_options;
  problem_options.enable_fast_removal = false;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::InitialGuess(const Measurement& y,
                                                     const MeasurementMask& mask, double* x) const {
  for (int i = 0; i < kNx; ++i) {
    const double guess = i < kNm && mask[i] ? y[i] : 0.0;
    x[i] = std::min(std::max(guess, options_.state_lower[i]), options_.state_upper[i]);
  }
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::ClampToBounds(const double* x, double* clamped) const {
  for (int i = 0; i < kNx; ++i) {
    clamped[i] = std::min(std::max(x[i], options_.state_lower[i]), options_.state_upper[i]);
  }
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::StoreSample(double time, const Measurement& y,
                                                    const MeasurementMask& mask,
                                                    const double* x_guess, const double* previous_u,
                                                    Node* node) const {
  std::copy(x_guess, x_guess + kNx, node->x);
  node->data.measurement = mask.select(y, Measurement::Zero());
  node->data.present = mask.template cast<double>().matrix();
  for (int i = 0; i < kNu; ++i) {
    node->u[i] = mask[kNo + i] ? y[kNo + i] : previous_u[i];
    if (!mask[kNo + i]) {
      // Held, with a million times the variance: free, but defined on the
      // newest node, whose input no process residual reaches yet.
      node->data.measurement[kNo + i] = previous_u[i];
      node->data.present[kNo + i] = kAbsentInputSqrtWeight;
    }
  }
  node->data.time = time;
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::AddNode(double time, const Measurement& y,
                                                const MeasurementMask& mask,
                                                const double* x_guess) {
  const double zero_input[kNu] = {};
  const double* previous_u = nodes_.empty() ? zero_input : nodes_.back().u;
  nodes_.emplace_back();
  Node& node = nodes_.back();
  node.interval = &interval_caches_[nodes_.size() - 1];
  StoreSample(time, y, mask, x_guess, previous_u, &node);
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
      new MeasurementResidual<Model>(&node.data, &dynamics_.model(), parameters_.data(),
                                     measurement_sqrt_weight_),
      loss, node.x, node.u);
  if (nodes_.size() == 1) {
    arrival_block_ =
        problem_->AddResidualBlock(new ArrivalResidual<kNx>(&arrival_), nullptr, node.x);
    return;
  }
  Node& previous = nodes_[nodes_.size() - 2];
  previous.data.dt_next = time - previous.data.time;
  previous.process = new ProcessResidual<Model>(&previous.data, &dynamics_, parameters_.data(),
                                                process_sqrt_weight_, options_.dt);
  previous.process->UseIntervalCache(previous.interval);
  previous.process_block =
      problem_->AddResidualBlock(previous.process, nullptr, previous.x, previous.u, node.x);
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::UpdateArrivalCost() {
  const Node& first = nodes_[0];
  if (options_.arrival_update == ArrivalCostUpdate::kFrozen) {
    arrival_.sqrt_information = initial_arrival_.sqrt_information;
    arrival_.center = Eigen::Map<const Eigen::Matrix<double, kNx, 1>>(nodes_[1].x);
    return;
  }
  ArrivalCost<kNx> next;
  if (MarginalizeFirstNode(dynamics_, parameters_.data(), arrival_, first.x, first.u, first.data,
                           measurement_sqrt_weight_, first.process->ScaledSqrtWeight(),
                           first.data.dt_next, first.interval, &next)) {
    arrival_ = next;
  } else {
    // The model failed at the estimate: keep the information, move the centre.
    arrival_.center = Eigen::Map<const Eigen::Matrix<double, kNx, 1>>(nodes_[1].x);
  }
}

template <class Model>
void MovingHorizonEstimatorImpl<Model>::Slide(double time, const Measurement& y,
                                              const MeasurementMask& mask, const double* x_guess) {
  UpdateArrivalCost();
  const int n = window_size();
  // The intervals' discretisations move with the data; the oldest one's
  // cache goes to the newest node (a cache is right for whatever (dt, p)
  // it holds, so it needs no clearing).
  IntervalCache* const oldest_interval = nodes_[0].interval;
  for (int k = 0; k + 1 < n; ++k) {
    std::copy(nodes_[k + 1].x, nodes_[k + 1].x + kNx, nodes_[k].x);
    std::copy(nodes_[k + 1].u, nodes_[k + 1].u + kNu, nodes_[k].u);
    nodes_[k].data = nodes_[k + 1].data;
    nodes_[k].interval = nodes_[k + 1].interval;
    if (nodes_[k].process != nullptr) nodes_[k].process->UseIntervalCache(nodes_[k].interval);
  }
  Node& newest = nodes_[n - 1];
  newest.interval = oldest_interval;
  nodes_[n - 2].data.dt_next = time - nodes_[n - 2].data.time;
  StoreSample(time, y, mask, x_guess, nodes_[n - 2].u, &newest);
}

template <class Model>
bool MovingHorizonEstimatorImpl<Model>::AddSample(double time, const Measurement& y,
                                                  const MeasurementMask& given_mask,
                                                  const StateVector* start, std::string* reason) {
  if (!std::isfinite(time)) {
    throw std::invalid_argument("estimator sample time " + std::to_string(time) + " is not finite");
  }
  MeasurementMask mask = given_mask;
  skipped_entries_ = MaskNonFiniteEntries(measurement_sqrt_weight_, y, &mask);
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
    InitialGuess(y, mask, x0);
    arrival_.center = Eigen::Map<const StateVector>(x0);
    AddNode(time, y, mask, x0);
    if (start) ClampToBounds(start->data(), nodes_.back().x);
    return true;
  }
  const Node& last = nodes_.back();
  double guess[kNx];
  if (start) {
    std::copy(start->data(), start->data() + kNx, guess);
  } else if (!dynamics_.Step(last.x, last.u, parameters_.data(), time - last.data.time, guess,
                             last.interval)) {
    std::copy(last.x, last.x + kNx, guess);
  }
  ClampToBounds(guess, guess);
  if (window_size() < options_.window) {
    AddNode(time, y, mask, guess);
  } else {
    Slide(time, y, mask, guess);
  }
  return false;
}

template <class Model>
EstimatorSummary MovingHorizonEstimatorImpl<Model>::Update(double time, const Measurement& y,
                                                           const MeasurementMask& mask) {
  const auto start = std::chrono::steady_clock::now();
  std::string reset_reason;
  const bool reset = AddSample(time, y, mask, nullptr, &reset_reason);
  EstimatorSummary summary =
      SolveWindow(reset ? EstimatorStatus::kReset : EstimatorStatus::kConverged);
  if (reset) summary.message = "reset: " + reset_reason;
  summary.skipped_entries = skipped_entries_;
  summary.solve_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

template <class Model>
bool MovingHorizonEstimatorImpl<Model>::Push(double time, const Measurement& y,
                                             const MeasurementMask& mask,
                                             const StateVector* start) {
  std::string reset_reason;
  if (!AddSample(time, y, mask, start, &reset_reason)) return true;
  SolveWindow(EstimatorStatus::kReset);
  return false;
}

template <class Model>
EstimatorSummary MovingHorizonEstimatorImpl<Model>::SolveWindow(EstimatorStatus default_status) {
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
void MovingHorizonEstimatorImpl<Model>::SolveWithCeres(EstimatorSummary* summary) {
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

template <class Model>
void MovingHorizonEstimatorImpl<Model>::FillSummary(EstimatorSummary* summary) {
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
    summary->covariance = normal_equations_.NewestCovariance().template topLeftCorner<kNx, kNx>();
  } else {
    summary->covariance.setConstant(kNx, kNx, std::nan(""));
  }
  step_covariance_ = false;
}

}  // namespace proxima::internal

namespace proxima {

template <class Model>
BasicMovingHorizonEstimator<Model>::BasicMovingHorizonEstimator(const EstimatorOptions& options,
                                                                const Eigen::VectorXd& parameters,
                                                                Model model)
    : impl_(std::make_unique<internal::MovingHorizonEstimatorImpl<Model>>(options, parameters,
                                                                          model)) {}

template <class Model>
BasicMovingHorizonEstimator<Model>::~BasicMovingHorizonEstimator() = default;
template <class Model>
BasicMovingHorizonEstimator<Model>::BasicMovingHorizonEstimator(
    BasicMovingHorizonEstimator&&) noexcept = default;
template <class Model>
BasicMovingHorizonEstimator<Model>& BasicMovingHorizonEstimator<Model>::operator=(
    BasicMovingHorizonEstimator&&) noexcept = default;

template <class Model>
EstimatorSummary BasicMovingHorizonEstimator<Model>::Update(double time, const Measurement& y,
                                                            const MeasurementMask& mask) {
  return impl_->Update(time, y, mask);
}

template <class Model>
bool BasicMovingHorizonEstimator<Model>::Push(double time, const Measurement& y,
                                              const MeasurementMask& mask) {
  return impl_->Push(time, y, mask, nullptr);
}

template <class Model>
bool BasicMovingHorizonEstimator<Model>::Push(double time, const Measurement& y,
                                              const MeasurementMask& mask,
                                              const StateVector& start) {
  return impl_->Push(time, y, mask, &start);
}

template <class Model>
EstimatorSummary BasicMovingHorizonEstimator<Model>::Solve() {
  return impl_->Solve();
}

template <class Model>
void BasicMovingHorizonEstimator<Model>::Reset() {
  impl_->Reset();
}

template <class Model>
int BasicMovingHorizonEstimator<Model>::window_size() const {
  return impl_->window_size();
}

template <class Model>
const EstimatorOptions& BasicMovingHorizonEstimator<Model>::options() const {
  return impl_->options();
}

template <class Model>
typename BasicMovingHorizonEstimator<Model>::StateVector
BasicMovingHorizonEstimator<Model>::NodeState(int k) const {
  return impl_->NodeState(k);
}

template <class Model>
typename BasicMovingHorizonEstimator<Model>::InputVector
BasicMovingHorizonEstimator<Model>::NodeInput(int k) const {
  return impl_->NodeInput(k);
}

template <class Model>
double BasicMovingHorizonEstimator<Model>::NodeTime(int k) const {
  return impl_->NodeTime(k);
}

template <class Model>
ceres::Problem& BasicMovingHorizonEstimator<Model>::problem() {
  return impl_->problem();
}

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_INTERNAL_MOVING_HORIZON_ESTIMATOR_IMPL_H_
