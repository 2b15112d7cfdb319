// The closed loop under drawn faults: at least 200 flights with no NaN and
// no crash, every solver failure counted, and the Force-NMPC holding at
// least as often as the PID in every factor bin.
#include "proxima/closed_loop/monte_carlo.h"

#include <filesystem>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "proxima/closed_loop/monte_carlo_report.h"
#include "proxima/datasets/csv_log.h"

namespace proxima {
namespace {

MonteCarloOptions Study(int draws) {
  MonteCarloOptions o;
  o.draws = draws;
  o.seed = 2026;
  o.base.force_switch_time = 1.0;
  // A shorter flight than the paper's: 1 s hover, 3 s climb, 1 s settle, 3 s hold.
  o.base.approach.hover_time = 1.0;
  o.base.approach.climb_time = 3.0;
  o.base.approach.settle_time = 1.0;
  o.base.duration = 8.0;
  return o;
}

TEST(MonteCarlo, DrawsSpanTheRangesAndApplyToTheFlight) {
  const MonteCarloOptions o = Study(500);
  const std::vector<MonteCarloDraw> draws = DrawMonteCarlo(o);
  for (int f = 0; f < kMonteCarloFactors; ++f) {
    double low = 1e9, high = -1e9;
    for (const MonteCarloDraw& d : draws) {
      low = std::min(low, d[f]);
      high = std::max(high, d[f]);
    }
    const double span = o.ranges[f][1] - o.ranges[f][0];
    EXPECT_GE(low, o.ranges[f][0]) << MonteCarloFactorName(f);
    EXPECT_LE(high, o.ranges[f][1]) << MonteCarloFactorName(f);
    EXPECT_LT(low, o.ranges[f][0] + 0.05 * span) << MonteCarloFactorName(f);
    EXPECT_GT(high, o.ranges[f][1] - 0.05 * span) << MonteCarloFactorName(f);
  }
  // The ratio has a stream of its own: the other factors are the seed's
  // first uniform numbers in order, as before it was drawn.
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int d = 0; d < 3; ++d) {
    for (int f = 0; f < kNmpcAlphaRatio; ++f) {
      EXPECT_DOUBLE_EQ(draws[d][f], o.ranges[f][0] + (o.ranges[f][1] - o.ranges[f][0]) * unit(rng));
    }
  }
  const SimulationOptions s = ApplyDraw(o.base, draws[0], 7, ControllerKind::kPid);
  EXPECT_EQ(s.controller, ControllerKind::kPid);
  EXPECT_EQ(s.nmpc_force, NmpcForcePrediction::kConstant);
  EXPECT_DOUBLE_EQ(s.model_mass, o.base.plant.vehicle.mass * (1.0 + draws[0][kMassError]));
  EXPECT_DOUBLE_EQ(s.delivered_thrust_scale, 1.0 + draws[0][kThrustScaleError]);
  EXPECT_DOUBLE_EQ(s.plant.proximity.alpha, draws[0][kCeilingAlpha]);
  EXPECT_DOUBLE_EQ(s.mocap.latency, draws[0][kMocapLatency]);
  EXPECT_DOUBLE_EQ(s.mocap.drop_probability, draws[0][kMocapDrop]);
  EXPECT_DOUBLE_EQ(s.mocap.outlier_probability, draws[0][kMocapOutliers]);
  EXPECT_DOUBLE_EQ(s.plant.vehicle.motor_time_constant, draws[0][kMotorTimeConstant]);
  EXPECT_DOUBLE_EQ(s.approach.target_distance, draws[0][kTargetDistance]);
  EXPECT_EQ(s.mocap.seed, 7u);
  const MonteCarloController proximity_controller{ControllerKind::kForceNmpc,
                                                  NmpcForcePrediction::kProximity};
  const SimulationOptions proximity = ApplyDraw(o.base, draws[0], 7, proximity_controller);
  EXPECT_EQ(proximity.nmpc_force, NmpcForcePrediction::kProximity);
  EXPECT_DOUBLE_EQ(proximity.nmpc_alpha, draws[0][kCeilingAlpha] * draws[0][kNmpcAlphaRatio]);
  // Delay compensation where a force estimate is: the NMPCs, a PID given
  // an estimator, not the PID alone.
  MonteCarloOptions compensated = o;
  compensated.base.delay_compensation = true;
  EXPECT_TRUE(ApplyDraw(compensated.base, draws[0], 7, proximity_controller).delay_compensation);
  EXPECT_FALSE(ApplyDraw(compensated.base, draws[0], 7, ControllerKind::kPid).delay_compensation);
  compensated.base.force_estimator = FlightEstimator::kMhe;
  EXPECT_TRUE(ApplyDraw(compensated.base, draws[0], 7, ControllerKind::kPid).delay_compensation);
  std::string why;
  EXPECT_TRUE(ApplyDraw(compensated.base, draws[0], 7, ControllerKind::kPid).IsValid(&why)) << why;
  std::string error;
  MonteCarloOptions bad = o;
  bad.ranges[kMocapDrop] = {0.0, 1.0};
  EXPECT_FALSE(bad.IsValid(&error));
  // The study is valid as its draws fly: the PID without an estimator flies
  // uncompensated, it is not an error.
  compensated.base.force_estimator = o.base.force_estimator;
  EXPECT_TRUE(compensated.IsValid(&error)) << error;
}

TEST(MonteCarloController, NamesTheNmpcsWithTheirPrediction) {
  const MonteCarloController c = ParseMonteCarloController("force-nmpc-proximity");
  EXPECT_EQ(c.kind, ControllerKind::kForceNmpc);
  EXPECT_EQ(c.force, NmpcForcePrediction::kProximity);
  EXPECT_EQ(MonteCarloControllerName(c), "force-nmpc-proximity");
  EXPECT_EQ(ParseMonteCarloController("pid"), MonteCarloController(ControllerKind::kPid));
  EXPECT_EQ(MonteCarloControllerNames(),
            (std::vector<std::string>{"pid", "nmpc", "nmpc-proximity", "force-nmpc",
                                      "force-nmpc-proximity"}));
  try {
    ParseMonteCarloController("pid-proximity");
    ADD_FAILURE() << "the PID has no NMPC to predict with";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown controller 'pid-proximity' (expected pid, nmpc,"),
              std::string::npos)
        << e.what();
  }
}

// A few flights on two threads (what the sanitizer build runs; the study
// below is 10 times slower there).
TEST(MonteCarlo, AFewFlightsOnTwoThreads) {
  MonteCarloOptions o = Study(2);
  o.threads = 2;
  o.controllers.push_back({ControllerKind::kForceNmpc, NmpcForcePrediction::kProximity});
  const MonteCarloResult result = RunMonteCarlo(o);
  ASSERT_EQ(result.flights.size(), 6u);
  for (const MonteCarloFlight& f : result.flights) {
    EXPECT_TRUE(f.error.empty()) << f.error;
    EXPECT_EQ(f.nan_count, 0);
    EXPECT_GT(f.summary.mocap_frames, 0);
  }
  EXPECT_EQ(result.flights[0].controller, ControllerKind::kPid);
  EXPECT_EQ(result.flights[1].controller, ControllerKind::kForceNmpc);
  EXPECT_EQ(result.flights[2].controller.force, NmpcForcePrediction::kProximity);
  EXPECT_EQ(result.flights[0].factors, result.flights[2].factors);
}

// The log of a flight that fails is kept and written for inspection; a
// flight that holds leaves none.
TEST(MonteCarlo, KeepsTheLogsOfTheFlightsThatFail) {
  MonteCarloOptions o = Study(1);
  o.controllers = {ControllerKind::kPid};
  o.keep_failure_logs = true;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "KeepsTheLogsOfTheFlightsThatFail";
  std::filesystem::remove_all(dir);
  for (const double distance : {0.16, 0.003}) {  // far enough to hold; close enough to stick
    o.ranges[kTargetDistance] = {distance, distance};
    const std::filesystem::path out = dir / std::to_string(distance);
    const MonteCarloStudy study = RunMonteCarloStudy(o, out.string());
    ASSERT_EQ(study.result.flights.size(), 1u);
    const MonteCarloFlight& flight = study.result.flights[0];
    const std::filesystem::path log = out / "logs" / "draw-000-pid.csv";
    if (distance > 0.1) {
      EXPECT_EQ(flight.outcome, FlightOutcome::kHolds);
      EXPECT_EQ(flight.log.num_rows(), 0u);
      EXPECT_FALSE(std::filesystem::exists(out / "logs"));
    } else {
      ASSERT_NE(flight.outcome, FlightOutcome::kHolds);
      ASSERT_GT(flight.log.num_rows(), 100u);
      const FlightLog written = ReadCsvLog(log.string());
      EXPECT_EQ(written.num_rows(), flight.log.num_rows());
      double contact = 0.0;
      for (double c : written.Column("contact")) contact = std::max(contact, c);
      EXPECT_GT(contact, 0.0);  // the failure is in the log
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(MonteCarlo, TwoHundredFlightsUnderFaults) {
  const MonteCarloOptions o = Study(100);
  const MonteCarloResult result = RunMonteCarlo(o);
  ASSERT_EQ(result.flights.size(), 200u);
  int outcomes[2][4] = {};
  for (const MonteCarloFlight& f : result.flights) {
    EXPECT_TRUE(f.error.empty()) << "draw " << f.draw << ": " << f.error;
    EXPECT_EQ(f.nan_count, 0) << "draw " << f.draw;
    ++outcomes[f.controller == ControllerKind::kPid ? 0 : 1][static_cast<int>(f.outcome)];
  }
  for (int c = 0; c < 2; ++c) {
    std::printf("%s: holds %d, touches %d, stuck %d, lost control %d of 100\n",
                c == 0 ? "pid" : "force-nmpc", outcomes[c][3], outcomes[c][2], outcomes[c][1],
                outcomes[c][0]);
  }
  // The Force-NMPC holds at least as often as the PID in every bin.
  const std::vector<MonteCarloBin> bins = BinMonteCarlo(o, result);
  for (std::size_t i = 0; i + 1 < bins.size(); i += 2) {
    const MonteCarloBin& pid = bins[i];
    const MonteCarloBin& force = bins[i + 1];
    ASSERT_EQ(pid.controller, ControllerKind::kPid);
    ASSERT_EQ(force.controller, ControllerKind::kForceNmpc);
    std::printf("%-18s %.3g..%.3g: pid %d/%d, force-nmpc %d/%d\n", MonteCarloFactorName(pid.factor),
                pid.low, pid.high, pid.holds, pid.flights, force.holds, force.flights);
    EXPECT_GE(force.holds, pid.holds) << MonteCarloFactorName(pid.factor) << " bin " << pid.bin;
  }
}

}  // namespace
}  // namespace proxima
