// Calibration speed: a joint fit of three 2-minute 100 Hz throttle-only
// logs (the target: under 10 s on this machine).
#include <benchmark/benchmark.h>

#include "proxima/calibration/calibration.h"
#include "proxima/closed_loop/simulation.h"

namespace proxima {
namespace {

FlightLog TwoMinuteLog(std::uint64_t seed) {
  SimulationOptions o;
  o.plant.vehicle.thrust_model = {32.0, 0.38, 0.0};
  o.log_throttle = true;
  o.plant.proximity.ceiling_model = CeilingModel::kNone;
  o.plant.ceiling_height = 4.0;
  o.approach.start_distance = 2.0;
  o.approach.target_distance = 0.5;
  o.approach.climb_time = 1.0 + 0.5 * seed;
  o.duration = 120.0;
  o.mocap.seed = seed;
  return Simulate(o).log;
}

void BM_CalibrateThreeTwoMinuteLogs(benchmark::State& state) {
  const FlightLog a = TwoMinuteLog(1), b = TwoMinuteLog(2), c = TwoMinuteLog(3);
  CalibrationOptions options;
  options[CalibrationParameter::kMaxThrust].value = 25.0;
  options[CalibrationParameter::kThrustCurve].value = 0.2;
  int evaluations = 0;
  for (auto _ : state) {
    const CalibrationResult r = Calibrate({{&a, "a"}, {&b, "b"}, {&c, "c"}}, options);
    if (!r.IsUsable()) state.SkipWithError(r.message.c_str());
    evaluations = r.evaluations;
  }
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_CalibrateThreeTwoMinuteLogs)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(false);

}  // namespace
}  // namespace proxima

BENCHMARK_MAIN();
