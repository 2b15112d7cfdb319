// Cost of the NMPC's real-time iteration on the paper's problem (N = 40,
// 10 ms, GL4 with 2 steps): the whole step (preparation + feedback), the
// feedback phase alone, and its parts. Manual timing per step; Google
// Benchmark's repetitions give the median and spread.
#include <algorithm>
#include <chrono>
#include <optional>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "percentiles.h"
#include "proxima/control/ceiling_prediction.h"
#include "proxima/control/nonlinear_mpc.h"
#include "proxima/control/structured_qp.h"
#include "proxima/models/constants.h"
#include "proxima/models/rotor_drag.h"

namespace proxima {
namespace {

using State = NonlinearMpc::State;

// A hover 1 cm below the ceiling with the force estimate changing a little
// every step, and the state wandering as a real one does.
struct Scenario {
  NonlinearMpc mpc;
  State x = State::Zero();
  int k = 0;
  explicit Scenario(const NmpcOptions& options = NmpcOptions(),
                    const std::optional<CeilingKnowledge>& ceiling = std::nullopt,
                    const RotorDrag& drag = {})
      : mpc(options, 1.4, drag) {
    mpc.SetCeiling(ceiling);
    State reference = State::Zero();
    reference[2] = 2.37;
    x[2] = 2.37;
    mpc.SetSetpoint(reference, 0.0);
    mpc.SetForce(Eigen::Vector3d(0.0, 0.0, 1.2));
    mpc.Feedback(x);
    mpc.Preparation();
  }
  void Perturb() {
    ++k;
    x[0] = 1e-3 * std::sin(0.3 * k);
    x[2] = 2.37 + 1e-3 * std::cos(0.2 * k);
    x[5] = 5e-3 * std::sin(0.5 * k);
    mpc.SetForce(Eigen::Vector3d(0.0, 0.0, 1.2 + 0.01 * std::sin(0.1 * k)));
  }
};

double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Times `timed` after `untimed` once per benchmark iteration; the
// iterations' percentiles become counters (median_us, p99_us, max_us).
template <class Untimed, class Timed>
void TimePhase(benchmark::State& state, Untimed untimed, Timed timed) {
  std::vector<double> times;
  for (auto _ : state) {
    untimed();
    const auto start = std::chrono::steady_clock::now();
    timed();
    times.push_back(Since(start));
    state.SetIterationTime(times.back());
  }
  ReportPercentiles(state, std::move(times), 1e6, "us");
}

// Times the whole step (preparation + feedback) of a scenario.
void TimeRtiStep(benchmark::State& state, Scenario* s) {
  TimePhase(
      state, [&] { s->Perturb(); },
      [&] {
        s->mpc.Preparation();
        benchmark::DoNotOptimize(s->mpc.Feedback(s->x).input.data());
      });
}

// The settings of the benchmarks that time one phase by hand (TimePhase):
// microseconds, five repetitions reported as their aggregates.
void PhaseTimed(benchmark::internal::Benchmark* b) {
  b->UseManualTime()->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
}

void BM_NmpcRtiStep(benchmark::State& state) {
  Scenario s;
  TimeRtiStep(state, &s);
}
BENCHMARK(BM_NmpcRtiStep)->Apply(PhaseTimed);

// The ceiling the proximity-aware scenarios know: the plant's default
// momentum model 1 cm above the hover.
CeilingKnowledge CeilingAboveHover() {
  CeilingKnowledge ceiling;
  ceiling.height = 2.38;
  return ceiling;
}

// The same step with the proximity-aware prediction (CeilingIntervalDynamics).
void BM_NmpcRtiStepProximity(benchmark::State& state) {
  Scenario s(NmpcOptions(), CeilingAboveHover());
  TimeRtiStep(state, &s);
}
BENCHMARK(BM_NmpcRtiStepProximity)->Apply(PhaseTimed);

// The same step with a rotor drag in the model (its state Jacobian turns
// with the attitude; GL4's matrices are shared in the body frame).
void BM_NmpcRtiStepRotorDrag(benchmark::State& state) {
  Scenario s(NmpcOptions(), std::nullopt, RotorDrag{0.25, 0.1});
  TimeRtiStep(state, &s);
}
BENCHMARK(BM_NmpcRtiStepRotorDrag)->Apply(PhaseTimed);

void BM_NmpcPreparation(benchmark::State& state) {
  Scenario s;
  TimePhase(
      state,
      [&] {
        s.mpc.Feedback(s.x);
        s.Perturb();
      },
      [&] { s.mpc.Preparation(); });
}
BENCHMARK(BM_NmpcPreparation)->Apply(PhaseTimed);

void BM_NmpcFeedback(benchmark::State& state) {
  Scenario s;
  TimePhase(
      state,
      [&] {
        s.Perturb();
        s.mpc.Preparation();
      },
      [&] { benchmark::DoNotOptimize(s.mpc.Feedback(s.x).input.data()); });
}
BENCHMARK(BM_NmpcFeedback)->Apply(PhaseTimed);

// Times the feedback of a scenario where a bound binds (the interior point
// runs).
void TimeBoundFeedback(benchmark::State& state, Scenario* s) {
  TimePhase(
      state,
      [&] {
        s->Perturb();
        s->mpc.Preparation();
      },
      [&] {
        if (!s->mpc.Feedback(s->x).constraints_active)
          state.SkipWithError("bounds were not active");
      });
}

// The feedback when an input bound binds: a set-point far above (free
// air) or, under the ceiling, far below, the thrust on its bound.
void FeedbackConstrained(benchmark::State& state, const std::optional<CeilingKnowledge>& ceiling) {
  Scenario s(NmpcOptions(), ceiling);
  State far = State::Zero();
  far[2] = ceiling ? 0.37 : 4.0;
  s.mpc.SetSetpoint(far, 0.0);
  TimeBoundFeedback(state, &s);
}
void BM_NmpcFeedbackConstrained(benchmark::State& state) {
  FeedbackConstrained(state, std::nullopt);
}
BENCHMARK(BM_NmpcFeedbackConstrained)->Apply(PhaseTimed);
void BM_NmpcFeedbackConstrainedProximity(benchmark::State& state) {
  FeedbackConstrained(state, CeilingAboveHover());
}
BENCHMARK(BM_NmpcFeedbackConstrainedProximity)->Apply(PhaseTimed);

// The feedback at the hover when a soft upper bound on the height binds
// (the set-point lies 1 cm above it).
void BM_NmpcFeedbackSoftStateBound(benchmark::State& state) {
  NmpcOptions options;
  options.state_upper[2] = 2.36;
  Scenario s(options);
  TimeBoundFeedback(state, &s);
}
BENCHMARK(BM_NmpcFeedbackSoftStateBound)->Apply(PhaseTimed);

// The feedback in a closed loop that holds the soft height bound (the
// set-point 1 cm above it): the state is the plan's own next state with a
// small disturbance (0.1 mm, 1 mm/s per step), as where the controller
// keeps its clearance, instead of the scenario's state 1 cm past the bound.
void FeedbackSoftStateBoundClosedLoop(benchmark::State& state,
                                      const std::optional<CeilingKnowledge>& ceiling) {
  NmpcOptions options;
  options.state_upper[2] = 2.36;
  Scenario s(options, ceiling);
  auto advance = [&s] {
    ++s.k;
    s.x = s.mpc.PredictedState(1);
    s.x[2] += 1e-4 * std::sin(0.3 * s.k);
    s.x[5] += 1e-3 * std::cos(0.2 * s.k);
    s.mpc.Preparation();
  };
  for (int settle = 0; settle < 300; ++settle) {  // 3 s onto the bound
    advance();
    s.mpc.Feedback(s.x);
  }
  // The disturbance lifts the plan off the bound now and then: the share of
  // feedbacks with it binding is reported (active_share).
  int active = 0, feedbacks = 0;
  TimePhase(state, advance, [&] {
    active += s.mpc.Feedback(s.x).constraints_active;
    ++feedbacks;
  });
  state.counters["active_share"] = static_cast<double>(active) / std::max(feedbacks, 1);
}
void BM_NmpcFeedbackSoftStateBoundClosedLoop(benchmark::State& state) {
  FeedbackSoftStateBoundClosedLoop(state, std::nullopt);
}
BENCHMARK(BM_NmpcFeedbackSoftStateBoundClosedLoop)->Apply(PhaseTimed);
// The same 2 cm below the ceiling the proximity prediction knows.
void BM_NmpcFeedbackSoftStateBoundClosedLoopProximity(benchmark::State& state) {
  FeedbackSoftStateBoundClosedLoop(state, CeilingAboveHover());
}
BENCHMARK(BM_NmpcFeedbackSoftStateBoundClosedLoopProximity)->Apply(PhaseTimed);

// Parts of the preparation: one interval's GL4 sensitivities (shared:1 with
// the interval cache the horizon's intervals share, as the NMPC's; 0 alone;
// drag:1 with a rotor drag, the cache then the body frame's), and the
// Riccati factorisation of the whole horizon.
void BM_Gl4Sensitivities(benchmark::State& state) {
  const DiscreteDynamics<ForceParameterizedModel> dynamics;
  DiscreteDynamics<ForceParameterizedModel>::IntervalCache cache;
  State x = State::Zero();
  const Eigen::Vector4d u(14.0, 0.01, -0.02, 0.0);
  const double drag = state.range(1) ? 0.25 : 0.0;
  Eigen::Matrix<double, ForceParameterizedModel::kNumParameters, 1> p;
  p << 1.4, drag, 0.4 * drag, 0.0, 0.0, 1.2;
  DiscreteDynamics<ForceParameterizedModel>::Jacobians jac;
  State next;
  for (auto _ : state) {
    dynamics.LinearizeStateInput(x.data(), u.data(), p.data(), 0.01, next.data(), &jac,
                                 state.range(0) ? &cache : nullptr);
    benchmark::DoNotOptimize(jac.state.data());
  }
}
BENCHMARK(BM_Gl4Sensitivities)
    ->ArgNames({"shared", "drag"})
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

// The same under the ceiling (CeilingIntervalDynamics), 1 cm below it, with
// the shared interval cache.
void BM_Gl4SensitivitiesProximity(benchmark::State& state) {
  const DiscreteDynamics<ForceParameterizedModel> free_air;
  const CeilingIntervalDynamics dynamics(free_air, CeilingAboveHover());
  State x = State::Zero();
  x[2] = 2.37;
  const Eigen::Vector4d u(14.0, 0.01, -0.02, 0.0);
  Eigen::Matrix<double, ForceParameterizedModel::kNumParameters, 1> p;
  p << 1.4, 0.0, 0.0, 0.0, 0.0, 1.2;
  CeilingIntervalDynamics::Jacobians jac;
  CeilingIntervalDynamics::Dynamics::IntervalCache cache;
  State next;
  for (auto _ : state) {
    dynamics.LinearizeStateInput(x.data(), u.data(), p.data(), 0.01, next.data(), &jac, &cache);
    benchmark::DoNotOptimize(jac.state.data());
  }
}
BENCHMARK(BM_Gl4SensitivitiesProximity)->Unit(benchmark::kMicrosecond);

void BM_RiccatiFactorization(benchmark::State& state) {
  Scenario s;
  StructuredQpSolver<6, 4> qp(40);
  for (auto& stage : qp.stages()) {
    stage.Q = Eigen::Matrix<double, 6, 1>::Constant(10.0).asDiagonal();
    stage.B.setRandom();
  }
  qp.terminal_Q().setIdentity();
  for (auto _ : state) benchmark::DoNotOptimize(qp.PrepareUnconstrained());
}
BENCHMARK(BM_RiccatiFactorization)->Unit(benchmark::kMicrosecond);

// The machine's floor for the p99 / median ratios above: a fixed chain of
// arithmetic about as long as an RTI step, no memory, no branches that
// depend on data, timed as the steps are. Its p99 over its median is what
// interrupts and other tenants add to a step that never changes.
void BM_FixedWorkJitter(benchmark::State& state) {
  double value = 1.0;
  TimePhase(
      state, [] {},
      [&] {
        for (int i = 0; i < 4300; ++i) value = value * 0.999999 + 1e-9;
        benchmark::DoNotOptimize(value);
      });
}
BENCHMARK(BM_FixedWorkJitter)->Apply(PhaseTimed);

}  // namespace
}  // namespace proxima

BENCHMARK_MAIN();
