#include "proxima/closed_loop/simulation.h"

#include <sstream>

#include <gtest/gtest.h>

#include "proxima/datasets/csv_log.h"

namespace proxima {
namespace {

SimulationOptions CeilingFlight(double distance, std::uint64_t seed) {
  SimulationOptions o;
  o.approach.target_distance = distance;
  o.mocap.seed = seed;
  return o;
}

// The paper's Section VI for PID: it holds far from the ceiling and is
// sucked up and sticks when commanded 1 cm below it (default ceiling model).
class PidUnderCeiling : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(PidUnderCeiling, HoldsAtSixteenCentimetres) {
  const SimulationSummary s = Simulate(CeilingFlight(0.16, GetParam())).summary;
  EXPECT_EQ(s.contact_time, 0.0);
  EXPECT_FALSE(s.ended_stuck);
  EXPECT_LT(std::abs(s.mean_distance_error), 0.01);
  EXPECT_LT(s.std_distance_error, 0.01);
}

TEST_P(PidUnderCeiling, SticksWhenCommandedToOneCentimetre) {
  const SimulationSummary s = Simulate(CeilingFlight(0.01, GetParam())).summary;
  EXPECT_TRUE(s.ended_stuck);
  EXPECT_GT(s.contact_time, 0.5 * (14.0 - s.hold_start));
  EXPECT_NEAR(s.mean_distance_error, -0.01, 1e-3);  // pressed against it
}

INSTANTIATE_TEST_SUITE_P(Seeds, PidUnderCeiling, ::testing::Values(1, 2, 3));

TEST(Simulation, PowerDropsNearTheCeilingAndTheBatteryIsConsistent) {
  const SimulationResult r = Simulate(CeilingFlight(0.11, 1));
  EXPECT_LT(r.summary.mean_hold_power, r.summary.mean_hover_power);
  EXPECT_GT(r.summary.mean_hold_current, 0.0);
  const auto& v = r.log.Column("voltage");
  const auto& i = r.log.Column("current");
  const auto& p = r.log.Column("power");
  for (size_t k = 1; k < r.log.num_rows(); k += 97) {
    EXPECT_NEAR(v[k] * i[k], p[k], 1e-6 * p[k]);
  }
}

TEST(Simulation, TrueForceMatchesTheCeilingEffectWhileHolding) {
  const SimulationResult r = Simulate(CeilingFlight(0.11, 1));
  // At d/R = 1.42 the momentum model adds 1.5 % of the hover thrust upward.
  const auto& t = r.log.Column("t");
  const auto& fz = r.log.Column("fz_true");
  const double expected = 0.015 * 1.4 * 9.80665;
  int checked = 0;
  for (size_t k = 0; k < r.log.num_rows(); ++k) {
    if (t[k] > r.summary.hold_start) {
      EXPECT_NEAR(fz[k], expected, 0.25 * expected);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(Simulation, IsDeterministicForASeedAndWritesAValidLog) {
  const SimulationResult a = Simulate(CeilingFlight(0.06, 7));
  const SimulationResult b = Simulate(CeilingFlight(0.06, 7));
  const SimulationResult c = Simulate(CeilingFlight(0.06, 8));
  EXPECT_EQ(a.log.Column("z"), b.log.Column("z"));
  EXPECT_NE(a.log.Column("z"), c.log.Column("z"));
  std::stringstream buffer;
  WriteCsvLog(a.log, buffer);
  const FlightLog back = ParseCsvLog(buffer, "simulated");
  EXPECT_EQ(back.num_rows(), a.log.num_rows());
  EXPECT_DOUBLE_EQ(*back.MetadataNumber("mass_kg"), 1.4);
  EXPECT_NEAR(back.num_rows(), 14.0 * 100.0, 2.0);
}

TEST(Simulation, RejectsInvalidOptions) {
  SimulationOptions o;
  o.controller_rate = 300.0;  // 1000 / 300 is not whole
  EXPECT_THROW(Simulate(o), std::invalid_argument);
  SimulationOptions far;
  far.approach.start_distance = 10.0;  // below the ground
  EXPECT_THROW(Simulate(far), std::invalid_argument);
}

}  // namespace
}  // namespace proxima
