#ifndef PROXIMA_ESTIMATION_MOVING_HORIZON_ESTIMATOR_H_
#define PROXIMA_ESTIMATION_MOVING_HORIZON_ESTIMATOR_H_

#include <memory>

#include <Eigen/Core>

#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/estimator_summary.h"
#include "proxima/models/accelerometer_model.h"
#include "proxima/models/model_outputs.h"
#include "proxima/models/translational_model.h"

// The implementation (Ceres, the window, the solvers) is behind a pointer,
// in internal/moving_horizon_estimator_impl.h, compiled once for the models
// below (include it to instantiate another model): this header needs
// neither Ceres nor the internal headers.

namespace ceres {
class Problem;
}  // namespace ceres

namespace proxima {
namespace internal {
template <class Model>
class MovingHorizonEstimatorImpl;
}  // namespace internal

/// Nonlinear moving-horizon estimator on Ceres (the paper's Section IV).
///
/// The window holds up to N nodes; the decision variables of every node are
/// its state x_k AND its input u_k (the measured inputs are estimated too).
/// Residual blocks: the measurement y_k = [outputs, inputs] of every node
/// (the outputs are the measured states, or the model's ModelOutputs, e.g.
/// an accelerometer's; a mask leaves out the entries a multi-rate sample
/// lacks), the process noise x_{k+1} - F(x_k, u_k; dt_k) of every interval,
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
/// and the templated operator() of TranslationalModel (and optionally
/// kNumOutputs and Output, see ModelOutputs).
template <class Model>
class BasicMovingHorizonEstimator {
 public:
  static constexpr int kNx = Model::kNumStates;
  static_assert(kNx <= kMaxEstimatorStates, "a summary holds at most kMaxEstimatorStates");
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kNm = Model::kNumMeasuredStates;
  static constexpr int kNo = ModelOutputs<Model>::kSize;
  static constexpr int kNy = kNo + kNu;
  /// y = [outputs (kNo), inputs (kNu)].
  using Measurement = Eigen::Matrix<double, kNy, 1>;
  /// Which entries of y a sample has (true: measured). Absent entries may
  /// hold anything (NaN); present ones must be finite.
  using MeasurementMask = Eigen::Array<bool, kNy, 1>;
  using StateVector = Eigen::Matrix<double, kNx, 1>;
  using InputVector = Eigen::Matrix<double, kNu, 1>;
  using StateMatrix = Eigen::Matrix<double, kNx, kNx>;

  /// Throws std::invalid_argument if the options do not fit the model or the
  /// parameters (np values, e.g. [mass, drag]) are not finite.
  BasicMovingHorizonEstimator(const EstimatorOptions& options, const Eigen::VectorXd& parameters,
                              Model model = Model());
  ~BasicMovingHorizonEstimator();
  BasicMovingHorizonEstimator(BasicMovingHorizonEstimator&&) noexcept;
  BasicMovingHorizonEstimator& operator=(BasicMovingHorizonEstimator&&) noexcept;

  /// Adds the sample y (at `time` [s]) and re-estimates the window. An
  /// absent input is held from the previous node, with a million times its
  /// variance (kAbsentInputSqrtWeight): left to the model; the first sample after a (re)start
  /// should have p and v. Present entries that are not finite once weighted are left out and
  /// reported (EstimatorSummary::skipped_entries); a non-finite time throws
  /// std::invalid_argument.
  EstimatorSummary Update(double time, const Measurement& y,
                          const MeasurementMask& mask = MeasurementMask::Constant(true));

  /// Adds the sample without solving (the new node is the model's
  /// prediction); for offline smoothing, which solves every few samples.
  /// Returns false if the sample restarted the estimator (then it solved).
  bool Push(double time, const Measurement& y,
            const MeasurementMask& mask = MeasurementMask::Constant(true));
  /// As Push, the new node starting from `start` (clamped to the bounds)
  /// instead of the model's prediction: a smoother starts its windows from
  /// a filter's estimates, as near the optimum as one can be without
  /// solving, where a prediction over many unsolved samples drifts.
  bool Push(double time, const Measurement& y, const MeasurementMask& mask,
            const StateVector& start);

  /// Re-estimates the window as it is.
  EstimatorSummary Solve();

  /// Forgets everything; the next sample restarts the estimator.
  void Reset();

  int window_size() const;
  const EstimatorOptions& options() const;
  /// Estimate of node k of the window (0 is the oldest).
  StateVector NodeState(int k) const;
  InputVector NodeInput(int k) const;
  /// Time of node k [s].
  double NodeTime(int k) const;
  /// The window's problem, for inspection (Problem::Evaluate, bounds): its
  /// parameter blocks are the nodes' x and u, oldest first. Adding or
  /// removing blocks, or changing values, is not supported.
  ceres::Problem& problem();

 private:
  std::unique_ptr<internal::MovingHorizonEstimatorImpl<Model>> impl_;
};

/// The paper's estimator: the translational model x = [p, v, F].
using MovingHorizonEstimator = BasicMovingHorizonEstimator<TranslationalModel>;
extern template class BasicMovingHorizonEstimator<TranslationalModel>;
extern template class BasicMovingHorizonEstimator<ForceRateModel>;
extern template class BasicMovingHorizonEstimator<GaussMarkovForceModel>;
extern template class BasicMovingHorizonEstimator<AccelerometerModel>;

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_MOVING_HORIZON_ESTIMATOR_H_
