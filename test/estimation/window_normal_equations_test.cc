// The window's block-tridiagonal normal equations against a dense solve of
// the same least-squares problem.
#include <random>

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "proxima/estimation/internal/window_normal_equations.h"

namespace proxima {
namespace {

constexpr int kNx = 3, kNu = 2, kNz = kNx + kNu, kNodes = 6, kVars = kNodes * kNz;
using Equations = WindowNormalEquations<kNx, kNu>;

// Random residuals of a window: per node a measurement of z_k (4 rows), and
// per interval a 3-row residual on (z_k, x_{k+1}), diagonal in x_{k+1} as a
// whitened process residual is, a third of their entries zero (the models'
// rows are sparse, and the equations skip zeros); the same rows stacked
// into a dense Jacobian.
struct RandomWindow {
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(0, kVars);
  Eigen::VectorXd residual = Eigen::VectorXd::Zero(0);

  void Append(const Eigen::MatrixXd& rows, const Eigen::VectorXd& r) {
    jacobian.conservativeResize(jacobian.rows() + rows.rows(), kVars);
    jacobian.bottomRows(rows.rows()) = rows;
    residual.conservativeResize(residual.size() + r.size());
    residual.tail(r.size()) = r;
  }

  // `lower_triangular`: x_{k+1}'s component j depends on z_k's components
  // j on alone, as in the models' layout (the elimination then skips the
  // scaled coupling's zero columns).
  explicit RandomWindow(Equations* equations, unsigned seed, bool lower_triangular = false) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal;
    int entry = 0;
    auto random = [&](auto m) {
      return m.unaryExpr([&](double) { return entry++ % 3 == 2 ? 0.0 : normal(rng); }).eval();
    };
    equations->Reset(kNodes);
    for (int k = 0; k < kNodes; ++k) {
      const Eigen::Matrix<double, 4, kNz> jz = random(Eigen::Matrix<double, 4, kNz>());
      const Eigen::Matrix<double, 4, 1> r = random(Eigen::Matrix<double, 4, 1>());
      equations->AddNode(k, jz, r);
      Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(4, kVars);
      rows.middleCols(k * kNz, kNz) = jz;
      Append(rows, r);
      if (k + 1 == kNodes) break;
      Eigen::Matrix<double, 3, kNz> jk = random(Eigen::Matrix<double, 3, kNz>());
      if (lower_triangular) {
        for (int j = 0; j < kNx; ++j) jk.row(j).head(j).setZero();
      }
      const Eigen::Matrix<double, 3, 1> jn = random(Eigen::Matrix<double, 3, 1>());
      const Eigen::Matrix<double, 3, 1> ri = random(Eigen::Matrix<double, 3, 1>());
      equations->AddInterval(k, jk, jn, ri);
      rows = Eigen::MatrixXd::Zero(3, kVars);
      rows.middleCols(k * kNz, kNz) = jk;
      rows.middleCols((k + 1) * kNz, kNx) = jn.asDiagonal();
      Append(rows, ri);
    }
  }
};

TEST(WindowNormalEquations, StepAndNewestCovarianceEqualTheDenseSolve) {
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    Equations equations(kNodes);
    const RandomWindow window(&equations, seed, seed > 3);
    const Eigen::MatrixXd hessian = window.jacobian.transpose() * window.jacobian;
    const Eigen::VectorXd gradient = window.jacobian.transpose() * window.residual;
    const Eigen::VectorXd step = hessian.ldlt().solve(-gradient);
    const Eigen::MatrixXd covariance = hessian.inverse();
    ASSERT_TRUE(equations.Solve());
    for (int k = 0; k < kNodes; ++k) {
      EXPECT_LE((equations.step(k) - step.segment(k * kNz, kNz)).norm(), 1e-10 * step.norm())
          << "seed " << seed << " node " << k;
    }
    EXPECT_NEAR(equations.PredictedDecrease(), -0.5 * gradient.dot(step),
                1e-10 * gradient.norm() * step.norm());
    const Eigen::MatrixXd newest = covariance.bottomRightCorner(kNz, kNz);
    EXPECT_LE((equations.NewestCovariance() - newest).norm(), 1e-10 * newest.norm());
  }
}

TEST(WindowNormalEquations, FixedVariablesKeepTheirValueAndTheRestIsOptimal) {
  Equations equations(kNodes);
  const RandomWindow window(&equations, 5);
  // Hold x_2 of node 1 and u_0 of node 4: the dense problem without them.
  const int fixed[] = {1 * kNz + 2, 4 * kNz + kNx};
  equations.Fix(1, 2);
  equations.Fix(4, kNx);
  Eigen::MatrixXd free_jacobian = window.jacobian;
  for (int column : fixed) free_jacobian.col(column).setZero();
  Eigen::MatrixXd hessian = free_jacobian.transpose() * free_jacobian;
  for (int column : fixed) hessian(column, column) = 1.0;
  const Eigen::VectorXd step = hessian.ldlt().solve(-(free_jacobian.transpose() * window.residual));
  ASSERT_TRUE(equations.Solve());
  EXPECT_EQ(equations.step(1)[2], 0.0);
  EXPECT_EQ(equations.step(4)[kNx], 0.0);
  for (int k = 0; k < kNodes; ++k) {
    EXPECT_LE((equations.step(k) - step.segment(k * kNz, kNz)).norm(), 1e-10 * step.norm());
  }
}

TEST(WindowNormalEquations, RankDeficientEquationsAreReported) {
  Equations equations(2);
  equations.Reset(2);
  // Only node 0 is observed: node 1 has no information.
  const Eigen::Matrix<double, kNz, kNz> identity = Eigen::Matrix<double, kNz, kNz>::Identity();
  equations.AddNode(0, identity, Eigen::Matrix<double, kNz, 1>::Ones().eval());
  EXPECT_FALSE(equations.Solve());
}

}  // namespace
}  // namespace proxima
