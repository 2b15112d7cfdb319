#ifndef PROXIMA_ESTIMATION_AXIS_KALMAN_UPDATE_H_
#define PROXIMA_ESTIMATION_AXIS_KALMAN_UPDATE_H_

#include <cmath>

#include <Eigen/Core>

namespace proxima {

/// The per-axis Kalman filter of the noise-model fits (the estimator's
/// tuner and calibration's prediction-error objective): one axis' state
/// starts with its position and velocity, which a sample measures.

/// The sequential whitening of a [p, v] innovation: n0 = w00 e0 and n1 =
/// w10 e0 + w11 e1 (velocity given position) are independent with unit
/// variance.
struct InnovationWhitening {
  double w00 = 0.0, w10 = 0.0, w11 = 0.0;
};

/// The update of one axis with [p, v] measured: the gain and the
/// innovation covariance S, its inverse and determinant, whose quadratic
/// form and logarithm make the log-likelihood's term.
template <int N>
struct PositionVelocityUpdate {
  Eigen::Matrix<double, N, 2> gain;        ///< K = P H^T S^-1
  double s00 = 0.0, s01 = 0.0;             ///< of S = H P H^T + R (its whitening)
  double i00 = 0.0, i01 = 0.0, i11 = 0.0;  ///< S^-1
  double det = 0.0;                        ///< det S

  /// e^T S^-1 e of the innovation e = [e0, e1].
  double SquaredNorm(double e0, double e1) const {
    return i00 * e0 * e0 + 2.0 * i01 * e0 * e1 + i11 * e1 * e1;
  }
  /// The innovations' whitening (two square roots: only where the
  /// whitened innovations themselves are needed).
  InnovationWhitening Whitening() const {
    InnovationWhitening w;
    w.w00 = 1.0 / std::sqrt(s00);
    w.w11 = std::sqrt(s00 / det);  // 1 / sqrt of v's variance given p, det / s00
    w.w10 = -s01 / s00 * w.w11;
    return w;
  }
};

/// Updates the predicted covariance `p` with [p, v] measured at variances
/// r0, r1 (P -= K H P, kept symmetric) and fills `update`; false, and `p`
/// untouched, if the innovation covariance is not positive definite. One
/// division and no square root or logarithm: the tuner's likelihood calls
/// it per axis and sample.
template <int N>
bool UpdateWithPositionAndVelocity(double r0, double r1, Eigen::Matrix<double, N, N>* p,
                                   PositionVelocityUpdate<N>* update) {
  const double s00 = (*p)(0, 0) + r0, s01 = (*p)(0, 1), s11 = (*p)(1, 1) + r1;
  const double det = s00 * s11 - s01 * s01;
  if (!(s00 > 0.0) || !(det > 0.0)) return false;
  const double inverse_det = 1.0 / det;
  update->s00 = s00;
  update->s01 = s01;
  update->det = det;
  update->i00 = s11 * inverse_det;
  update->i01 = -s01 * inverse_det;
  update->i11 = s00 * inverse_det;
  update->gain.col(0) = p->col(0) * update->i00 + p->col(1) * update->i01;
  update->gain.col(1) = p->col(0) * update->i01 + p->col(1) * update->i11;
  const Eigen::Matrix<double, 2, N> hp = p->template topRows<2>();
  *p -= update->gain * hp;
  *p = 0.5 * (*p + p->transpose()).eval();
  return true;
}

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_AXIS_KALMAN_UPDATE_H_
