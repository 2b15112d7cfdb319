// CalibratePreparedLogs leaves values beyond physics out of the fit, as
// `estimate` leaves them out of the estimate, and says which rows.
#include <cmath>

#include <gtest/gtest.h>

#include "proxima/closed_loop/simulation.h"
#include "proxima/offline/log_file_calibration.h"

namespace proxima {
namespace {

constexpr double kMaxThrust = 32.0;  // the plant's throttle map [N]

// A 3 s climb logged with throttle (through the plant's map), away from
// any ceiling.
PreparedLog ThrottleClimb() {
  SimulationOptions o;
  o.plant.vehicle.thrust_model = {kMaxThrust, 0.38, 0.0};
  o.log_throttle = true;
  o.plant.proximity.ceiling_model = CeilingModel::kNone;
  o.plant.proximity.ground_effect = false;
  o.plant.ceiling_height = 4.0;
  o.approach.start_distance = 1.5;
  o.approach.target_distance = 0.5;
  o.approach.hover_time = 1.0;
  o.approach.climb_time = 3.0;
  o.duration = 6.0;
  FlightLogRead read;
  read.log = Simulate(o).log;
  return PrepareFlightLog(std::move(read), "climb.csv", VehicleSource(), /*need_thrust=*/false);
}

// Replaces one cell.
void SetCell(FlightLog* log, const char* column, std::size_t row, double value) {
  std::vector<double> values = log->Column(column);
  values[row] = value;
  log->SetColumn(column, std::move(values));
}

double FittedMaxThrust(const PreparedLog& log, const PlausibilityLimits& limits,
                       std::vector<std::string>* skipped = nullptr) {
  LogFileCalibrationOptions o;
  o.limits = limits;
  const LogFileCalibration c = CalibratePreparedLogs({log}, {"climb.csv"}, o);
  if (skipped) *skipped = c.skipped;
  EXPECT_TRUE(c.result.IsUsable()) << c.result.message;
  return c.result.value(CalibrationParameter::kMaxThrust);
}

TEST(LogFileCalibration, LeavesImplausibleSamplesOutOfTheFitAndSaysWhich) {
  const PreparedLog clean = ThrottleClimb();
  PreparedLog corrupted = clean, with_holes = clean;
  for (std::size_t row : {299, 300, 301}) SetCell(&corrupted.log, "vz", row, 5e3);  // > 1e3 m/s
  SetCell(&corrupted.log, "roll", 400, 100.0);                                      // > 4 pi
  // The same rows missing: what the fit should see of the corrupted log.
  for (std::size_t row : {299, 300, 301, 400}) SetCell(&with_holes.log, "x", row, std::nan(""));

  const PlausibilityLimits limits;
  EXPECT_NEAR(FittedMaxThrust(clean, limits), kMaxThrust, 0.015 * kMaxThrust);
  std::vector<std::string> skipped;
  const double fit = FittedMaxThrust(corrupted, limits, &skipped);
  EXPECT_NEAR(fit, FittedMaxThrust(with_holes, limits), 1e-9 * kMaxThrust);
  EXPECT_NEAR(fit, kMaxThrust, 0.015 * kMaxThrust);
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_NE(skipped[0].find("climb.csv: 3 samples with an implausible velocity"), std::string::npos)
      << skipped[0];
  EXPECT_NE(skipped[0].find("left out of the fit, data rows 300-302"), std::string::npos)
      << skipped[0];
  EXPECT_NE(skipped[1].find("implausible attitude"), std::string::npos) << skipped[1];
  EXPECT_NE(skipped[1].find("data row 401"), std::string::npos) << skipped[1];

  // Without the limits the same rows wreck the fit.
  PlausibilityLimits none;
  none.position = none.velocity = none.angle = none.specific_force = 1e300;
  none.thrust_in_weights = 1e300;
  LogFileCalibrationOptions o;
  o.limits = none;
  EXPECT_FALSE(CalibratePreparedLogs({corrupted}, {"climb.csv"}, o).result.IsUsable());
}

}  // namespace
}  // namespace proxima
