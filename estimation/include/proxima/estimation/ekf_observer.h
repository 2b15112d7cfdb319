#ifndef PROXIMA_ESTIMATION_EKF_OBSERVER_H_
#define PROXIMA_ESTIMATION_EKF_OBSERVER_H_

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/estimator_summary.h"
#include "proxima/estimation/internal/residuals.h"
#include "proxima/models/integrators.h"
#include "proxima/models/accelerometer_model.h"
#include "proxima/models/model_outputs.h"
#include "proxima/models/translational_model.h"

namespace proxima {

/// Extended Kalman filter over the same model, state and weights as the MHE:
/// the usual disturbance observer of MAV controllers, and the baseline the
/// MHE is measured against.
///
/// The weights are read as inverse covariances. The measured inputs drive the
/// prediction; their noise (variance 1 / input weight) enters the process
/// noise through the input Jacobian, which makes the filter the exact
/// marginal of the MHE's problem for a linear model. A measured state with
/// zero weight, or absent from a sample (the mask), is treated as unmeasured
/// (and one that is not finite once weighted is left out, and reported);
/// an absent input is held from the previous sample with a million times its
/// variance (left to the force and the model, as the MHE leaves it free);
/// outputs are linearised at the prediction (exact for outputs linear in x,
/// as an accelerometer's are at given inputs). States are clipped to their bounds
/// after each update (and the summary says so).
template <class Model>
class BasicEkfObserver {
 public:
  static constexpr int kNx = Model::kNumStates;
  static_assert(kNx <= kMaxEstimatorStates, "a summary holds at most kMaxEstimatorStates");
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kNm = Model::kNumMeasuredStates;
  static constexpr int kNo = ModelOutputs<Model>::kSize;
  static constexpr int kNy = kNo + kNu;
  /// y = [outputs (kNo), inputs (kNu)], as the MHE's.
  using Measurement = Eigen::Matrix<double, kNy, 1>;
  /// Which entries of y a sample has (true: measured).
  using MeasurementMask = Eigen::Array<bool, kNy, 1>;
  using StateMatrix = Eigen::Matrix<double, kNx, kNx>;

  /// Throws std::invalid_argument for options that do not fit the model,
  /// non-finite parameters, or a zero input weight.
  BasicEkfObserver(const EstimatorOptions& options, const Eigen::VectorXd& parameters,
                   Model model = Model())
      : options_(options),
        parameters_(parameters),
        dynamics_(options.integrator, EstimatorIntegratorOptions(options), model) {
    CheckEstimatorSetup(options_, parameters_, kNx, kNy, Model::kNumParameters);
    if ((options_.measurement_weight.tail(kNu).array() <= 0.0).any()) {
      throw std::invalid_argument("EKF needs positive input weights (input noise)");
    }
  }

  /// Predicts to `time` with the previous sample's inputs, then corrects with
  /// the present outputs of y.
  EstimatorSummary Update(double time, const Measurement& y,
                          const MeasurementMask& given_mask = MeasurementMask::Constant(true)) {
    const auto start = std::chrono::steady_clock::now();
    if (!std::isfinite(time)) {
      throw std::invalid_argument("EKF sample time " + std::to_string(time) + " is not finite");
    }
    MeasurementMask mask = given_mask;
    EstimatorSummary summary;
    summary.skipped_entries = MaskNonFiniteEntries(
        Measurement(options_.measurement_weight.cwiseSqrt()), y, &mask);
    summary.status = EstimatorStatus::kConverged;
    const double dt = time - time_;
    if (!initialized_ || !(dt > 0.0) || dt > options_.max_gap) {
      summary.status = EstimatorStatus::kReset;
      summary.message = !initialized_ ? "reset: first sample"
                                      : "reset: gap or non-increasing time";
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

  void Reset() { initialized_ = false; }
  const Eigen::Matrix<double, kNx, 1>& state() const { return x_; }
  const StateMatrix& covariance() const { return covariance_; }

 private:
  bool Predict(double dt) {
    typename DiscreteDynamics<Model>::Jacobians d;
    Eigen::Matrix<double, kNx, 1> next;
    if (!dynamics_.LinearizeStateInput(x_.data(), input_.data(), parameters_.data(), dt,
                             next.data(), &d)) {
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

  Eigen::Matrix<double, kNu, 1> InputVariance() const {
    Eigen::Matrix<double, kNu, 1> variance = options_.measurement_weight.tail(kNu).cwiseInverse();
    for (int i = 0; i < kNu; ++i) {
      if (!input_present_[i]) variance[i] *= kAbsentInputVarianceFactor;
    }
    return variance;
  }

  // Sequential scalar updates (diagonal R) on the outputs linearised at the
  // prediction; the inputs' noise adds to each output's variance.
  bool Correct(const Measurement& y, const MeasurementMask& mask) {
    double h[kNo];
    Eigen::Matrix<double, kNo, kNx> hx;
    Eigen::Matrix<double, kNo, kNu> hu;
    if (!LinearizeOutputs(dynamics_.model(), x_.data(), input_.data(), parameters_.data(), h,
                          &hx, &hu)) {
      return false;
    }
    const Eigen::Matrix<double, kNx, 1> x0 = x_;
    const Eigen::Matrix<double, kNu, 1> input_variance = InputVariance();
    for (int i = 0; i < kNo; ++i) {
      const double weight = options_.measurement_weight[i];
      if (weight <= 0.0 || !mask[i]) continue;
      const Eigen::Matrix<double, 1, kNx> row = hx.row(i);
      const double innovation_variance = (row * covariance_ * row.transpose())(0, 0) +
                                         1.0 / weight +
                                         hu.row(i).cwiseAbs2().dot(input_variance);
      const Eigen::Matrix<double, kNx, 1> pht = covariance_ * row.transpose();
      const Eigen::Matrix<double, kNx, 1> gain = pht / innovation_variance;
      x_ += gain * (y[i] - h[i] - row.dot(x_ - x0));
      covariance_ -= gain * pht.transpose();
    }
    covariance_ = 0.5 * (covariance_ + covariance_.transpose()).eval();
    return true;
  }

  Eigen::Matrix<int, kNx, 1> ClipToBounds() {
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

  EstimatorOptions options_;
  Eigen::VectorXd parameters_;
  DiscreteDynamics<Model> dynamics_;
  Eigen::Matrix<double, kNx, 1> x_ = Eigen::Matrix<double, kNx, 1>::Zero();
  static constexpr double kAbsentInputVarianceFactor =
      1.0 / (kAbsentInputSqrtWeight * kAbsentInputSqrtWeight);
  Eigen::Matrix<double, kNu, 1> input_ = Eigen::Matrix<double, kNu, 1>::Zero();
  Eigen::Array<bool, kNu, 1> input_present_ = Eigen::Array<bool, kNu, 1>::Constant(true);
  StateMatrix covariance_ = StateMatrix::Identity();
  double time_ = 0.0;
  bool initialized_ = false;
};

/// The force observer of the translational model x = [p, v, F].
using EkfForceObserver = BasicEkfObserver<TranslationalModel>;
extern template class BasicEkfObserver<TranslationalModel>;
extern template class BasicEkfObserver<ForceRateModel>;
extern template class BasicEkfObserver<GaussMarkovForceModel>;
extern template class BasicEkfObserver<AccelerometerModel>;

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_EKF_OBSERVER_H_
