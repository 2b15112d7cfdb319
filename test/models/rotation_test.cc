#include "proxima/models/rotation.h"

#include <gtest/gtest.h>

namespace proxima {
namespace {

TEST(Rotation, EulerZyxRoundTrip) {
  for (double roll : {-1.2, 0.0, 0.4})
    for (double pitch : {-1.0, 0.0, 0.3})
      for (double yaw : {-3.0, 0.0, 2.5}) {
        const Eigen::Vector3d e = EulerZyxFromQuaternion(QuaternionFromEulerZyx(roll, pitch, yaw));
        EXPECT_NEAR(e[0], roll, 1e-12);
        EXPECT_NEAR(e[1], pitch, 1e-12);
        EXPECT_NEAR(e[2], yaw, 1e-12);
      }
}

TEST(Rotation, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 1e-15);
}

}  // namespace
}  // namespace proxima
