// What an offline estimate holds over each interval between samples
// (IntervalInput): the mean of the interval's two samples against the
// first sample's. Holding the first lags the thrust by half an interval,
// which on an aggressive flight reads as a force; on a gentle one the
// two agree.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "aggressive_flight.h"
#include "estimation_family.h"
#include "proxima/offline/log_estimation.h"
#include "proxima/offline/log_tuning.h"

namespace proxima {
namespace {

// Tuned and estimated (filter) with the interval input; RMSE from 1 s on.
double TunedRmse(const FlightLog& log, double mass, ForceModel model, IntervalInput input) {
  LogTuningOptions tuning;
  tuning.base = DefaultEstimatorOptions(mass);
  tuning.mass = mass;
  tuning.interval_input = input;
  tuning.tuning.force_models = {model};
  const LogTuningResult tuned = TuneEstimator(log, tuning);
  EXPECT_TRUE(tuned.tuning.usable());
  LogEstimationOptions o;
  o.estimator_options = tuned.options;
  o.mass = mass;
  o.interval_input = input;
  return testing::ForceRmse(EstimateLog(log, o).estimate);
}

TEST(IntervalInput, TheMeanRemovesTheHoldsLagOnAnAggressiveFlight) {
  const FlightLog log = testing::AggressiveFigureEight(100.0, 20.0);
  for (ForceModel model : {ForceModel::kRandomWalk, ForceModel::kForceRate}) {
    const double mean = TunedRmse(log, testing::kAggressiveFlightMass, model, IntervalInput::kMean);
    const double held = TunedRmse(log, testing::kAggressiveFlightMass, model, IntervalInput::kHeld);
    std::printf("aggressive_figure8_100 %-12s mean %.4f N  held %.4f N (%.3f)\n",
                ForceModelName(model).c_str(), mean, held, mean / held);
    EXPECT_LE(mean, 0.5 * held) << ForceModelName(model);
  }
}

TEST(IntervalInput, OnAGentleFlightTheMeanAndTheHoldAgree) {
  const testing::FamilyFlight f = testing::EstimationFamily()[0];  // f450_step, 100 Hz
  const FlightLog log = Simulate(testing::FlightOptions(f)).log;
  const double mean = TunedRmse(log, f.mass, ForceModel::kRandomWalk, IntervalInput::kMean);
  const double held = TunedRmse(log, f.mass, ForceModel::kRandomWalk, IntervalInput::kHeld);
  std::printf("%s mean %.4f N  held %.4f N (%.3f)\n", f.name.c_str(), mean, held, mean / held);
  EXPECT_LE(mean, 1.02 * held);
}

}  // namespace
}  // namespace proxima
