#ifndef PROXIMA_ESTIMATION_AXIS_KALMAN_UPDATE_H_
#define PROXIMA_ESTIMATION_AXIS_KALMAN_UPDATE_H_

#include <cmath>

#include <Eigen/Core>

namespace proxima {

/// The per-axis Kalman filter of the noise-model fits (the estimator's
/// tuner and calibration's prediction-error objective): one axis' state
/// starts with its position and velocity, which a sample measures.

/// The update of one axis with [p, v] measured: the gain and the
/// sequential whitening of the two innovations (position, then velocity
/// given position), whose squares and log-determinant make the
/// log-likelihood's term.
template <int N>
struct PositionVelocityUpdate {
  Eigen::Matrix<double, N, 2> gain;  ///< K = P H^T S^-1
  /// n0 = w00 e0, n1 = w10 e0 + w11 e1 are independent with unit variance.
  double w00 = 0.0, w10 = 0.0, w11 = 0.0;
  double log_det = 0.0;  ///< ln det S of the innovation covariance
};

/// Updates the predicted covariance `p` with [p, v] measured at variances
/// r0, r1 (P -= K H P, kept symmetric) and fills `update`; false, and `p`
/// untouched, if the innovation covariance is not positive definite.
template <int N>
bool UpdateWithPositionAndVelocity(double r0, double r1, Eigen::Matrix<double, N, N>* p,
                                   PositionVelocityUpdate<N>* update) {
  const double s00 = (*p)(0, 0) + r0, s01 = (*p)(0, 1), s11 = (*p)(1, 1) + r1;
  const double det = s00 * s11 - s01 * s01;
  if (!(s00 > 0.0) || !(det > 0.0)) return false;
  const double conditional = det / s00;  // of v given p
  update->w00 = 1.0 / std::sqrt(s00);
  update->w11 = 1.0 / std::sqrt(conditional);
  update->w10 = -s01 / s00 * update->w11;
  update->log_det = std::log(det);
  const double i00 = s11 / det, i01 = -s01 / det, i11 = s00 / det;
  update->gain.col(0) = p->col(0) * i00 + p->col(1) * i01;
  update->gain.col(1) = p->col(0) * i01 + p->col(1) * i11;
  const Eigen::Matrix<double, 2, N> hp = p->template topRows<2>();
  *p -= update->gain * hp;
  *p = 0.5 * (*p + p->transpose()).eval();
  return true;
}

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_AXIS_KALMAN_UPDATE_H_
