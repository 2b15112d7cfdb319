// The samples an offline estimate sees: with IntervalInput::kMean each
// sample's inputs are the mean of its own and the next kept sample's.
#include "log_samples.h"

#include <cmath>

#include <gtest/gtest.h>

namespace proxima {
namespace {

FlightLog FourRows(double gap_after_second) {
  FlightLog log;
  for (const char* c : {"t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "thrust"}) {
    log.AddColumn(c);
  }
  const double t[4] = {0.0, 0.01, 0.01 + gap_after_second, 0.02 + gap_after_second};
  const double yaw[4] = {3.1, -3.1, 0.2, 0.4};  // the first interval crosses +-pi
  const double thrust[4] = {10.0, 12.0, 13.0, 15.0};
  for (int k = 0; k < 4; ++k) {
    log.AppendRow({t[k], 0, 0, 1, 0, 0, 0, 0.1 * k, -0.1 * k, yaw[k], thrust[k]});
  }
  return log;
}

TEST(LogSamples, EachIntervalHoldsTheMeanOfItsTwoSamples) {
  const FlightLog log = FourRows(0.01);
  const internal::LogSamples mean(log, 0.0, PlausibilityLimits(), 1.0, IntervalInput::kMean, 0.25);
  EXPECT_DOUBLE_EQ(mean.At(0).thrust, 11.0);
  EXPECT_NEAR(mean.At(0).attitude[0], 0.05, 1e-12);
  EXPECT_NEAR(mean.At(0).attitude[1], -0.05, 1e-12);
  // Across +-pi the mean is at pi, not at 0.
  EXPECT_NEAR(std::abs(mean.At(0).attitude[2]), M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(mean.At(1).thrust, 12.5);
  EXPECT_DOUBLE_EQ(mean.At(3).thrust, 15.0);  // the last sample holds its own
  const internal::LogSamples held(log, 0.0, PlausibilityLimits(), 1.0, IntervalInput::kHeld, 0.25);
  EXPECT_DOUBLE_EQ(held.At(0).thrust, 10.0);
  EXPECT_DOUBLE_EQ(held.At(0).attitude[2], 3.1);
}

TEST(LogSamples, NoMeanAcrossAGapOrWithASaturatedNextSample) {
  const FlightLog gap = FourRows(0.5);
  const internal::LogSamples across(gap, 0.0, PlausibilityLimits(), 1.0, IntervalInput::kMean,
                                    0.25);
  EXPECT_DOUBLE_EQ(across.At(1).thrust, 12.0);  // the estimator resets there
  EXPECT_DOUBLE_EQ(across.At(0).thrust, 11.0);
  FlightLog saturated = FourRows(0.01);
  saturated.SetColumn("throttle", {0.5, 1.0, 0.5, 0.5});
  const internal::LogSamples at_full(saturated, 0.0, PlausibilityLimits(), 1.0,
                                     IntervalInput::kMean, 0.25);
  EXPECT_DOUBLE_EQ(at_full.At(0).thrust, 10.0);  // the next thrust is unknown
  EXPECT_FALSE(at_full.At(1).thrust_reliable);
}

}  // namespace
}  // namespace proxima
