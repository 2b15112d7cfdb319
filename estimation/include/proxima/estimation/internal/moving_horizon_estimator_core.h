// The moving-horizon estimator's window and solvers, behind
// BasicMovingHorizonEstimator (which holds it by pointer, so that its public
// header needs neither Ceres nor these internals).
#ifndef PROXIMA_ESTIMATION_INTERNAL_MOVING_HORIZON_ESTIMATOR_CORE_H_
#define PROXIMA_ESTIMATION_INTERNAL_MOVING_HORIZON_ESTIMATOR_CORE_H_

#include <memory>
#include <string>
#include <vector>

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/estimator_summary.h"
#include "proxima/estimation/internal/arrival_cost_update.h"
#include "proxima/estimation/internal/residuals.h"
#include "proxima/estimation/internal/window_normal_equations.h"
#include "proxima/estimation/moving_horizon_estimator.h"
#include "proxima/models/integrators.h"
#include "proxima/models/model_outputs.h"

namespace proxima::internal {

/// Sets the options' linear solver: sparse Cholesky where available.
void ConfigureEstimatorSolver(int max_iterations, ceres::Solver::Options* options);

/// The estimator itself: see BasicMovingHorizonEstimator for what it does.
template <class Model>
class MovingHorizonEstimatorImpl {
 public:
  using Public = BasicMovingHorizonEstimator<Model>;
  static constexpr int kNx = Public::kNx, kNu = Public::kNu, kNm = Public::kNm, kNo = Public::kNo,
                       kNy = Public::kNy;
  using Measurement = typename Public::Measurement;
  using MeasurementMask = typename Public::MeasurementMask;
  using StateVector = typename Public::StateVector;
  using InputVector = typename Public::InputVector;

  MovingHorizonEstimatorImpl(const EstimatorOptions& options, const Eigen::VectorXd& parameters,
                             Model model);

  // The public class's operations, which forward here.
  EstimatorSummary Update(double time, const Measurement& y, const MeasurementMask& mask);
  bool Push(double time, const Measurement& y, const MeasurementMask& mask,
            const StateVector* start);
  EstimatorSummary Solve() { return SolveWindow(EstimatorStatus::kConverged); }
  void Reset();
  int window_size() const { return static_cast<int>(nodes_.size()); }
  const EstimatorOptions& options() const { return options_; }
  StateVector NodeState(int k) const { return Eigen::Map<const StateVector>(nodes_.at(k).x); }
  InputVector NodeInput(int k) const { return Eigen::Map<const InputVector>(nodes_.at(k).u); }
  double NodeTime(int k) const { return nodes_[k].data.time; }
  ceres::Problem& problem() { return *problem_; }

 private:
  using IntervalCache = typename DiscreteDynamics<Model>::IntervalCache;
  struct Node {
    double x[kNx];
    double u[kNu];
    NodeData<kNy> data;
    ProcessResidual<Model>* process = nullptr;  // owned by the problem
    // The discretisation of the interval to the next node (one of
    // interval_caches_), which moves with the data as the window slides.
    IntervalCache* interval = nullptr;
    ceres::ResidualBlockId measurement_block = nullptr;
    ceres::ResidualBlockId process_block = nullptr;  // to the next node
  };
  using NormalEquations = WindowNormalEquations<kNx, kNu>;
  static constexpr int kNz = NormalEquations::kNz;

  // Adds the sample, its node's state from `start` (clamped to the bounds)
  // or, when null, the model's prediction (on a restart, the measurement);
  // true if it restarted the estimator (with *reason).
  bool AddSample(double time, const Measurement& y, const MeasurementMask& mask,
                 const StateVector* start, std::string* reason);
  void Rebuild();
  void AddNode(double time, const Measurement& y, const MeasurementMask& mask,
               const double* x_guess);
  void Slide(double time, const Measurement& y, const MeasurementMask& mask, const double* x_guess);
  void ClampToBounds(const double* x, double* clamped) const;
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
  std::vector<Node> nodes_;                     // reserved to the window: never reallocates
  std::vector<IntervalCache> interval_caches_;  // one per node of the window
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

}  // namespace proxima::internal

#endif  // PROXIMA_ESTIMATION_INTERNAL_MOVING_HORIZON_ESTIMATOR_CORE_H_
