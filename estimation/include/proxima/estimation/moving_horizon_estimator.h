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

#include "proxima/estimation/internal/arrival_cost_update.h"
#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/estimator_summary.h"
#include "proxima/estimation/internal/residuals.h"
#include "proxima/estimation/internal/window_normal_equations.h"
#include "proxima/models/accelerometer_model.h"
#include "proxima/models/model_outputs.h"
#include "proxima/models/translational_model.h"

// The implementation is in internal/moving_horizon_estimator_impl.h, compiled
// once for the models below (include it to instantiate another model).

namespace proxima {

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
  BasicMovingHorizonEstimator(const EstimatorOptions& options,
                              const Eigen::VectorXd& parameters,
                              Model model = Model());

  /// Adds the sample y (at `time` [s]) and re-estimates the window. An
  /// absent input is held from the previous node, with a million times its
  /// variance (kAbsentInputSqrtWeight): left to the model; the first sample after a (re)start should have p and v.
  /// Present entries that are not finite once weighted are left out and
  /// reported (EstimatorSummary::skipped_entries); a non-finite time throws
  /// std::invalid_argument.
  EstimatorSummary Update(double time, const Measurement& y,
                          const MeasurementMask& mask = MeasurementMask::Constant(true));

  /// Adds the sample without solving (the new node is the model's
  /// prediction); for offline smoothing, which solves every few samples.
  /// Returns false if the sample restarted the estimator (then it solved).
  bool Push(double time, const Measurement& y,
            const MeasurementMask& mask = MeasurementMask::Constant(true));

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
  bool AddSample(double time, const Measurement& y, const MeasurementMask& mask,
                 std::string* reason);
  void Rebuild();
  void AddNode(double time, const Measurement& y, const MeasurementMask& mask,
               const double* x_guess);
  void Slide(double time, const Measurement& y, const MeasurementMask& mask,
             const double* x_guess);
  // Writes the sample into a node: data, state guess, input guess (absent
  // inputs from `previous_u`, which may be the node's own).
  void StoreSample(double time, const Measurement& y, const MeasurementMask& mask,
                   const double* x_guess, const double* previous_u, Node* node) const;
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
  void InitialGuess(const Measurement& y, const MeasurementMask& mask, double* x) const;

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
  unsigned skipped_entries_ = 0;      // of the newest sample
};

/// The paper's estimator: the translational model x = [p, v, F].
using MovingHorizonEstimator = BasicMovingHorizonEstimator<TranslationalModel>;
extern template class BasicMovingHorizonEstimator<TranslationalModel>;
extern template class BasicMovingHorizonEstimator<ForceRateModel>;
extern template class BasicMovingHorizonEstimator<GaussMarkovForceModel>;
extern template class BasicMovingHorizonEstimator<AccelerometerModel>;

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_MOVING_HORIZON_ESTIMATOR_H_
