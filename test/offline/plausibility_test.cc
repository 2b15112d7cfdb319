// Values beyond physics in a log: flagged, skipped and counted, never
// turned into a force.
#include "proxima/offline/plausibility.h"

#include <cmath>

#include <gtest/gtest.h>

#include "proxima/models/constants.h"
#include "proxima/offline/log_estimation.h"

namespace proxima {
namespace {

constexpr double kMass = 1.4;

// A hover at 1 m, 100 Hz, 4 s, with a true force of 0.
FlightLog Hover() {
  FlightLog log;
  for (const char* c : {"t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "thrust",
                        "fx_true", "fy_true", "fz_true"}) {
    log.AddColumn(c);
  }
  for (int k = 0; k < 400; ++k) {
    log.AppendRow({0.01 * k, 0, 0, 1, 0, 0, 0, 0, 0, 0, kMass * kGravity, 0, 0, 0});
  }
  return log;
}

void Set(FlightLog* log, const char* column, std::size_t row, double value) {
  std::vector<double> values = log->Column(column);
  values[row] = value;
  log->SetColumn(column, values);
}

TEST(Plausibility, OutliersAreSkippedCountedAndNotMadeAForce) {
  FlightLog log = Hover();
  for (std::size_t r : {120u, 121u, 122u, 300u}) Set(&log, "z", r, 1e5);
  Set(&log, "vx", 200, -5e3);
  Set(&log, "thrust", 250, -3.0);
  Set(&log, "roll", 260, 40.0);
  LogEstimationOptions o;
  o.mass = kMass;
  o.rate = 0.0;
  const LogEstimationResult result = EstimateLog(log, o);
  const std::vector<SkippedSamples>& skipped = result.summary.skipped;
  ASSERT_EQ(skipped.size(), 4u);
  EXPECT_EQ(skipped[0].rows, (std::vector<std::size_t>{121, 122, 123, 301}));
  EXPECT_EQ(DescribeSkipped(skipped[0]),
            "4 samples with an implausible position (|x|, |y| or |z| > 10000 m): position "
            "skipped, data rows 121-123, 301");
  EXPECT_EQ(skipped[1].rows, (std::vector<std::size_t>{201}));
  EXPECT_EQ(skipped[2].action, "thrust left to the model");
  EXPECT_EQ(skipped[3].action, "sample dropped");
  EXPECT_EQ(result.estimate.num_rows(), 399u);  // the dropped sample
  EXPECT_EQ(result.summary.solver_failures, 0);
  // The force stays at its truth (0) through all of them.
  for (double f : result.estimate.Column("fz")) ASSERT_LT(std::abs(f), 0.2);
  for (double f : result.estimate.Column("fx")) ASSERT_LT(std::abs(f), 0.2);
}

TEST(Plausibility, LimitsAreOptions) {
  FlightLog log = Hover();
  Set(&log, "z", 100, 50.0);
  LogEstimationOptions o;
  o.mass = kMass;
  EXPECT_TRUE(EstimateLog(log, o).summary.skipped.empty());
  o.limits.position = 20.0;
  EXPECT_EQ(EstimateLog(log, o).summary.skipped.size(), 1u);
  o.limits.position = 0.0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "the plausible position limit must be > 0");
}

TEST(Plausibility, ManyRangesAreCut) {
  SkippedSamples s{"x", "y", {1, 3, 5, 7, 9, 11, 13, 14, 15}};
  EXPECT_EQ(DescribeSkipped(s, 3), "9 samples with x: y, data rows 1, 3, 5, ...");
  EXPECT_EQ(DescribeSkipped(s), "9 samples with x: y, data rows 1, 3, 5, 7, 9, 11, ...");
  EXPECT_EQ(DescribeSkipped(s, 7), "9 samples with x: y, data rows 1, 3, 5, 7, 9, 11, 13-15");
}

}  // namespace
}  // namespace proxima
