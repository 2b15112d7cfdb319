#ifndef PROXIMA_ESTIMATION_EKF_OBSERVER_H_
#define PROXIMA_ESTIMATION_EKF_OBSERVER_H_

#include <Eigen/Core>

#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/estimator_summary.h"
#include "proxima/models/accelerometer_model.h"
#include "proxima/models/integrators.h"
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
                   Model model = Model());

  /// Predicts to `time` with the previous sample's inputs, then corrects with
  /// the present outputs of y.
  EstimatorSummary Update(double time, const Measurement& y,
                          const MeasurementMask& given_mask = MeasurementMask::Constant(true));

  void Reset() { initialized_ = false; }
  const Eigen::Matrix<double, kNx, 1>& state() const { return x_; }
  const StateMatrix& covariance() const { return covariance_; }

 private:
  bool Predict(double dt);
  Eigen::Matrix<double, kNu, 1> InputVariance() const;
  // Sequential scalar updates (diagonal R) on the outputs linearised at the
  // prediction; the inputs' noise adds to each output's variance.
  bool Correct(const Measurement& y, const MeasurementMask& mask);
  Eigen::Matrix<int, kNx, 1> ClipToBounds();

  EstimatorOptions options_;
  Eigen::VectorXd parameters_;
  DiscreteDynamics<Model> dynamics_;
  // GL4's interval matrices, kept across predictions (refilled when dt or
  // the parameters change).
  typename DiscreteDynamics<Model>::IntervalCache interval_cache_;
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
// The implementation is in internal/ekf_observer_impl.h, compiled once for
// the library's models (include it to instantiate another model).
extern template class BasicEkfObserver<TranslationalModel>;
extern template class BasicEkfObserver<ForceRateModel>;
extern template class BasicEkfObserver<GaussMarkovForceModel>;
extern template class BasicEkfObserver<AccelerometerModel>;

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_EKF_OBSERVER_H_
