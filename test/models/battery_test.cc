#include "proxima/models/battery.h"

#include <cmath>

#include <gtest/gtest.h>

namespace proxima {
namespace {

TEST(Battery, OpenCircuitVoltageFollowsTheTable) {
  BatteryParameters p;
  EXPECT_NEAR(Battery(p).OpenCircuitVoltage(), 16.8, 1e-12);
  p.initial_soc = 0.5;
  EXPECT_NEAR(Battery(p).OpenCircuitVoltage(), 15.0, 1e-12);
  p.initial_soc = 0.625;  // halfway between 0.5 and 0.75
  EXPECT_NEAR(Battery(p).OpenCircuitVoltage(), 4 * 3.825, 1e-12);
}

TEST(Battery, DrawSolvesPowerBalanceAndCountsCharge) {
  Battery battery;
  const BatteryReading r = battery.Draw(170.0, 10.0);
  EXPECT_NEAR(r.voltage * r.current, 170.0, 1e-9);
  EXPECT_NEAR(r.voltage, 16.8 - 0.05 * r.current, 1e-12);
  EXPECT_FALSE(r.overloaded);
  EXPECT_NEAR(r.soc, 1.0 - r.current * 10.0 / (3600.0 * 5.0), 1e-12);
}

TEST(Battery, OverloadIsCappedAndFlagged) {
  Battery battery;
  const BatteryReading r = battery.Draw(1e6, 0.001);
  EXPECT_TRUE(r.overloaded);
  EXPECT_NEAR(r.voltage, 16.8 / 2.0, 1e-9);  // maximum power point
}

TEST(Battery, RejectsInvalidParameters) {
  BatteryParameters p;
  p.cell_ocv_table.pop_back();
  EXPECT_THROW(Battery{p}, std::invalid_argument);
}

TEST(PowerModel, RotorPowerLaw) {
  const PowerModelParameters power;
  EXPECT_NEAR(power.RotorPower(3.4323275), 5.73 * std::pow(3.4323275, 1.6), 1e-12);
  EXPECT_EQ(power.RotorPower(-1.0), 0.0);
}

}  // namespace
}  // namespace proxima
