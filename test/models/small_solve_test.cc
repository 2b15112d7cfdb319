#include "proxima/models/small_solve.h"

#include <limits>

#include <gtest/gtest.h>
#include <Eigen/Dense>

namespace proxima {
namespace {

// Against Eigen's LU on matrices that need pivoting (a zero leading entry,
// rows far apart in scale), several right-hand sides at once.
TEST(SolveSmallInPlace, EqualsEigensLuWhereRowsMustBeSwapped) {
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Random();
    a(0, 0) = 0.0;
    a.row(3) *= 1e4;
    const Eigen::Matrix<double, 6, 11> b = Eigen::Matrix<double, 6, 11>::Random();
    Eigen::Matrix<double, 6, 11> x = b;
    ASSERT_TRUE(SolveSmallInPlace(a, &x));
    const Eigen::Matrix<double, 6, 11> reference = a.partialPivLu().solve(b);
    EXPECT_LE((x - reference).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + reference.norm()));
    EXPECT_LE((a * x - b).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(SolveSmallInPlace, RefusesASingularOrNonFiniteMatrixAndLeavesTheRightSide) {
  Eigen::Matrix3d a;
  a << 1, 2, 3, 2, 4, 6, 0, 1, 1;  // the second row twice the first
  const Eigen::Vector3d b(1, 2, 3);
  Eigen::Vector3d x = b;
  EXPECT_FALSE(SolveSmallInPlace(a, &x));
  EXPECT_EQ(x, b);
  a.setIdentity();
  a(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(SolveSmallInPlace(a, &x));
}

}  // namespace
}  // namespace proxima
