// The EKF observer's implementation. Include it to instantiate the observer
// for a model of your own; the library instantiates its four models.
#ifndef PROXIMA_ESTIMATION_INTERNAL_EKF_OBSERVER_IMPL_H_
#define PROXIMA_ESTIMATION_INTERNAL_EKF_OBSERVER_IMPL_H_

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "proxima/estimation/ekf_observer.h"
#include "proxima/estimation/internal/residuals.h"

namespace proxima {

template <class Model>
BasicEkfObserver<Model>::BasicEkfObserver(const EstimatorOptions& options,
                                          const Eigen::VectorXd& parameters, Model model)
    : options_(options),
      parameters_(parameters),
      dynamics_(options.integrator, EstimatorIntegratorOptions(options), model) {
  CheckEstimatorSetup(options_, parameters_, kNx, kNy, Model::kNumParameters);
  if ((options_.measurement_weight.tail(kNu).array() <= 0.0).any()) {
    throw std::invalid_argument("EKF needs positive input weights (input noise)");
  }
}

template <class Model>
EstimatorSummary BasicEkfObserver<Model>::Update(double time, const Measurement& y,
                                                 const MeasurementMask& given_mask) {
  const auto start = std::chrono::steady_clock::now();
  if (!std::isfinite(time)) {
    throw std::invalid_argument("EKF sample time " + std::to_string(time) + " is not finite");
  }
  MeasurementMask mask = given_mask;
  EstimatorSummary summary;
  summary.skipped_entries =
      MaskNonFiniteEntries(Measurement(options_.measurement_weight.cwiseSqrt()), y, &mask);
  summary.status = EstimatorStatus::kConverged;
  const double dt = time - time_;
  if (!initialized_ || !(dt > 0.0) || dt > options_.max_gap) {
    summary.status = EstimatorStatus::kReset;
    summary.message = !initialized_ ? "reset: first sample" : "reset: gap or non-increasing time";
    for (int i = 0; i < kNx; ++i) x_[i] = i < kNm && mask[i] ? y[i] : 0.0;
    ClipToBounds();
    covariance_ = options_.arrival_weight.cwiseInverse().asDiagonal();
    initialized_ = true;
  } else if (!Predict(dt)) {
    summary.status = EstimatorStatus::kSolverFailure;
    summary.message = "model evaluation failed; estimate not predicted";
  }
  for (int i = 0; i < kNu; ++i) {
    input_present_[i] = mask[kNo + i];
    if (mask[kNo + i]) input_[i] = y[kNo + i];
  }
  if (!Correct(y, mask) && summary.status == EstimatorStatus::kConverged) {
    summary.status = EstimatorStatus::kSolverFailure;
    summary.message = "output model failed; estimate not corrected";
  }
  time_ = time;
  summary.active_bounds = ClipToBounds();
  summary.time = time;
  summary.state = x_;
  summary.input = input_;
  summary.covariance = covariance_;
  summary.on_bound = summary.active_bounds.cwiseAbs().sum() > 0;
  summary.window_size = 1;
  summary.solve_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

template <class Model>
bool BasicEkfObserver<Model>::Predict(double dt) {
  typename DiscreteDynamics<Model>::Jacobians d;
  Eigen::Matrix<double, kNx, 1> next;
  if (!dynamics_.LinearizeStateInput(x_.data(), input_.data(), parameters_.data(), dt, next.data(),
                                     &d, &interval_cache_)) {
    return false;
  }
  const Eigen::Matrix<double, kNx, 1> process_variance =
      options_.process_weight.cwiseInverse() * (dt / options_.dt);
  const Eigen::Matrix<double, kNu, 1> input_variance = InputVariance();
  covariance_ = d.state * covariance_ * d.state.transpose() +
                d.input * input_variance.asDiagonal() * d.input.transpose();
  covariance_.diagonal() += process_variance;
  x_ = next;
  return true;
}

template <class Model>
auto BasicEkfObserver<Model>::InputVariance() const -> Eigen::Matrix<double, kNu, 1> {
  Eigen::Matrix<double, kNu, 1> variance = options_.measurement_weight.tail(kNu).cwiseInverse();
  for (int i = 0; i < kNu; ++i) {
    if (!input_present_[i]) variance[i] *= kAbsentInputVarianceFactor;
  }
  return variance;
}

template <class Model>
bool BasicEkfObserver<Model>::Correct(const Measurement& y, const MeasurementMask& mask) {
  double h[kNo];
  Eigen::Matrix<double, kNo, kNx> hx;
  Eigen::Matrix<double, kNo, kNu> hu;
  if (!LinearizeOutputs(dynamics_.model(), x_.data(), input_.data(), parameters_.data(), h, &hx,
                        &hu)) {
    return false;
  }
  const Eigen::Matrix<double, kNx, 1> x0 = x_;
  const Eigen::Matrix<double, kNu, 1> input_variance = InputVariance();
  for (int i = 0; i < kNo; ++i) {
    const double weight = options_.measurement_weight[i];
    if (weight <= 0.0 || !mask[i]) continue;
    const Eigen::Matrix<double, 1, kNx> row = hx.row(i);
    const double innovation_variance = (row * covariance_ * row.transpose())(0, 0) + 1.0 / weight +
                                       hu.row(i).cwiseAbs2().dot(input_variance);
    const Eigen::Matrix<double, kNx, 1> pht = covariance_ * row.transpose();
    const Eigen::Matrix<double, kNx, 1> gain = pht / innovation_variance;
    x_ += gain * (y[i] - h[i] - row.dot(x_ - x0));
    covariance_ -= gain * pht.transpose();
  }
  covariance_ = 0.5 * (covariance_ + covariance_.transpose()).eval();
  return true;
}

template <class Model>
auto BasicEkfObserver<Model>::ClipToBounds() -> Eigen::Matrix<int, kNx, 1> {
  Eigen::Matrix<int, kNx, 1> active = Eigen::Matrix<int, kNx, 1>::Zero();
  for (int i = 0; i < kNx; ++i) {
    if (x_[i] <= options_.state_lower[i]) {
      x_[i] = options_.state_lower[i];
      active[i] = -1;
    } else if (x_[i] >= options_.state_upper[i]) {
      x_[i] = options_.state_upper[i];
      active[i] = 1;
    }
  }
  return active;
}

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_INTERNAL_EKF_OBSERVER_IMPL_H_
