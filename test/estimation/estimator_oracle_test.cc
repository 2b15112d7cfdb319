// Oracle: for a linear model with no active bounds, the MHE with the exact
// (EKF) arrival cost, solved to convergence, equals the Kalman filter.
#include <random>

#include <gtest/gtest.h>

#include "linear_test_model.h"
#include "proxima/estimation/ekf_observer.h"
#include "proxima/estimation/moving_horizon_estimator.h"

namespace proxima {
namespace {

using testing::LinearForceModel;
using Mhe = BasicMovingHorizonEstimator<LinearForceModel>;
using Ekf = BasicEkfObserver<LinearForceModel>;

EstimatorOptions LinearOptions(int window) {
  EstimatorOptions o;
  o.window = window;
  o.measurement_weight = Eigen::Vector3d(1.0 / 1e-4, 1.0 / 4e-4, 1.0 / 0.01);
  o.process_weight = Eigen::Vector3d(1e8, 1.0 / 1e-6, 1.0 / 0.01);
  o.arrival_weight = Eigen::Vector3d(100.0, 10.0, 0.5);
  o.state_lower = Eigen::Vector3d::Constant(-1e9);
  o.state_upper = Eigen::Vector3d::Constant(1e9);
  o.max_iterations = 20;
  o.compute_covariance = true;
  return o;
}

// Noisy samples of a vehicle pushed by a force that steps, on an irregular
// time grid.
std::vector<std::pair<double, Eigen::Vector3d>> Samples(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> jitter(0.006, 0.014);
  std::vector<std::pair<double, Eigen::Vector3d>> samples;
  double t = 0.0, p = 0.0, v = 0.0;
  for (int k = 0; k < n; ++k) {
    const double thrust = 0.5 * std::sin(3.0 * t);
    const double force = t > 0.2 ? 0.8 : 0.0;
    samples.push_back({t, Eigen::Vector3d(p + 0.01 * noise(rng), v + 0.02 * noise(rng),
                                          thrust + 0.1 * noise(rng))});
    const double dt = jitter(rng);
    p += v * dt + 0.5 * (thrust + force) / 1.2 * dt * dt;
    v += (thrust + force) / 1.2 * dt;
    t += dt;
  }
  return samples;
}

TEST(MheOracle, EqualsTheKalmanFilterOnALinearModel) {
  for (int window : {2, 5, 12}) {
    const EstimatorOptions o = LinearOptions(window);
    const Eigen::VectorXd mass = Eigen::VectorXd::Constant(1, 1.2);
    Mhe mhe(o, mass);
    Ekf ekf(o, mass);
    for (const auto& [t, y] : Samples(80, 7)) {
      const EstimatorSummary a = mhe.Update(t, y);
      const EstimatorSummary b = ekf.Update(t, y);
      ASSERT_NE(a.status, EstimatorStatus::kSolverFailure) << a.message;
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(a.state[i], b.state[i], 1e-7 * (1.0 + std::abs(b.state[i])))
            << "window " << window << " t " << t << " state " << i;
      }
      EXPECT_LE((a.covariance - b.covariance).cwiseAbs().maxCoeff(),
                1e-7 * b.covariance.cwiseAbs().maxCoeff())
          << "window " << window << " t " << t;
    }
  }
}

TEST(MheOracle, FrozenArrivalCostIsNotTheKalmanFilter) {
  EstimatorOptions o = LinearOptions(4);
  o.arrival_update = ArrivalCostUpdate::kFrozen;
  const Eigen::VectorXd mass = Eigen::VectorXd::Constant(1, 1.2);
  Mhe mhe(o, mass);
  Ekf ekf(o, mass);
  double largest = 0.0;
  for (const auto& [t, y] : Samples(60, 3)) {
    largest = std::max(largest, std::abs(mhe.Update(t, y).state[2] - ekf.Update(t, y).state[2]));
  }
  EXPECT_GT(largest, 1e-3);
}

}  // namespace
}  // namespace proxima
