// Per-step cost of the estimators on the paper's problem (N = 40, 9 states
// + 4 inputs per node, GL4 with 2 steps) over a simulated ceiling flight.
// Reports median, p99 and max per update (Google Benchmark's repetitions
// and percentile counters).
#include <chrono>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "percentiles.h"
#include "proxima/closed_loop/simulation.h"
#include "proxima/estimation/ekf_observer.h"
#include "proxima/estimation/moving_horizon_estimator.h"
#include "proxima/models/integrators.h"
#include "proxima/models/translational_model.h"

namespace proxima {
namespace {

const FlightLog& Flight() {
  static const FlightLog log = [] {
    SimulationOptions o;
    o.approach.target_distance = 0.06;
    o.duration = 14.0;
    return Simulate(o).log;
  }();
  return log;
}

// The flight's samples as the estimator's measurement vectors (for the
// accelerometer model, with the specific force thrust / m along body z).
template <class Estimator>
std::vector<std::pair<double, typename Estimator::Measurement>> Samples() {
  const FlightLog& log = Flight();
  const char* columns[] = {"x", "y", "z", "vx", "vy", "vz", "thrust", "roll", "pitch", "yaw"};
  constexpr int no = Estimator::kNo;
  std::vector<std::pair<double, typename Estimator::Measurement>> samples;
  for (size_t r = 0; r < log.num_rows(); ++r) {
    typename Estimator::Measurement y = Estimator::Measurement::Zero();
    for (int i = 0; i < 6; ++i) y[i] = log.Column(columns[i])[r];
    for (int i = 0; i < 4; ++i) y[no + i] = log.Column(columns[6 + i])[r];
    if (no > 6) y[8] = y[no] / 1.4;
    samples.push_back({log.Column("t")[r], y});
  }
  return samples;
}

// Times each update after the window has filled; reports percentiles. With
// `position_every` > 1, position and velocity are present on one sample in
// that many (a multi-rate log). `drag`: the rotor drag in the model.
template <class Estimator>
void RunUpdates(benchmark::State& state, const EstimatorOptions& options, int position_every = 1,
                const RotorDrag& drag = {}) {
  const auto samples = Samples<Estimator>();
  const Eigen::VectorXd p = EstimatorParameters(1.4, drag);
  std::vector<double> times;
  for (auto _ : state) {
    Estimator estimator(options, p);
    for (size_t k = 0; k < samples.size(); ++k) {
      const auto start = std::chrono::steady_clock::now();
      typename Estimator::MeasurementMask mask = Estimator::MeasurementMask::Constant(true);
      mask.template head<6>().setConstant(k % position_every == 0);
      const EstimatorSummary s = estimator.Update(samples[k].first, samples[k].second, mask);
      const double dt =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      benchmark::DoNotOptimize(s.state.data());
      if (k >= static_cast<size_t>(options.window)) times.push_back(dt);
    }
  }
  ReportPercentiles(state, std::move(times), 1e3, "ms");
}

EstimatorOptions Options(int iterations, bool covariance, IntegratorKind integrator,
                         WindowSolver solver = WindowSolver::kGaussNewton) {
  EstimatorOptions o = DefaultEstimatorOptions();
  o.max_iterations = iterations;
  o.compute_covariance = covariance;
  o.integrator = integrator;
  o.solver = solver;
  return o;
}

// solver 0: Gauss-Newton on the block-tridiagonal normal equations (the
// default); 1: ceres::Solve on the same problem.
void BM_MheRealTime(benchmark::State& state) {
  RunUpdates<MovingHorizonEstimator>(
      state, Options(static_cast<int>(state.range(0)), state.range(1) != 0,
                     IntegratorKind::kGaussLegendre4,
                     state.range(2) == 0 ? WindowSolver::kGaussNewton : WindowSolver::kCeres));
}
BENCHMARK(BM_MheRealTime)
    ->ArgNames({"iterations", "covariance", "ceres"})
    ->Args({1, 0, 0})
    ->Args({1, 1, 0})
    ->Args({2, 0, 0})
    ->Args({2, 1, 0})
    ->Args({10, 0, 0})
    ->Args({1, 0, 1})
    ->Args({2, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The real-time MHE without (0) and with (1) a rotor drag in its model.
void BM_MheRotorDrag(benchmark::State& state) {
  const RotorDrag drag = state.range(0) ? RotorDrag{0.25, 0.1} : RotorDrag{};
  RunUpdates<MovingHorizonEstimator>(state, Options(1, false, IntegratorKind::kGaussLegendre4), 1,
                                     drag);
}
BENCHMARK(BM_MheRotorDrag)
    ->ArgNames({"drag"})
    ->Args({0})
    ->Args({1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The real-time MHE with each force model: 0 random walk (9 states, the
// paper's), 1 force rate (12 states), 2 Gauss-Markov.
void BM_MheForceModel(benchmark::State& state) {
  const ForceModel model = static_cast<ForceModel>(state.range(0));
  const EstimatorOptions o =
      WithForceModel(Options(1, true, IntegratorKind::kGaussLegendre4), model);
  if (model == ForceModel::kForceRate) {
    RunUpdates<BasicMovingHorizonEstimator<ForceRateModel>>(state, o);
  } else if (model == ForceModel::kGaussMarkov) {
    RunUpdates<BasicMovingHorizonEstimator<GaussMarkovForceModel>>(state, o);
  } else {
    RunUpdates<MovingHorizonEstimator>(state, o);
  }
}
BENCHMARK(BM_MheForceModel)
    ->ArgNames({"model"})
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The accelerometer model (12 states, 13 measurements): position and
// velocity on every sample (1), or on one in 10 (10, as PX4 logs them).
void BM_MheAccelerometer(benchmark::State& state) {
  RunUpdates<BasicMovingHorizonEstimator<AccelerometerModel>>(
      state, WithAccelerometer(Options(1, true, IntegratorKind::kGaussLegendre4)),
      static_cast<int>(state.range(0)));
}
BENCHMARK(BM_MheAccelerometer)
    ->ArgNames({"position_every"})
    ->Arg(1)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_MheRk4(benchmark::State& state) {
  RunUpdates<MovingHorizonEstimator>(state, Options(1, false, IntegratorKind::kRk4));
}
BENCHMARK(BM_MheRk4)->Unit(benchmark::kMillisecond)->Iterations(1);

// The EKF without (0) and with (1) a rotor drag in its model.
void BM_Ekf(benchmark::State& state) {
  const RotorDrag drag = state.range(0) ? RotorDrag{0.25, 0.1} : RotorDrag{};
  RunUpdates<EkfForceObserver>(state, Options(1, true, IntegratorKind::kGaussLegendre4), 1, drag);
}
BENCHMARK(BM_Ekf)->ArgName("drag")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

// The Jacobians of one interval's discrete map (GL4, 2 steps) for the
// estimator's model: Jets over the state and input pushed through the
// integrator (automatic, with the implicit function theorem for the stages)
// against the per-step transition matrices with Jets over the inputs only
// (what the residuals use).
void BM_IntervalJacobians(benchmark::State& state) {
  const GaussLegendre4<TranslationalModel> integrator;
  const auto p = MakeModelParameters(1.4);
  double x[9] = {0.1, -0.2, 1.0, 0.3, 0.0, -0.1, 0.2, 0.0, 1.1};
  const double u[4] = {13.5, 0.02, -0.03, 0.1};
  double next[9];
  DiscreteJacobians<9, 4, 2> jacobians;
  const bool jets = state.range(0) != 0;
  for (auto _ : state) {
    if (jets) {
      using Jet = ceres::Jet<double, 13>;
      Jet xj[9], uj[4], pj[2], yj[9];
      for (int i = 0; i < 9; ++i) xj[i] = Jet(x[i], i);
      for (int i = 0; i < 4; ++i) uj[i] = Jet(u[i], 9 + i);
      for (int i = 0; i < 2; ++i) pj[i] = Jet(p[i]);
      integrator.Step(xj, uj, pj, 0.01, yj);
      benchmark::DoNotOptimize(yj[0].v.data());
    } else {
      integrator.LinearizeStateInput(x, u, p.data(), 0.01, next, &jacobians.state,
                                     &jacobians.input);
      benchmark::DoNotOptimize(jacobians.state.data());
    }
  }
}
BENCHMARK(BM_IntervalJacobians)->ArgNames({"jets"})->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace proxima

BENCHMARK_MAIN();
