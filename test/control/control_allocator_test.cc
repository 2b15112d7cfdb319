#include "proxima/control/control_allocator.h"

#include <random>

#include <gtest/gtest.h>

namespace proxima {
namespace {

TEST(ControlAllocator, ReproducesAFeasibleWrench) {
  const VehicleParameters v;
  const ControlAllocator allocator(v);
  const Eigen::Vector3d torque(0.1, -0.2, 0.02);
  const Allocation a = allocator.Allocate(14.0, torque);
  EXPECT_FALSE(a.saturated);
  const Eigen::Vector4d wrench = allocator.Wrench(a.rotor_thrusts);
  EXPECT_NEAR(wrench[0], 14.0, 1e-12);
  EXPECT_NEAR((wrench.tail<3>() - torque).norm(), 0.0, 1e-12);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(v.thrust_coefficient * a.rotor_speeds[i] * a.rotor_speeds[i], a.rotor_thrusts[i],
                1e-12);
  }
}

TEST(ControlAllocator, GivesUpYawBeforeRollAndPitch) {
  const VehicleParameters v;
  const ControlAllocator allocator(v);
  const Eigen::Vector3d torque(0.3, 0.0, 5.0);  // far more yaw than possible
  const Allocation a = allocator.Allocate(14.0, torque);
  EXPECT_TRUE(a.saturated);
  const Eigen::Vector4d wrench = allocator.Wrench(a.rotor_thrusts);
  EXPECT_NEAR(wrench[0], 14.0, 1e-9);
  EXPECT_NEAR(wrench[1], 0.3, 1e-9);
  EXPECT_GT(wrench[3], 0.0);
  EXPECT_LT(wrench[3], 5.0);
}

TEST(ControlAllocator, KeepsAttitudeTorqueWhenCollectiveSaturates) {
  const VehicleParameters v;
  const ControlAllocator allocator(v);
  const Allocation a = allocator.Allocate(39.0, Eigen::Vector3d(0.0, 0.2, 0.0));
  EXPECT_TRUE(a.saturated);
  const Eigen::Vector4d wrench = allocator.Wrench(a.rotor_thrusts);
  EXPECT_NEAR(wrench[2], 0.2, 1e-9);
  EXPECT_LT(wrench[0], 39.0);
}

TEST(ControlAllocator, StaysWithinRotorLimitsForAnyDemand) {
  const VehicleParameters v;
  const ControlAllocator allocator(v);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> force(-10.0, 60.0), torque(-5.0, 5.0);
  for (int k = 0; k < 1000; ++k) {
    const Allocation a =
        allocator.Allocate(force(rng), Eigen::Vector3d(torque(rng), torque(rng), torque(rng)));
    EXPECT_GE(a.rotor_thrusts.minCoeff(), 0.0);
    EXPECT_LE(a.rotor_thrusts.maxCoeff(), v.max_rotor_thrust);
  }
}

}  // namespace
}  // namespace proxima
