#include "proxima/models/small_solve.h"

#include <cmath>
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

// The Cholesky factor's two triangular solves (L^-1, then L^-T) and the
// inverse against Eigen's LLT on symmetric positive definite matrices
// spread over eight orders of magnitude; only the lower triangle is read.
TEST(SmallCholesky, SolvesAsEigensCholeskyAndSoDoesTheInverse) {
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix<double, 13, 13> g = Eigen::Matrix<double, 13, 13>::Random();
    Eigen::Matrix<double, 13, 1> scale;
    for (int i = 0; i < 13; ++i) scale[i] = std::pow(10.0, (i % 9) - 4);
    const Eigen::Matrix<double, 13, 13> a =
        scale.asDiagonal() * (g * g.transpose() + Eigen::Matrix<double, 13, 13>::Identity()) *
        scale.asDiagonal();
    Eigen::Matrix<double, 13, 13> lower_only = a;
    lower_only.triangularView<Eigen::StrictlyUpper>().setConstant(1e300);
    const Eigen::Matrix<double, 13, 10> b = Eigen::Matrix<double, 13, 10>::Random();
    SmallCholesky<13> factor;
    ASSERT_TRUE(factor.Compute(lower_only));
    const Eigen::LLT<Eigen::Matrix<double, 13, 13>> llt(a);
    const Eigen::Matrix<double, 13, 10> half = llt.matrixL().solve(b);
    const Eigen::Matrix<double, 13, 10> reference = llt.solve(b);
    // An even number of right-hand sides (in pairs), an odd one (a last
    // single column) and a vector.
    SmallCholesky<13>::RowMajorColumns<10> x = b;
    factor.SolveLowerInPlace(&x);
    EXPECT_LE((x - half).cwiseAbs().maxCoeff(), 1e-9 * half.cwiseAbs().maxCoeff());
    factor.SolveUpperInPlace(&x);
    EXPECT_LE((x - reference).cwiseAbs().maxCoeff(), 1e-9 * reference.cwiseAbs().maxCoeff());
    SmallCholesky<13>::RowMajorColumns<3> odd = b.leftCols<3>();
    factor.SolveLowerInPlace(&odd);
    factor.SolveUpperInPlace(&odd);
    EXPECT_LE((odd - reference.leftCols<3>()).cwiseAbs().maxCoeff(),
              1e-9 * reference.cwiseAbs().maxCoeff());
    Eigen::Matrix<double, 13, 1> vector = b.col(9);
    factor.SolveLowerInPlace<1>(&vector);
    factor.SolveUpperInPlace<1>(&vector);
    EXPECT_LE((vector - reference.col(9)).cwiseAbs().maxCoeff(),
              1e-9 * reference.cwiseAbs().maxCoeff());
    Eigen::Matrix<double, 13, 13> inverse;
    ASSERT_TRUE(InvertSpdSmall(a, &inverse));
    EXPECT_LE((inverse * b - reference).cwiseAbs().maxCoeff(),
              1e-9 * reference.cwiseAbs().maxCoeff());
  }
}

TEST(SmallCholesky, RefusesAnIndefiniteOrNonFiniteMatrix) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  a(2, 2) = -1e-12;
  SmallCholesky<3> factor;
  Eigen::Matrix3d inverse;
  EXPECT_FALSE(factor.Compute(a));
  EXPECT_FALSE(InvertSpdSmall(a, &inverse));
  a(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(factor.Compute(a));
  EXPECT_FALSE(InvertSpdSmall(a, &inverse));
}

// The 4 x 4 inverse (by 2 x 2 blocks) against Eigen's on symmetric
// positive definite matrices over eight orders of magnitude, the upper
// triangle unread; indefinite in the leading block, in the Schur
// complement only, or not finite: refused.
TEST(InvertSpdSmall, FourByFourByBlocksAsEigensInverse) {
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix4d g = Eigen::Matrix4d::Random();
    Eigen::Vector4d scale;
    for (int i = 0; i < 4; ++i) scale[i] = std::pow(10.0, ((trial + 3 * i) % 9) - 4);
    const Eigen::Matrix4d a = scale.asDiagonal() *
                              (g * g.transpose() + 0.1 * Eigen::Matrix4d::Identity()) *
                              scale.asDiagonal();
    Eigen::Matrix4d lower_only = a;
    lower_only.triangularView<Eigen::StrictlyUpper>().setConstant(1e300);
    Eigen::Matrix4d inverse;
    ASSERT_TRUE(InvertSpdSmall(lower_only, &inverse));
    const Eigen::Matrix4d reference = a.inverse();
    EXPECT_LE((inverse - reference).norm(), 1e-9 * reference.norm()) << "trial " << trial;
    EXPECT_EQ(inverse, inverse.transpose());
  }
  Eigen::Matrix4d inverse;
  Eigen::Matrix4d leading = Eigen::Matrix4d::Identity();
  leading(1, 0) = leading(0, 1) = 1.0 + 1e-12;  // det of the leading block < 0
  EXPECT_FALSE(InvertSpdSmall(leading, &inverse));
  Eigen::Matrix4d schur = Eigen::Matrix4d::Identity();
  schur(3, 0) = schur(0, 3) = 1.0 + 1e-12;  // S's last entry < 0
  EXPECT_FALSE(InvertSpdSmall(schur, &inverse));
  schur(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(InvertSpdSmall(schur, &inverse));
}

}  // namespace
}  // namespace proxima
