#include "proxima/control/position_pid.h"

#include <gtest/gtest.h>

#include "proxima/models/constants.h"
#include "proxima/models/rotation.h"

namespace proxima {
namespace {

TEST(PositionPid, HoversLevelAtTheSetPoint) {
  PositionPid pid({}, 1.4);
  PositionReference r;
  r.position = {1.0, 2.0, 3.0};
  r.yaw = 0.4;
  const Eigen::Vector4d u = pid.Update(r.position, Eigen::Vector3d::Zero(), r, 0.01);
  EXPECT_NEAR(u[0], 1.4 * kGravity, 1e-9);
  EXPECT_NEAR(u[1], 0.0, 1e-12);
  EXPECT_NEAR(u[2], 0.0, 1e-12);
  EXPECT_NEAR(u[3], 0.4, 1e-12);
}

TEST(PositionPid, TiltsTowardsTheTarget) {
  PositionPid pid({}, 1.4);
  PositionReference r;
  r.position = {1.0, 0.0, 0.0};
  const Eigen::Vector4d forward =
      pid.Update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), r, 0.01);
  EXPECT_GT(forward[2], 0.0);  // positive pitch tilts thrust to +x
  r.position = {0.0, 1.0, 0.0};
  pid.Reset();
  const Eigen::Vector4d left =
      pid.Update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), r, 0.01);
  EXPECT_LT(left[1], 0.0);  // negative roll tilts thrust to +y (left)
}

TEST(PositionPid, RespectsTiltAndThrustLimits) {
  PositionPidOptions o;
  o.max_tilt = 0.3;
  PositionPid pid(o, 1.4);
  PositionReference r;
  r.position = {100.0, 0.0, 100.0};
  const Eigen::Vector4d u = pid.Update(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -5), r, 0.01);
  EXPECT_LE(u[0], o.max_thrust);
  EXPECT_LE(std::acos(std::cos(u[1]) * std::cos(u[2])), 0.3 + 1e-9);
}

TEST(PositionPid, IntegralRemovesASteadyForce) {
  // Point mass under a constant downward disturbance of 2 N.
  const double m = 1.4;
  PositionPid pid({}, m);
  PositionReference r;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector4d u = pid.Update(p, v, r, 0.01);
    const Eigen::Vector3d body_z =
        QuaternionFromEulerZyx(u[1], u[2], u[3]) * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d a =
        (u[0] * body_z + Eigen::Vector3d(0, 0, -2.0)) / m - Eigen::Vector3d(0, 0, kGravity);
    v += 0.01 * a;
    p += 0.01 * v;
  }
  EXPECT_NEAR(p.norm(), 0.0, 1e-3);
}

TEST(TiltForThrustDirection, RecoversTheDirection) {
  const Eigen::Vector3d direction(0.2, -0.3, 1.0);
  const Eigen::Vector2d tilt = TiltForThrustDirection(direction, 0.7);
  const Eigen::Vector3d body_z =
      QuaternionFromEulerZyx(tilt[0], tilt[1], 0.7) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((body_z - direction.normalized()).norm(), 0.0, 1e-12);
}

TEST(PositionPid, RejectsInvalidOptions) {
  PositionPidOptions o;
  o.min_thrust = 50.0;
  EXPECT_THROW(PositionPid(o, 1.4), std::invalid_argument);
  EXPECT_THROW(PositionPid({}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace proxima
