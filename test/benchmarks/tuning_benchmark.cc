// Tuning the noise model of a 10-minute 100 Hz log (60 000 samples; the
// likelihood uses 15 000 of them in chunks spread over the log, the
// innovation check all): every force model fitted (in parallel threads) and
// the chosen one's uncertainty, or the random walk alone; and with the rotor
// drag fitted after the model (as `estimate --drag auto`). Google Benchmark's
// repetitions give the median and spread.
#include <cmath>

#include <benchmark/benchmark.h>

#include "proxima/closed_loop/simulation.h"
#include "proxima/offline/log_tuning.h"

namespace proxima {
namespace {

const FlightLog& TenMinuteLog() {
  static const FlightLog log = [] {
    SimulationOptions o;
    o.plant.proximity.ceiling_model = CeilingModel::kNone;
    o.plant.proximity.ground_effect = false;
    o.duration = 600.0;
    o.mocap.position_noise = 5e-4;
    // A gusty disturbance, so that the force's levels are identifiable.
    o.plant.disturbance = [](double t) {
      return Eigen::Vector3d(0.8 * std::sin(2 * M_PI * 0.3 * t), 0.5 * std::sin(0.7 * t + 1.0),
                             0.3 * std::sin(1.9 * t));
    };
    return Simulate(o).log;
  }();
  return log;
}

void BM_TuneTenMinuteLog(benchmark::State& state) {
  const FlightLog& log = TenMinuteLog();
  LogTuningOptions o;
  o.mass = 1.4;
  if (state.range(0) == 0) o.tuning.force_models = {ForceModel::kRandomWalk};
  o.tuning.fit_drag = state.range(1) != 0;
  int evaluations = 0;
  for (auto _ : state) {
    const LogTuningResult r = TuneEstimator(log, o);
    evaluations = r.tuning.evaluations;
    benchmark::DoNotOptimize(r.tuning.levels.sigma.data());
  }
  state.counters["samples"] = static_cast<double>(log.num_rows());
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_TuneTenMinuteLog)
    ->ArgNames({"all_models", "fit_drag"})
    ->Args({1, 0})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace proxima

BENCHMARK_MAIN();
