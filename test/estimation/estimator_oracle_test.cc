// Oracle: for a linear model with no active bounds, the MHE with the exact
// (EKF) arrival cost, solved to convergence, equals the Kalman filter.
#include <cmath>
#include <random>
#include <vector>

#include <ceres/crs_matrix.h>
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include "linear_test_estimators.h"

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

class MheOracle : public ::testing::TestWithParam<WindowSolver> {};

TEST_P(MheOracle, EqualsTheKalmanFilterOnALinearModel) {
  for (int window : {2, 5, 12}) {
    EstimatorOptions o = LinearOptions(window);
    o.solver = GetParam();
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

INSTANTIATE_TEST_SUITE_P(Solvers, MheOracle,
                         ::testing::Values(WindowSolver::kGaussNewton, WindowSolver::kCeres));

// First-order optimality of the window's problem at its current values,
// from Ceres' own evaluation of the cost gradient: per parameter, the cosine
// between the residual and the Jacobian column (zero at a free minimiser)
// must vanish, or push against the bound the parameter sits on.
double WorstKktViolation(ceres::Problem& problem) {
  ceres::Problem::EvaluateOptions options;
  problem.GetParameterBlocks(&options.parameter_blocks);
  double cost = 0.0;
  std::vector<double> residuals, gradient;
  ceres::CRSMatrix jacobian;
  EXPECT_TRUE(problem.Evaluate(options, &cost, &residuals, &gradient, &jacobian));
  std::vector<double> column_norm(gradient.size(), 0.0);
  for (size_t i = 0; i < jacobian.values.size(); ++i) {
    column_norm[jacobian.cols[i]] += jacobian.values[i] * jacobian.values[i];
  }
  double worst = 0.0;
  int index = 0;
  for (double* block : options.parameter_blocks) {
    for (int i = 0; i < problem.ParameterBlockSize(block); ++i, ++index) {
      const double scale = std::sqrt(column_norm[index] * 2.0 * cost);
      double g = gradient[index] / scale;
      if (block[i] >= problem.GetParameterUpperBound(block, i) - 1e-12) g = std::max(g, 0.0);
      if (block[i] <= problem.GetParameterLowerBound(block, i) + 1e-12) g = std::min(g, 0.0);
      worst = std::max(worst, std::abs(g));
    }
  }
  return worst;
}

// With a bound that the estimate runs into, with and without a robust loss,
// the Gauss-Newton solver (iterated) meets the bound-constrained problem's
// optimality conditions, and its cost is never above what ceres::Solve
// reaches (whose projected Levenberg-Marquardt stops short on the bound).
TEST(MheSolvers, GaussNewtonMeetsTheOptimalityConditionsOnAnActiveBound) {
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber}) {
    EstimatorOptions o = LinearOptions(8);
    o.compute_covariance = false;
    o.max_iterations = 100;
    o.state_upper[2] = 0.3;  // the force steps to 0.8
    o.loss = loss;
    o.loss_scale = 1.0;
    const Eigen::VectorXd mass = Eigen::VectorXd::Constant(1, 1.2);
    EstimatorOptions with_ceres = o;
    with_ceres.solver = WindowSolver::kCeres;
    Mhe gauss_newton(o, mass), ceres(with_ceres, mass);
    int on_bound = 0, samples = 0;
    double worst_ceres = 0.0;
    for (const auto& [t, y] : Samples(60, 11)) {
      ++samples;
      const EstimatorSummary a = gauss_newton.Update(t, y);
      const EstimatorSummary b = ceres.Update(t, y);
      ASSERT_TRUE(a.status == EstimatorStatus::kConverged || a.status == EstimatorStatus::kReset)
          << a.message;
      EXPECT_LE(a.state[2], 0.3);
      on_bound += a.on_bound;
      // The termination test (predicted decrease <= 1e-12 of the cost)
      // leaves cosines of about 1e-7; a point that is not optimal has 1e-3
      // or more, as Ceres' shows.
      EXPECT_LE(WorstKktViolation(gauss_newton.problem()), 1e-6) << "t " << t;
      worst_ceres = std::max(worst_ceres, WorstKktViolation(ceres.problem()));
      // Both solve the same problem until the first node leaves the window
      // (then each arrival cost carries its own estimate).
      if (samples <= o.window) {
        EXPECT_LE(a.final_cost, b.final_cost * (1.0 + 1e-9)) << "t " << t;
      }
    }
    EXPECT_GT(on_bound, 20) << static_cast<int>(loss);
    EXPECT_GT(worst_ceres, 1e-3);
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
