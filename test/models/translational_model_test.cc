#include "proxima/models/translational_model.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "finite_difference.h"
#include "proxima/models/autodiff.h"
#include "proxima/models/constants.h"

namespace proxima {
namespace {

using Vector9 = Eigen::Matrix<double, 9, 1>;

TEST(TranslationalModel, HoverIsAnEquilibrium) {
  const TranslationalModel model;
  const auto p = MakeModelParameters(1.4);
  Vector9 x = Vector9::Zero();
  x[state::kPz] = 1.0;
  const double u[4] = {1.4 * kGravity, 0.0, 0.0, 0.3};
  double xdot[9];
  ASSERT_TRUE(model(x.data(), u, p.data(), xdot));
  for (double v : xdot) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(TranslationalModel, ExternalForceEntersAsForceOverMass) {
  const TranslationalModel model;
  const auto p = MakeModelParameters(2.0);
  Vector9 x = Vector9::Zero();
  x[state::kFx] = 1.0;
  x[state::kFz] = 2.0 * kGravity;  // holds the vehicle up with no thrust
  const double u[4] = {0.0, 0.0, 0.0, 0.0};
  double xdot[9];
  ASSERT_TRUE(model(x.data(), u, p.data(), xdot));
  EXPECT_DOUBLE_EQ(xdot[state::kVx], 0.5);
  EXPECT_NEAR(xdot[state::kVz], 0.0, 1e-12);
}

TEST(TranslationalModel, PositivePitchTiltsThrustForwardPositiveRollRight) {
  const TranslationalModel model;
  const auto p = MakeModelParameters(1.0);
  const Vector9 x = Vector9::Zero();
  double xdot[9];
  const double pitch[4] = {10.0, 0.0, 0.2, 0.0};
  ASSERT_TRUE(model(x.data(), pitch, p.data(), xdot));
  EXPECT_NEAR(xdot[state::kVx], 10.0 * std::sin(0.2), 1e-12);
  const double roll[4] = {10.0, 0.2, 0.0, 0.0};
  ASSERT_TRUE(model(x.data(), roll, p.data(), xdot));
  EXPECT_NEAR(xdot[state::kVy], -10.0 * std::sin(0.2), 1e-12);  // FLU: -y is right
}

// The rotor drag is diagonal in the body frame: -k_h on body x and y, -k_v
// on body z, whatever the attitude; equal coefficients are -k v.
TEST(TranslationalModel, RotorDragIsDiagonalInTheBodyFrame) {
  const double roll = 0.4, pitch = -0.3, yaw = 1.1, kh = 0.3, kv = 0.1, mass = 1.2;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d v(1.5, -0.7, 0.4);
  const Eigen::Vector3d expected =
      -r * Eigen::Vector3d(kh, kh, kv).asDiagonal() * r.transpose() * v;
  Vector9 x = Vector9::Zero();
  x.segment<3>(state::kVelocity) = v;
  const double u[4] = {0.0, roll, pitch, yaw};
  for (const RotorDrag& drag : {RotorDrag{kh, kv}, RotorDrag::Isotropic(kh)}) {
    const auto p = MakeModelParameters(mass, drag);
    double xdot[9];
    ASSERT_TRUE(TranslationalModel()(x.data(), u, p.data(), xdot));
    Eigen::Vector3d force(xdot[state::kVx], xdot[state::kVy], xdot[state::kVz] + kGravity);
    force *= mass;
    const Eigen::Vector3d want = drag.vertical == kv ? expected : Eigen::Vector3d(-kh * v);
    EXPECT_LE((force - want).cwiseAbs().maxCoeff(), 1e-12) << force.transpose();
  }
}

// Zero coefficients skip the drag, but only where their derivatives are
// zero too: a calibration that differentiates by them at zero still gets
// the drag's sensitivity, -v_b along each body axis.
TEST(RotorDragForce, ZeroCoefficientsKeepTheirDerivatives) {
  using Jet = ceres::Jet<double, 2>;
  const Jet body_z[3] = {Jet(0.0), Jet(0.0), Jet(1.0)};
  const Jet v[3] = {Jet(1.5), Jet(-0.7), Jet(0.4)};
  Jet force[3];
  RotorDragForce(body_z, v, Jet(0.0), Jet(0.0), force);
  for (const Jet& f : force) EXPECT_TRUE(f.a == 0.0 && f.v.isZero());
  RotorDragForce(body_z, v, Jet(0.0, 0), Jet(0.0, 1), force);  // d/dk_h, d/dk_v
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(force[i].a, 0.0);
    EXPECT_EQ(force[i].v[0], i < 2 ? -v[i].a : 0.0) << i;
    EXPECT_EQ(force[i].v[1], i == 2 ? -v[i].a : 0.0) << i;
  }
}

TEST(TranslationalModel, RejectsNonPositiveMass) {
  const TranslationalModel model;
  const auto p = MakeModelParameters(0.0);
  const Vector9 x = Vector9::Zero();
  const double u[4] = {1.0, 0.0, 0.0, 0.0};
  double xdot[9];
  EXPECT_FALSE(model(x.data(), u, p.data(), xdot));
}

// Every force model: Jacobians against finite differences, and the same
// translational part.
template <class Model>
class ForceModels : public ::testing::Test {};
using ForceModelTypes = ::testing::Types<TranslationalModel, ForceRateModel, GaussMarkovForceModel>;
TYPED_TEST_SUITE(ForceModels, ForceModelTypes);

TYPED_TEST(ForceModels, StateJacobianMatchesFiniteDifferences) {
  constexpr int nx = TypeParam::kNumStates;
  const TypeParam model{};
  const auto p = MakeModelParameters(1.3, {0.2, 0.35});
  const double u[4] = {14.0, 0.1, -0.2, 0.7};
  Eigen::Matrix<double, nx, 1> x;
  for (int i = 0; i < nx; ++i) x[i] = 0.3 * std::sin(1.7 * i + 0.4);
  double xdot[nx];
  Eigen::Matrix<double, nx, nx> jacobian;
  ASSERT_TRUE(EvaluateWithStateJacobian(model, x.data(), u, p.data(), xdot, &jacobian));
  const double h = 1e-5;
  const Eigen::MatrixXd numeric = testing::CentralDifference(
      [&](const Eigen::VectorXd& xv) {
        Eigen::VectorXd out(nx);
        model(xv.data(), u, p.data(), out.data());
        return out;
      },
      x, h);
  EXPECT_LE((numeric - jacobian).cwiseAbs().maxCoeff(),
            testing::CentralDifferenceTolerance(h, 10.0));
  // [p, v] evolve as in the paper's model.
  double paper[9];
  ASSERT_TRUE(TranslationalModel()(x.data(), u, p.data(), paper));
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(xdot[i], paper[i]);
}

TEST(ForceRateModel, TheForceIntegratesItsRate) {
  const ForceRateModel model;
  const auto p = MakeModelParameters(1.0);
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
  x.tail<3>() << 0.5, -1.0, 2.0;
  const double u[4] = {kGravity, 0.0, 0.0, 0.0};
  double xdot[12];
  ASSERT_TRUE(model(x.data(), u, p.data(), xdot));
  EXPECT_DOUBLE_EQ(xdot[state::kFx], 0.5);
  EXPECT_DOUBLE_EQ(xdot[state::kFz], 2.0);
  EXPECT_DOUBLE_EQ(xdot[ForceRateModel::kForceRate], 0.0);
}

TEST(GaussMarkovForceModel, TheForceDecaysWithItsTimeConstant) {
  const GaussMarkovForceModel model{0.5};
  const auto p = MakeModelParameters(1.0);
  Vector9 x = Vector9::Zero();
  x[state::kFy] = 2.0;
  const double u[4] = {kGravity, 0.0, 0.0, 0.0};
  double xdot[9];
  ASSERT_TRUE(model(x.data(), u, p.data(), xdot));
  EXPECT_DOUBLE_EQ(xdot[state::kFy], -4.0);
  EXPECT_FALSE(GaussMarkovForceModel{0.0}(x.data(), u, p.data(), xdot));
}

}  // namespace
}  // namespace proxima
