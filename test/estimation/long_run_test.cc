// The MHE over a long log with gaps and resets keeps its memory flat and its
// step time steady. PROXIMA_LONG_RUN_MINUTES sets the log's length (3, the
// least, in the suite; ./bench.sh runs 60).
#include <malloc.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "proxima/estimation/force_estimator.h"
#include "proxima/models/constants.h"

namespace proxima {
namespace {

constexpr double kMass = 1.4;
constexpr double kRate = 100.0;

double Minutes() {
  const char* text = std::getenv("PROXIMA_LONG_RUN_MINUTES");
  const double minutes = text ? std::atof(text) : 3.0;
  return minutes >= 3.0 ? minutes : 3.0;
}

// Heap in use: the arena's blocks and the large blocks mapped apart.
std::size_t HeapInUse() {
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;
}

// The thread's CPU time [s]: what a step costs, whatever else the shared
// machine runs meanwhile (wall time on a busy machine rises with the load).
double ThreadCpuTime() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The fastest tenth's bound of a minute's step times: the thread's CPU time
// still rises when other processes share the core's caches, and that
// interference adds time to some steps, never takes it away, while a step
// that grows with the run's length moves every quantile.
double FastTenth(std::vector<double> values) {
  const auto tenth = values.begin() + static_cast<long>(values.size() / 10);
  std::nth_element(values.begin(), tenth, values.end());
  return *tenth;
}

TEST(LongRun, MheMemoryFlatAndStepTimeSteady) {
  const double minutes = Minutes();
  EstimatorOptions options = DefaultEstimatorOptions(kMass);
  options.compute_covariance = true;
  const std::unique_ptr<ForceEstimator> mhe =
      MakeForceEstimator(EstimatorKind::kMhe, options, kMass);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  // A hover with a slow sinusoidal force; every 50 s a 1 s gap (a reset),
  // every 130 s the clock steps back (a reset), 2 % of samples dropped.
  const long steps = static_cast<long>(minutes * 60.0 * kRate);
  std::vector<double> minute_times;  // step CPU times of the current minute
  double first_minute_fast = 0.0, last_minute_fast = 0.0;
  std::size_t memory_after_first_minute = 0;
  int resets = 0, failures = 0;
  double time = 0.0;
  for (long k = 0; k < steps; ++k) {
    time += 1.0 / kRate;
    if (k > 0 && k % static_cast<long>(50 * kRate) == 0) time += 1.0;
    if (k > 0 && k % static_cast<long>(130 * kRate) == 0) time -= 0.5;
    if (noise(rng) > 2.05) continue;  // ~2 % dropped
    const double force = 0.5 * std::sin(0.3 * time);
    FlightSample s;
    s.position = Eigen::Vector3d(0.002 * noise(rng), 0.002 * noise(rng), 1.0 + 0.002 * noise(rng));
    s.velocity = Eigen::Vector3d(0.02 * noise(rng), 0.02 * noise(rng), 0.02 * noise(rng));
    s.thrust = kMass * kGravity - force;
    const double start = ThreadCpuTime();
    const EstimatorSummary e = mhe->Update(time, s);
    minute_times.push_back(ThreadCpuTime() - start);
    resets += e.status == EstimatorStatus::kReset;
    failures += e.status == EstimatorStatus::kSolverFailure;
    ASSERT_TRUE(e.state.allFinite()) << "t = " << time;
    if ((k + 1) % static_cast<long>(60 * kRate) == 0) {  // a minute's end
      const long minute = (k + 1) / static_cast<long>(60 * kRate);
      if (minute == 1) {
        first_minute_fast = FastTenth(minute_times);
        memory_after_first_minute = HeapInUse();
      }
      last_minute_fast = FastTenth(minute_times);
      minute_times.clear();
    }
  }
  const std::size_t memory_at_end = HeapInUse();
  const double growth = static_cast<double>(memory_at_end) - memory_after_first_minute;
  std::printf(
      "%.0f min at %.0f Hz: %d resets, %d solver failures; heap in use %+.1f kB after "
      "the first minute; the fastest tenth of steps under %.3f ms of CPU in the first minute, "
      "%.3f ms in the last\n",
      minutes, kRate, resets, failures, growth / 1024.0, 1e3 * first_minute_fast,
      1e3 * last_minute_fast);
  EXPECT_GE(resets, static_cast<int>(minutes * 60.0 / 50.0));
  EXPECT_EQ(failures, 0);
  EXPECT_LT(growth, 64.0 * 1024.0);  // flat: no per-step or per-reset leak
  EXPECT_LT(last_minute_fast, 1.5 * first_minute_fast);
}

}  // namespace
}  // namespace proxima
