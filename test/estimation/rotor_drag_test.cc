// The rotor drag in the model, as `proxima estimate --drag` sets it: on a
// figure-8 under a body-frame drag (aggressive_flight.h) the tuner finds
// the plant's coefficients and the estimate of the whole external force
// is better with the drag in the model than without it; where the
// position is slow (10 Hz) and the accelerometer carries the motion
// between fixes, the fitted drag cuts the error; on flights without drag,
// fitting it changes nothing.
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "aggressive_flight.h"
#include "estimation_family.h"
#include "proxima/offline/log_file_estimation.h"

namespace proxima {
namespace {

constexpr RotorDrag kPlantDrag = {0.25, 0.1};  // [N s/m], a 0.77 kg quadrotor's

// `proxima estimate` on the log with the drag choice; the estimate's
// vector RMS error from 1 s on.
struct DragRun {
  LogFileEstimate job;
  double rmse = 0.0;
};
DragRun Estimate(const FlightLog& log, double mass, const std::string& drag,
                 AccelerometerUse accelerometer = AccelerometerUse::kAuto) {
  PreparedLog prepared;
  prepared.log = log;
  prepared.mass = mass;
  LogFileEstimationOptions o;
  o.drag = ParseDragChoice(drag);
  o.accelerometer = accelerometer;
  DragRun run{EstimatePreparedLog(prepared, "flight", o), 0.0};
  run.rmse = testing::ForceRmse(run.job.estimation->estimate);
  return run;
}

// The log with position and velocity only on every `keep`-th row (a GPS
// or a slow motion capture), with `position_noise` and `velocity_noise`
// added there.
FlightLog SlowPosition(FlightLog log, int keep, double position_noise, double velocity_noise) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const char* c : {"x", "y", "z", "vx", "vy", "vz"}) {
    std::vector<double> column = log.Column(c);
    const double sigma = c[0] == 'v' ? velocity_noise : position_noise;
    for (size_t k = 0; k < column.size(); ++k) {
      column[k] = k % keep == 0 ? column[k] + sigma * normal(rng) : nan;
    }
    log.SetColumn(c, column);
  }
  return log;
}

// The figure-8 up to 7.5 m/s and 78 deg of tilt, at 100 Hz, without its
// accelerometer (whose model holds each sample's input: IntervalInput).
TEST(RotorDrag, TheTunerFindsThePlantsCoefficientsOnAnAggressiveFlight) {
  const FlightLog log = testing::AggressiveFigureEight(100.0, 20.0, 1, &kPlantDrag);
  const DragRun with =
      Estimate(log, testing::kAggressiveFlightMass, "auto", AccelerometerUse::kOff);
  const DragRun without =
      Estimate(log, testing::kAggressiveFlightMass, "none", AccelerometerUse::kOff);
  ASSERT_TRUE(with.job.tuning && with.job.tuning->tuning.usable());
  const NoiseTuningResult& tuning = with.job.tuning->tuning;
  std::printf("fitted drag %.4f +- %.4f, %.4f +- %.4f N s/m; RMSE with %.4f N, without %.4f N\n",
              tuning.drag.horizontal, tuning.drag_sigma[0], tuning.drag.vertical,
              tuning.drag_sigma[1], with.rmse, without.rmse);
  for (const std::string& n : tuning.notes) std::printf("  note: %s\n", n.c_str());
  EXPECT_EQ(with.job.drag_origin, "the tuning");
  EXPECT_NEAR(with.job.drag.horizontal, kPlantDrag.horizontal, 0.1 * kPlantDrag.horizontal);
  EXPECT_NEAR(with.job.drag.vertical, kPlantDrag.vertical, 0.1 * kPlantDrag.vertical);
  EXPECT_LE(with.rmse, without.rmse);
  // The output is the whole force: its drag share is the model's.
  const FlightLog& e = with.job.estimation->estimate;
  ASSERT_TRUE(e.HasColumn("fx_drag"));
  EXPECT_FALSE(without.job.estimation->estimate.HasColumn("fx_drag"));
}

// Ten fixes a second (1 cm, 0.05 m/s) and the accelerometer at 100 Hz over
// 40 s: the tuner fits the drag between the fixes too, and with it the
// estimate improves; the plant's drag known does better still.
TEST(RotorDrag, WithSlowPositionTheDragCarriesTheForceBetweenFixes) {
  const FlightLog log =
      SlowPosition(testing::AggressiveFigureEight(100.0, 40.0, 1, &kPlantDrag), 10, 0.01, 0.05);
  const DragRun with = Estimate(log, testing::kAggressiveFlightMass, "auto");
  const DragRun known = Estimate(log, testing::kAggressiveFlightMass, "0.25,0.1");
  const DragRun without = Estimate(log, testing::kAggressiveFlightMass, "none");
  std::printf(
      "10 Hz position, accelerometer %s: tuned drag %.4f, %.4f N s/m; RMSE with it "
      "%.4f N, with the plant's %.4f N, without %.4f N (%.3f)\n",
      with.job.estimator_options.model.accelerometer ? "on" : "off", with.job.drag.horizontal,
      with.job.drag.vertical, with.rmse, known.rmse, without.rmse, with.rmse / without.rmse);
  EXPECT_TRUE(with.job.estimator_options.model.accelerometer);
  EXPECT_LE(with.rmse, 0.8 * without.rmse);
  EXPECT_LE(known.rmse, with.rmse);
}

// A drag of 1.6 / s per kg along the rotor plane is beyond any rotor's:
// the fit meets its search's ceiling (1 / s) and is not kept, with a note.
TEST(RotorDrag, ACoefficientBeyondAnyRotorsIsLeftOut) {
  const RotorDrag implausible = {1.2, 0.1};
  const FlightLog log = testing::AggressiveFigureEight(100.0, 20.0, 1, &implausible);
  const DragRun run = Estimate(log, testing::kAggressiveFlightMass, "auto", AccelerometerUse::kOff);
  ASSERT_TRUE(run.job.tuning && run.job.tuning->tuning.usable());
  EXPECT_EQ(run.job.drag.horizontal, 0.0);
  bool noted = false;
  for (const std::string& n : run.job.tuning->tuning.notes) {
    noted = noted || n.find("horizontal, vertical on the search's ceiling") != std::string::npos ||
            n.find("horizontal on the search's ceiling") != std::string::npos;
  }
  EXPECT_TRUE(noted);
}

// Closed-loop family flights, whose plant has no rotor drag.
TEST(RotorDrag, FittingItWhereThereIsNoneChangesNothing) {
  for (const testing::FamilyFlight& f : testing::EstimationFamily()) {
    // A climb, turbulence, and a hold stuck under a ceiling (whose measured
    // velocity is mostly noise, which a drag would fit).
    if (f.name != "f450_step" && f.name != "mid_turbulence" && f.name != "ceiling_6cm") continue;
    const FlightLog log = Simulate(testing::FlightOptions(f)).log;
    const DragRun with = Estimate(log, f.mass, "auto");
    const DragRun without = Estimate(log, f.mass, "none");
    std::printf("%-16s drag %.4f, %.4f N s/m; RMSE with %.4f N, without %.4f N\n", f.name.c_str(),
                with.job.drag.horizontal, with.job.drag.vertical, with.rmse, without.rmse);
    EXPECT_LE(with.rmse, 1.02 * without.rmse) << f.name;
    EXPECT_TRUE(with.job.drag.IsZero()) << f.name;
  }
}

}  // namespace
}  // namespace proxima
