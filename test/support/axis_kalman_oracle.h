// A reference force estimator for tests: per axis, a Kalman filter on
// [v, F] that takes the logged thrust and attitude as exact, with only two
// noise levels (the force's random walk and the velocity's white noise)
// fitted by maximum likelihood over a log-spaced grid, refined twice. The
// simplest estimator a careful user would write for a set-point-thrust log.
#ifndef PROXIMA_TEST_SUPPORT_AXIS_KALMAN_ORACLE_H_
#define PROXIMA_TEST_SUPPORT_AXIS_KALMAN_ORACLE_H_

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "proxima/datasets/flight_log.h"
#include "proxima/models/constants.h"

namespace proxima::testing {

struct AxisKalmanOracle {
  double force_walk[3] = {0, 0, 0};      // fitted, per sqrt(s) [N]
  double velocity_noise[3] = {0, 0, 0};  // fitted [m/s]
  std::vector<double> force[3];          // causal estimate per row [N]
};

// World-frame thrust direction of ZYX Euler angles.
inline Eigen::Vector3d ThrustDirection(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch),
               cy = std::cos(yaw), sy = std::sin(yaw);
  return {cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr};
}

// One axis's filter: the log-likelihood of its velocity innovations, and
// its force estimate when `force` is given.
inline double AxisKalmanPass(const std::vector<double>& t, const std::vector<double>& v,
                             const std::vector<double>& thrust_acceleration, double mass, double q,
                             double r, std::vector<double>* force) {
  Eigen::Vector2d s(v[0], 0.0);
  Eigen::Matrix2d p = Eigen::Vector2d(r * r, 100.0).asDiagonal();
  double log_likelihood = 0.0;
  if (force) force->assign(t.size(), 0.0);
  for (size_t k = 1; k < t.size(); ++k) {
    const double h = t[k] - t[k - 1];
    Eigen::Matrix2d a;
    a << 1.0, h / mass, 0.0, 1.0;
    s = a * s + Eigen::Vector2d(h * thrust_acceleration[k - 1], 0.0);
    p = a * p * a.transpose();
    p(1, 1) += q * q * h;
    const double innovation = v[k] - s[0];
    const double variance = p(0, 0) + r * r;
    log_likelihood -= 0.5 * (std::log(2 * M_PI * variance) + innovation * innovation / variance);
    const Eigen::Vector2d gain = p.col(0) / variance;
    s += gain * innovation;
    p -= gain * p.row(0);
    if (force) (*force)[k] = s[1];
  }
  return log_likelihood;
}

// Fits and runs the oracle on a log with t, vx..vz, thrust, roll, pitch, yaw.
inline AxisKalmanOracle FitAxisKalmanOracle(const FlightLog& log, double mass) {
  AxisKalmanOracle oracle;
  const auto& t = log.Column("t");
  const char* velocity[3] = {"vx", "vy", "vz"};
  for (int axis = 0; axis < 3; ++axis) {
    // The acceleration the logged thrust and gravity give.
    std::vector<double> thrust_acceleration(t.size());
    for (size_t k = 0; k < t.size(); ++k) {
      const Eigen::Vector3d direction =
          ThrustDirection(log.Column("roll")[k], log.Column("pitch")[k], log.Column("yaw")[k]);
      thrust_acceleration[k] =
          log.Column("thrust")[k] * direction[axis] / mass - (axis == 2 ? kGravity : 0.0);
    }
    const std::vector<double>& v = log.Column(velocity[axis]);
    double best = -std::numeric_limits<double>::infinity();
    double log_q = std::log(0.1 * mass), log_r = std::log(1e-2), span = 4.0;
    for (int round = 0; round < 3; ++round, span /= 6.0) {
      const double centre_q = log_q, centre_r = log_r;
      for (int i = -10; i <= 10; ++i) {
        for (int j = -10; j <= 10; ++j) {
          const double lq = centre_q + span * i / 10.0, lr = centre_r + span * j / 10.0;
          const double ll =
              AxisKalmanPass(t, v, thrust_acceleration, mass, std::exp(lq), std::exp(lr), nullptr);
          if (ll > best) {
            best = ll;
            log_q = lq;
            log_r = lr;
          }
        }
      }
    }
    oracle.force_walk[axis] = std::exp(log_q);
    oracle.velocity_noise[axis] = std::exp(log_r);
    AxisKalmanPass(t, v, thrust_acceleration, mass, oracle.force_walk[axis],
                   oracle.velocity_noise[axis], &oracle.force[axis]);
  }
  return oracle;
}

}  // namespace proxima::testing

#endif  // PROXIMA_TEST_SUPPORT_AXIS_KALMAN_ORACLE_H_
