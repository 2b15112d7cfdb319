// The estimate job of a log file: its defaults, its report, and the guard
// that keeps a misfitting tuning from the estimate.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "proxima/closed_loop/simulation.h"
#include "proxima/offline/log_file_estimation.h"

namespace proxima {
namespace {

// A hover and a climb under the ceiling at `rate` rows a second, each with a
// fresh motion-capture sample.
FlightLog Flight(double rate, double duration = 6.0) {
  SimulationOptions o;
  o.duration = duration;
  o.controller_rate = rate;
  o.mocap.rate = rate;
  o.approach.hover_time = 1.0;
  o.approach.climb_time = 2.0;
  o.approach.settle_time = 1.0;
  ApplyVehicleDefaults(&o);
  return Simulate(o).log;
}

LogFileEstimate Estimate(FlightLog log, const LogFileEstimationOptions& options) {
  FlightLogRead read;
  read.log = std::move(log);
  return EstimatePreparedLog(PrepareFlightLog(std::move(read), "flight.csv", {}, true),
                             "flight.csv", options);
}

double MeanRms(const LogFileEstimate& e) {
  const double* rms = e.estimation->summary.rms_error;
  return (rms[0] + rms[1] + rms[2]) / 3.0;
}

TEST(LogFileEstimation, UsesEverySampleByDefaultAndSaysWhatDecimationLoses) {
  const FlightLog log = Flight(/*rate=*/500.0);
  LogFileEstimationOptions o;  // the defaults: tuned to the log
  const LogFileEstimate every = Estimate(log, o);
  EXPECT_EQ(static_cast<std::size_t>(every.estimation->summary.steps), log.num_rows());
  EXPECT_NEAR(every.log_rate, 500.0, 1.0);
  EXPECT_EQ(every.FullReport().find("  rate  "), std::string::npos) << every.FullReport();
  o.rate = 100.0;
  const LogFileEstimate decimated = Estimate(log, o);
  EXPECT_LT(decimated.estimation->summary.steps, every.estimation->summary.steps / 3);
  EXPECT_NE(decimated.FullReport().find("the log has 500 rows a second and the estimator ran "
                                        "at 100 Hz"),
            std::string::npos)
      << decimated.FullReport();
  // Offline, the samples thrown away cost accuracy.
  EXPECT_LT(MeanRms(every), MeanRms(decimated));
}

TEST(LogFileEstimation, ATuningWithALevelOnItsCeilingUnderEveryModelIsNotUsed) {
  // Vertical velocity drowned in 3 m/s of white noise, beyond what any
  // sensor the tuner allows for reads: its level ends on the ceiling.
  FlightLog log = Flight(/*rate=*/100.0, /*duration=*/8.0);
  std::vector<double> vz = log.Column("vz");
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (double& v : vz) v += noise(random);
  log.SetColumn("vz", vz);
  const LogFileEstimate e = Estimate(log, LogFileEstimationOptions{});
  ASSERT_TRUE(e.tuning);
  // Under every force model: no tuning, and the report says why.
  EXPECT_FALSE(e.tuning->tuning.usable());
  ASSERT_EQ(e.tuning->tuning.fits.size(), 3u);
  // Each puts a vertical velocity level (measurement or process: white
  // noise this large reads as either) on its ceiling.
  for (const ForceModelFit& f : e.tuning->tuning.fits) {
    ASSERT_EQ(f.levels_on_ceiling.size(), 1u) << ForceModelName(f.model);
    EXPECT_TRUE(f.levels_on_ceiling[0] == NoiseLevels::kVelocityZ ||
                f.levels_on_ceiling[0] == NoiseLevels::kVelocityProcessZ);
  }
  const std::string report = e.FullReport();
  EXPECT_NE(report.find("no force model fits this log: random-walk puts velocity_"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("gauss-markov puts velocity_"), std::string::npos) << report;
  EXPECT_NE(report.find("the estimate uses the preset default unchanged"), std::string::npos);
  // The estimate ran with the preset, not with the misfit.
  EXPECT_EQ(e.estimator_options.measurement_weight, e.preset.measurement_weight);
  EXPECT_EQ(e.estimator_options.process_weight, e.preset.process_weight);
  EXPECT_EQ(e.estimation->summary.solver_failures, 0);
}

TEST(LogFileEstimation, AGoodTuningPassesTheGuard) {
  LogFileEstimationOptions o;
  const LogFileEstimate e = Estimate(Flight(/*rate=*/100.0), o);
  ASSERT_TRUE(e.tuning && e.tuning->tuning.usable());
  EXPECT_TRUE(e.guard.empty()) << e.FullReport();
  EXPECT_EQ(e.estimator_options.measurement_weight, e.tuning->options.measurement_weight);
}

}  // namespace
}  // namespace proxima

namespace proxima {
namespace {

TEST(LogFileEstimation, ALogFlownAtFullThrottleSaysWhyItCannotBeTunedAndUsesThePreset) {
  FlightLog log = Flight(/*rate=*/100.0);
  // The throttle saturated on all but the first 2 s: 200 samples to tune on.
  const std::vector<double>& t = log.Column("t");
  std::vector<double> throttle(t.size());
  int saturated = 0;
  for (std::size_t r = 0; r < t.size(); ++r) {
    throttle[r] = t[r] < 2.0 ? 0.5 : 1.0;
    saturated += throttle[r] == 1.0;
  }
  log.SetColumn("throttle", std::move(throttle));
  const LogFileEstimate e = Estimate(log, LogFileEstimationOptions());
  ASSERT_TRUE(e.tuning.has_value());
  EXPECT_FALSE(e.tuning->tuning.usable());
  const std::string report = e.FullReport();
  EXPECT_NE(report.find("samples with position or velocity left out: their throttle was "
                        "saturated"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("the estimate uses the preset default unchanged"), std::string::npos)
      << report;
  EXPECT_EQ(e.estimation->summary.thrust_unreliable, saturated);
}

}  // namespace
}  // namespace proxima
