#include "proxima/control/control_allocator.h"

#include <random>

#include <gtest/gtest.h>

#include "proxima/models/ceiling_thrust_gain.h"
#include "proxima/models/rotation.h"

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

// Near a ceiling each rotor gains by its own factor: with those gains
// divided out, the rotors' thrusts there (speed^2 k_f times each factor)
// make the demanded torque (times the mean factor), not the plant's tilt.
TEST(ControlAllocator, DividesOutTheRotorsRelativeGains) {
  const VehicleParameters v;
  const ControlAllocator allocator(v);
  CeilingKnowledge ceiling;
  ceiling.height = 1.1;
  ceiling.proximity.ceiling_model = CeilingModel::kInvertedCheesemanBennett;
  const Eigen::Quaterniond attitude = QuaternionFromEulerZyx(0.05, -0.03, 0.2);
  const Eigen::Vector4d gains = CeilingRelativeRotorGains(ceiling, 1.0, attitude);
  EXPECT_NEAR(gains.mean(), 1.0, 1e-12);
  EXPECT_GT(gains.maxCoeff() - gains.minCoeff(), 0.02);  // the tilt matters there
  const Eigen::Vector3d torque(0.05, -0.04, 0.01);
  const Allocation a = allocator.Allocate(13.0, torque, gains);
  EXPECT_FALSE(a.saturated);
  Eigen::Vector4d delivered;  // relative to the mean factor
  for (int i = 0; i < 4; ++i) {
    delivered[i] = gains[i] * v.thrust_coefficient * a.rotor_speeds[i] * a.rotor_speeds[i];
  }
  const Eigen::Vector4d wrench = allocator.Wrench(delivered);
  EXPECT_NEAR(wrench[0], 13.0, 1e-9);
  EXPECT_LT((wrench.tail<3>() - torque).norm(), 1e-9);
  // The free-air mixer's speeds there would make another torque.
  const Allocation plain = allocator.Allocate(13.0, torque);
  for (int i = 0; i < 4; ++i) {
    delivered[i] = gains[i] * v.thrust_coefficient * plain.rotor_speeds[i] * plain.rotor_speeds[i];
  }
  EXPECT_GT((allocator.Wrench(delivered).tail<3>() - torque).norm(), 0.01);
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
