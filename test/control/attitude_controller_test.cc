#include "proxima/control/attitude_controller.h"

#include <gtest/gtest.h>

#include "proxima/control/control_allocator.h"
#include "proxima/models/multirotor_plant.h"
#include "proxima/models/rotation.h"

namespace proxima {
namespace {

TEST(AttitudeController, TracksAnAttitudeStepOnThePlant) {
  PlantOptions o;
  o.has_ceiling = false;
  o.proximity.ground_effect = false;
  MultirotorPlant plant(o, MultirotorPlant::HoverState(o.vehicle, {0, 0, 50}));
  AttitudeController controller({}, o.vehicle.inertia);
  const ControlAllocator allocator(o.vehicle);
  const Eigen::Quaterniond desired = QuaternionFromEulerZyx(0.2, -0.1, 0.3);
  // Tilt error: angle between the body z axes (roll/pitch respond faster
  // than yaw, whose gains are lower, as in PX4).
  auto tilt_error = [&] {
    const Eigen::Vector3d z = plant.state().attitude * Eigen::Vector3d::UnitZ();
    return std::acos(std::min(1.0, z.dot(desired * Eigen::Vector3d::UnitZ())));
  };
  double tilt_error_at_half_second = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d torque =
        controller.Update(desired, plant.state().attitude, plant.state().body_rates, 0.001);
    plant.Step(allocator.Allocate(o.vehicle.mass * 9.8, torque).rotor_speeds, 0.001);
    if (k == 499) tilt_error_at_half_second = tilt_error();
  }
  EXPECT_LT(tilt_error_at_half_second, 0.01);
  // The rate integral unwinds with a slow (~2.5 s) tail of a few mrad.
  EXPECT_LT(plant.state().attitude.angularDistance(desired), 2e-3);
  EXPECT_LT(plant.state().body_rates.norm(), 1e-2);
}

TEST(AttitudeController, RejectsInvalidGains) {
  AttitudeControllerOptions o;
  o.rate_p.x() = 0.0;
  EXPECT_THROW(AttitudeController(o, Eigen::Vector3d::Ones()), std::invalid_argument);
}

}  // namespace
}  // namespace proxima
