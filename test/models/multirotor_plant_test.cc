#include "proxima/models/multirotor_plant.h"

#include <cmath>

#include <gtest/gtest.h>

#include "proxima/models/constants.h"

namespace proxima {
namespace {

PlantOptions FreeAir() {
  PlantOptions o;
  o.has_ceiling = false;
  o.proximity.ground_effect = false;
  return o;
}

// Hover state whose rotor plane sits `distance` below the ceiling.
PlantState BelowCeiling(const PlantOptions& o, double distance) {
  return MultirotorPlant::HoverState(o.vehicle, Eigen::Vector3d(0, 0, o.ceiling_height - distance));
}

double HoverSpeed(const VehicleParameters& v) {
  return std::sqrt(v.mass * kGravity / (4.0 * v.thrust_coefficient));
}

TEST(MultirotorPlant, HoversInFreeAirWithTheDesignPower) {
  const PlantOptions o = FreeAir();
  MultirotorPlant plant(o, MultirotorPlant::HoverState(o.vehicle, {0, 0, 1}));
  const Eigen::Vector4d hover = Eigen::Vector4d::Constant(HoverSpeed(o.vehicle));
  for (int k = 0; k < 2000; ++k) plant.Step(hover, 0.001);
  EXPECT_NEAR((plant.state().position - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(plant.outputs().external_force.norm(), 0.0, 1e-9);
  const double per_rotor = o.vehicle.mass * kGravity / 4.0;
  EXPECT_NEAR(plant.outputs().electrical_power, 4.0 * 5.73 * std::pow(per_rotor, 1.6) + 6.0, 1e-6);
  EXPECT_NEAR(plant.outputs().battery.voltage * plant.outputs().battery.current,
              plant.outputs().electrical_power, 1e-6);
}

TEST(MultirotorPlant, FallsFreelyWithRotorsOff) {
  const PlantOptions o = FreeAir();
  PlantState s;
  s.position.z() = 10.0;
  MultirotorPlant plant(o, s);
  for (int k = 0; k < 1000; ++k) plant.Step(Eigen::Vector4d::Zero(), 0.001);
  EXPECT_NEAR(plant.state().velocity.z(), -kGravity, 1e-9);
  EXPECT_NEAR(plant.state().position.z(), 10.0 - 0.5 * kGravity, 1e-9);
}

TEST(MultirotorPlant, ThrustRatiosAtThePapersDistances) {
  PlantOptions o;
  o.proximity.ground_effect = false;
  const double s[] = {1.83, 1.42, 1.00, 0.58};
  const double expected[] = {1.009, 1.015, 1.030, 1.085};
  for (int i = 0; i < 4; ++i) {
    MultirotorPlant plant(o, BelowCeiling(o, s[i] * o.vehicle.rotor_radius));
    const PlantState& st = plant.state();
    const double free = o.vehicle.thrust_coefficient * st.rotor_speeds[0] * st.rotor_speeds[0];
    for (int r = 0; r < 4; ++r) {
      EXPECT_NEAR(plant.outputs().rotor_thrusts[r] / free, expected[i], 6e-4);
    }
    // The true external force is the proximity thrust increment.
    EXPECT_NEAR(plant.outputs().external_force.z(),
                plant.outputs().rotor_thrusts.sum() - 4.0 * free, 1e-12);
    EXPECT_NEAR(plant.outputs().ceiling_distance,
                s[i] * o.vehicle.rotor_radius - o.vehicle.top_offset, 1e-12);
  }
}

TEST(MultirotorPlant, TiltUnderTheCeilingMakesATorque) {
  PlantOptions o;
  o.proximity.ground_effect = false;
  PlantState s = BelowCeiling(o, 0.09);
  s.attitude = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX());
  MultirotorPlant plant(o, s);
  const Eigen::Vector4d thrusts = plant.outputs().rotor_thrusts;
  // Rolled right-side up (+x roll raises the left rotors, +y): they are
  // closer to the ceiling and push harder, rolling further.
  EXPECT_GT(thrusts[1] + thrusts[2], thrusts[0] + thrusts[3]);
  plant.Step(s.rotor_speeds, 0.001);
  EXPECT_GT(plant.state().body_rates.x(), 0.0);
}

TEST(MultirotorPlant, CeilingContactIsInelasticAndHolds) {
  PlantOptions o;
  o.proximity.ground_effect = false;
  MultirotorPlant plant(o, BelowCeiling(o, 0.2));
  const Eigen::Vector4d climb = Eigen::Vector4d::Constant(1.2 * HoverSpeed(o.vehicle));
  for (int k = 0; k < 3000; ++k) plant.Step(climb, 0.001);
  EXPECT_TRUE(plant.outputs().ceiling_contact);
  EXPECT_NEAR(plant.TopHeight(), o.ceiling_height, 1e-9);
  EXPECT_NEAR(plant.state().velocity.z(), 0.0, 1e-12);
  EXPECT_EQ(plant.outputs().ceiling_distance, 0.0);
  // The contact force cancels the net upward force: no vertical motion and
  // the lumped external force includes the ceiling pushing down.
  const double free =
      4.0 * o.vehicle.thrust_coefficient * std::pow(plant.state().rotor_speeds[0], 2);
  EXPECT_NEAR(plant.outputs().external_force.z(), o.vehicle.mass * kGravity - free, 1e-6);
  // Cutting the rotors lets it fall away again.
  for (int k = 0; k < 300; ++k) plant.Step(Eigen::Vector4d::Zero(), 0.001);
  EXPECT_FALSE(plant.outputs().ceiling_contact);
  EXPECT_LT(plant.state().velocity.z(), 0.0);
}

TEST(MultirotorPlant, GroundStopsAFall) {
  PlantOptions o = FreeAir();
  PlantState s;
  s.position.z() = 0.3;
  MultirotorPlant plant(o, s);
  for (int k = 0; k < 1000; ++k) plant.Step(Eigen::Vector4d::Zero(), 0.001);
  EXPECT_TRUE(plant.outputs().ground_contact);
  EXPECT_NEAR(plant.state().position.z(), 0.0, 1e-12);
}

TEST(MultirotorPlant, MotorsLagWithTheirTimeConstantAndSaturate) {
  const PlantOptions o = FreeAir();
  PlantState s;
  s.position.z() = 10.0;
  MultirotorPlant plant(o, s);
  const double tau = o.vehicle.motor_time_constant;
  const Eigen::Vector4d command = Eigen::Vector4d::Constant(500.0);
  const int steps = static_cast<int>(std::lround(tau / 0.0001));
  for (int k = 0; k < steps; ++k) plant.Step(command, 0.0001);
  EXPECT_NEAR(plant.state().rotor_speeds[0], 500.0 * (1.0 - std::exp(-1.0)), 0.05);
  for (int k = 0; k < 2000; ++k) {
    plant.Step(Eigen::Vector4d::Constant(1e5), 0.0001);
  }
  EXPECT_LE(plant.state().rotor_speeds.maxCoeff(), o.vehicle.MaxRotorSpeed() + 1e-9);
}

TEST(MultirotorPlant, DifferentialRotorSpeedYaws) {
  const PlantOptions o = FreeAir();
  MultirotorPlant plant(o, MultirotorPlant::HoverState(o.vehicle, {0, 0, 5}));
  const double w = HoverSpeed(o.vehicle);
  // Rotors 0 and 1 have +z drag torque.
  plant.Step(Eigen::Vector4d(w * 1.1, w * 1.1, w * 0.9, w * 0.9), 0.01);
  EXPECT_GT(plant.state().body_rates.z(), 0.0);
  EXPECT_NEAR(plant.state().body_rates.x(), 0.0, 1e-9);
  EXPECT_NEAR(plant.state().body_rates.y(), 0.0, 1e-9);
}

TEST(MultirotorPlant, DisturbanceIsPartOfTheTrueExternalForce) {
  PlantOptions o = FreeAir();
  o.disturbance = [](double t) { return Eigen::Vector3d(t >= 0.5 ? 1.0 : 0.0, 0.0, 0.0); };
  MultirotorPlant plant(o, MultirotorPlant::HoverState(o.vehicle, {0, 0, 5}));
  const Eigen::Vector4d hover = Eigen::Vector4d::Constant(HoverSpeed(o.vehicle));
  for (int k = 0; k < 1000; ++k) plant.Step(hover, 0.001);
  EXPECT_NEAR(plant.outputs().external_force.x(), 1.0, 1e-12);
  EXPECT_GT(plant.state().velocity.x(), 0.0);
}

TEST(MultirotorPlant, RejectsInvalidOptions) {
  PlantOptions o;
  o.vehicle.mass = -1.0;
  EXPECT_THROW(MultirotorPlant(o, PlantState()), std::invalid_argument);
  PlantOptions weak;
  weak.vehicle.max_rotor_thrust = 1.0;
  std::string error;
  EXPECT_FALSE(weak.IsValid(&error));
  EXPECT_NE(error.find("cannot hover"), std::string::npos);
}

}  // namespace
}  // namespace proxima
