#ifndef PROXIMA_ESTIMATION_INTERNAL_ARRIVAL_COST_UPDATE_H_
#define PROXIMA_ESTIMATION_INTERNAL_ARRIVAL_COST_UPDATE_H_

#include <Eigen/QR>

#include "proxima/estimation/internal/residuals.h"

namespace proxima {

/// Carries the arrival cost over the node that leaves the window (Kuhl et al.
/// 2011): the quadratic prior on x0, the measurement of node 0 (its present
/// entries, the outputs linearised) and the
/// process model to x1, linearised at the current estimate (x0, u0), are
/// marginalised over (x0, u0) by one QR factorisation. The result is the
/// prior on x1, an EKF step in square-root information form. `interval`
/// caches the interval's discretisation (null: none). Returns false if the
/// model fails at (x0, u0).
template <class Model>
bool MarginalizeFirstNode(
    const DiscreteDynamics<Model>& dynamics, const double* parameters,
    const ArrivalCost<Model::kNumStates>& prior, const double* x0, const double* u0,
    const NodeData<kMeasurementSize<Model>>& node,
    const Eigen::Matrix<double, kMeasurementSize<Model>, 1>& measurement_sqrt_weight,
    const Eigen::Matrix<double, Model::kNumStates, 1>& process_sqrt_weight, double dt,
    typename DiscreteDynamics<Model>::IntervalCache* interval,
    ArrivalCost<Model::kNumStates>* next) {
  constexpr int nx = Model::kNumStates, nu = Model::kNumInputs, m = ModelOutputs<Model>::kSize,
                ny = m + nu;
  constexpr int rows = nx + ny + nx, cols = nx + nu + nx + 1;
  typename DiscreteDynamics<Model>::Jacobians d;
  double predicted[nx];
  if (!dynamics.LinearizeStateInput(x0, u0, parameters, dt, predicted, &d, interval)) return false;
  const Eigen::Map<const Eigen::Matrix<double, nx, 1>> x(x0);
  const Eigen::Map<const Eigen::Matrix<double, nu, 1>> u(u0);

  // Unknowns [dx0, du0, x1 | rhs]; each block row is sqrt-weighted.
  Eigen::Matrix<double, rows, cols> a = Eigen::Matrix<double, rows, cols>::Zero();
  a.template block<nx, nx>(0, 0) = prior.sqrt_information;
  a.template block<nx, 1>(0, cols - 1) = prior.sqrt_information * (prior.center - x);
  // Output rows: w (y - h - Hx dx0 - Hu du0), linearised at (x0, u0).
  double h[m];
  Eigen::Matrix<double, m, nx> hx;
  Eigen::Matrix<double, m, nu> hu;
  if (!LinearizeOutputs(dynamics.model(), x0, u0, parameters, h, &hx, &hu)) return false;
  const Eigen::Matrix<double, ny, 1> v = measurement_sqrt_weight.cwiseProduct(node.present);
  for (int i = 0; i < m; ++i) {
    a.template block<1, nx>(nx + i, 0) = v[i] * hx.row(i);
    a.template block<1, nu>(nx + i, nx) = v[i] * hu.row(i);
    a(nx + i, cols - 1) = v[i] * (node.measurement[i] - h[i]);
  }
  for (int i = 0; i < nu; ++i) {
    a(nx + m + i, nx + i) = v[m + i];
    a(nx + m + i, cols - 1) = v[m + i] * (node.measurement[m + i] - u[i]);
  }
  const auto w = process_sqrt_weight.asDiagonal();
  a.template block<nx, nx>(nx + ny, 0) = -(w * d.state);
  a.template block<nx, nu>(nx + ny, nx) = -(w * d.input);
  a.template block<nx, nx>(nx + ny, nx + nu) = w;
  for (int i = 0; i < nx; ++i) {
    a(nx + ny + i, cols - 1) = process_sqrt_weight[i] * predicted[i];
  }

  const Eigen::HouseholderQR<Eigen::Matrix<double, rows, cols>> qr(a);
  const Eigen::Matrix<double, rows, cols> r = qr.matrixQR().template triangularView<Eigen::Upper>();
  const Eigen::Matrix<double, nx, nx> r22 = r.template block<nx, nx>(nx + nu, nx + nu);
  const Eigen::Matrix<double, nx, 1> d2 = r.template block<nx, 1>(nx + nu, cols - 1);
  next->sqrt_information = r22;
  next->center = r22.template triangularView<Eigen::Upper>().solve(d2);
  return next->center.allFinite();
}

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_INTERNAL_ARRIVAL_COST_UPDATE_H_
