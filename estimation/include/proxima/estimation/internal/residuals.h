#ifndef PROXIMA_ESTIMATION_INTERNAL_RESIDUALS_H_
#define PROXIMA_ESTIMATION_INTERNAL_RESIDUALS_H_

#include <cmath>

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "proxima/models/integrators.h"
#include "proxima/models/model_outputs.h"

namespace proxima {

/// The layout of a Ceres Jacobian block (row-major; a single column is the
/// same in either order, and Eigen insists on column-major for it).
template <int R, int C>
using JacobianBlock = Eigen::Matrix<double, R, C, (C == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;

/// Mutable data of one estimation node that the residuals read: the node's
/// measurement, which of its entries are present, and the length of the
/// interval to the next node. Residuals hold a pointer, so sliding the window
/// only rewrites this data.
template <int NY>
struct NodeData {
  Eigen::Matrix<double, NY, 1> measurement = Eigen::Matrix<double, NY, 1>::Zero();
  /// 1 where the entry was measured at this node, 0 where not (a multi-rate
  /// sample): an absent entry's residual is 0. An absent input keeps
  /// kAbsentInputSqrtWeight (estimator_options.h) on its held value instead.
  Eigen::Matrix<double, NY, 1> present = Eigen::Matrix<double, NY, 1>::Ones();
  double time = 0.0;
  double dt_next = 0.0;  ///< [s]; valid for all but the newest node
};

/// The measurement vector of an estimator of Model: the outputs, then the
/// measured inputs.
template <class Model>
inline constexpr int kMeasurementSize = ModelOutputs<Model>::kSize + Model::kNumInputs;

/// r = sqrt(V) mask (y - h(x, u)) with h(x, u) = [outputs h_o(x, u, p), u]:
/// the model's outputs (ModelOutputs: the measured states, or an
/// accelerometer's specific force too) and the measured inputs; absent
/// entries (NodeData::present) give 0.
template <class Model>
class MeasurementResidual : public ceres::SizedCostFunction<kMeasurementSize<Model>,
                                                            Model::kNumStates, Model::kNumInputs> {
 public:
  static constexpr int kNo = ModelOutputs<Model>::kSize;
  static constexpr int kNy = kMeasurementSize<Model>;
  MeasurementResidual(const NodeData<kNy>* node, const Model* model, const double* parameters,
                      const Eigen::Matrix<double, kNy, 1>& sqrt_weight)
      : node_(node), model_(model), parameters_(parameters), sqrt_weight_(sqrt_weight) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    constexpr int nx = Model::kNumStates, nu = Model::kNumInputs;
    const double* x = parameters[0];
    const double* u = parameters[1];
    const Eigen::Matrix<double, kNy, 1> w = sqrt_weight_.cwiseProduct(node_->present);
    double h[kNo];
    Eigen::Matrix<double, kNo, nx> hx;
    Eigen::Matrix<double, kNo, nu> hu;
    if constexpr (ModelOutputs<Model>::kIdentity) {
      for (int i = 0; i < kNo; ++i) h[i] = x[i];
    } else if (!LinearizeOutputs(*model_, x, u, parameters_, h, &hx, &hu)) {
      return false;
    }
    for (int i = 0; i < kNo; ++i) residuals[i] = w[i] * (node_->measurement[i] - h[i]);
    for (int i = 0; i < nu; ++i) {
      residuals[kNo + i] = w[kNo + i] * (node_->measurement[kNo + i] - u[i]);
    }
    // A non-finite residual is a failed evaluation (which the solvers
    // report), not a value for Ceres to warn about.
    for (int i = 0; i < kNy; ++i) {
      if (!std::isfinite(residuals[i])) return false;
    }
    if (jacobians && jacobians[0]) {
      Eigen::Map<JacobianBlock<kNy, nx>> j(jacobians[0]);
      j.setZero();
      if constexpr (ModelOutputs<Model>::kIdentity) {
        for (int i = 0; i < kNo; ++i) j(i, i) = -w[i];
      } else {
        j.template topRows<kNo>() = -(w.template head<kNo>().asDiagonal() * hx);
      }
    }
    if (jacobians && jacobians[1]) {
      Eigen::Map<JacobianBlock<kNy, nu>> j(jacobians[1]);
      j.setZero();
      if constexpr (!ModelOutputs<Model>::kIdentity) {
        j.template topRows<kNo>() = -(w.template head<kNo>().asDiagonal() * hu);
      }
      for (int i = 0; i < nu; ++i) j(kNo + i, i) = -w[kNo + i];
    }
    return true;
  }

 private:
  const NodeData<kNy>* node_;
  const Model* model_;
  const double* parameters_;
  Eigen::Matrix<double, kNy, 1> sqrt_weight_;
};

/// r = sqrt(W dt / dt_k) (x_{k+1} - F(x_k, u_k; dt_k)): the process noise of
/// the interval from node k, a random walk of fixed intensity whatever dt_k.
/// Jacobians of F are exact (Jets through the integrator, with the implicit
/// function theorem for GL4).
template <class Model>
class ProcessResidual : public ceres::SizedCostFunction<Model::kNumStates, Model::kNumStates,
                                                        Model::kNumInputs, Model::kNumStates> {
 public:
  static constexpr int kNx = Model::kNumStates, kNu = Model::kNumInputs;
  static constexpr int kNy = kMeasurementSize<Model>;
  ProcessResidual(const NodeData<kNy>* node, const DiscreteDynamics<Model>* dynamics,
                  const double* parameters, const Eigen::Matrix<double, kNx, 1>& sqrt_weight,
                  double nominal_dt)
      : node_(node),
        dynamics_(dynamics),
        parameters_(parameters),
        sqrt_weight_(sqrt_weight),
        nominal_dt_(nominal_dt) {}

  using IntervalCache = typename DiscreteDynamics<Model>::IntervalCache;

  /// Keeps the interval's discretisation in `cache` (not owned) instead of
  /// the residual's own: an estimator whose node data slide through its
  /// residuals moves the caches with them, so that each interval is
  /// discretised once while it stays in the window.
  void UseIntervalCache(IntervalCache* cache) { interval_cache_ = cache; }

  /// sqrt of the weight on the interval's residual.
  Eigen::Matrix<double, kNx, 1> ScaledSqrtWeight() const {
    return sqrt_weight_ * std::sqrt(nominal_dt_ / node_->dt_next);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* x = parameters[0];
    const double* u = parameters[1];
    const double* x_next = parameters[2];
    const Eigen::Matrix<double, kNx, 1> w = ScaledSqrtWeight();
    double predicted[kNx];
    const bool need_jacobians = jacobians && (jacobians[0] || jacobians[1] || jacobians[2]);
    typename DiscreteDynamics<Model>::Jacobians d;
    const bool ok =
        need_jacobians
            ? dynamics_->LinearizeStateInput(x, u, parameters_, node_->dt_next, predicted, &d,
                                             interval_cache_)
            : dynamics_->Step(x, u, parameters_, node_->dt_next, predicted, interval_cache_);
    if (!ok) return false;
    for (int i = 0; i < kNx; ++i) {
      residuals[i] = w[i] * (x_next[i] - predicted[i]);
      if (!std::isfinite(residuals[i])) return false;
    }
    if (!need_jacobians) return true;
    if (jacobians[0]) {
      Eigen::Map<JacobianBlock<kNx, kNx>> j(jacobians[0]);
      j = -(w.asDiagonal() * d.state);
    }
    if (jacobians[1]) {
      Eigen::Map<JacobianBlock<kNx, kNu>> j(jacobians[1]);
      j = -(w.asDiagonal() * d.input);
    }
    if (jacobians[2]) {
      Eigen::Map<JacobianBlock<kNx, kNx>> j(jacobians[2]);
      j = w.asDiagonal();
    }
    return true;
  }

 private:
  const NodeData<kNy>* node_;
  const DiscreteDynamics<Model>* dynamics_;
  const double* parameters_;
  Eigen::Matrix<double, kNx, 1> sqrt_weight_;
  double nominal_dt_;
  // The interval's discretisation, kept between evaluations (Ceres evaluates
  // a residual block on one thread at a time): its own, or the one it is
  // told to use.
  mutable IntervalCache own_interval_cache_;
  IntervalCache* interval_cache_ = &own_interval_cache_;
};

/// Quadratic prior on the first node, ||R (x - center)||^2, with R upper
/// triangular (the square-root information of the arrival cost).
template <int NX>
struct ArrivalCost {
  Eigen::Matrix<double, NX, 1> center = Eigen::Matrix<double, NX, 1>::Zero();
  Eigen::Matrix<double, NX, NX> sqrt_information = Eigen::Matrix<double, NX, NX>::Identity();
};

/// r = R (x_0 - center), reading an ArrivalCost that the estimator updates.
template <int NX>
class ArrivalResidual : public ceres::SizedCostFunction<NX, NX> {
 public:
  explicit ArrivalResidual(const ArrivalCost<NX>* arrival) : arrival_(arrival) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Matrix<double, NX, 1>> x(parameters[0]);
    Eigen::Map<Eigen::Matrix<double, NX, 1>> r(residuals);
    r = arrival_->sqrt_information * (x - arrival_->center);
    if (jacobians && jacobians[0]) {
      Eigen::Map<JacobianBlock<NX, NX>> j(jacobians[0]);
      j = arrival_->sqrt_information;
    }
    return true;
  }

 private:
  const ArrivalCost<NX>* arrival_;
};

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_INTERNAL_RESIDUALS_H_
