// The MHE over a long log with gaps and resets keeps its memory flat and its
// step time steady. PROXIMA_LONG_RUN_MINUTES sets the log's length (3, the
// least, in the suite; ./bench.sh runs 60).
#include <malloc.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <utility>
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

// The fastest tenth's bound of step times: interference from other
// processes adds time to some steps, never takes it away.
double FastTenth(std::vector<double> values) {
  const auto tenth = values.begin() + static_cast<long>(values.size() / 10);
  std::nth_element(values.begin(), tenth, values.end());
  return *tenth;
}

// A hover with a slow sinusoidal force; every 50 s a 1 s gap (a reset),
// every 130 s the clock steps back (a reset), 2 % of samples dropped.
class HoverLog {
 public:
  // The next sample, or false where the sample is dropped.
  bool Next(double* time, FlightSample* sample) {
    time_ += 1.0 / kRate;
    if (k_ > 0 && k_ % static_cast<long>(50 * kRate) == 0) time_ += 1.0;
    if (k_ > 0 && k_ % static_cast<long>(130 * kRate) == 0) time_ -= 0.5;
    ++k_;
    if (noise_(rng_) > 2.05) return false;  // ~2 % dropped
    const double force = 0.5 * std::sin(0.3 * time_);
    sample->position =
        Eigen::Vector3d(0.002 * noise_(rng_), 0.002 * noise_(rng_), 1.0 + 0.002 * noise_(rng_));
    sample->velocity =
        Eigen::Vector3d(0.02 * noise_(rng_), 0.02 * noise_(rng_), 0.02 * noise_(rng_));
    sample->thrust = kMass * kGravity - force;
    *time = time_;
    return true;
  }

 private:
  long k_ = 0;
  double time_ = 0.0;
  std::mt19937 rng_{11};
  std::normal_distribution<double> noise_{0.0, 1.0};
};

std::unique_ptr<ForceEstimator> MakeMhe() {
  EstimatorOptions options = DefaultEstimatorOptions(kMass);
  options.compute_covariance = true;
  return MakeForceEstimator(EstimatorKind::kMhe, options, kMass);
}

// Step time steady: in the last minute every step is timed against a fresh
// estimator fed the same samples from 10 s before, the two stepped in turn
// so that whatever else the shared machine runs slows both alike; a step
// that grows with the run's length shows as their ratio. The work per step
// (window size, iterations) is compared with the first minute's as counts.
TEST(LongRun, MheMemoryFlatAndStepTimeSteady) {
  const double minutes = Minutes();
  const long steps = static_cast<long>(minutes * 60.0 * kRate);
  const long minute_steps = static_cast<long>(60 * kRate);
  const long fresh_from = steps - minute_steps - static_cast<long>(10 * kRate);
  const std::unique_ptr<ForceEstimator> mhe = MakeMhe();
  std::unique_ptr<ForceEstimator> fresh;
  HoverLog log;
  std::vector<double> long_run_times, fresh_times;  // reserved: outside the heap's growth
  long_run_times.reserve(minute_steps);
  fresh_times.reserve(minute_steps);
  long first_iterations = 0, last_iterations = 0, first_updates = 0, last_updates = 0;
  int first_window = 0, last_window = 0;
  std::size_t memory_after_first_minute = 0;
  int resets = 0, failures = 0;
  for (long k = 0; k < steps; ++k) {
    double time = 0.0;
    FlightSample s;
    const bool kept = log.Next(&time, &s);
    if (k == fresh_from) fresh = MakeMhe();
    if (kept) {
      const bool timed = k >= steps - minute_steps;
      // The two in turn, each going first every other step.
      ForceEstimator* order[2] = {mhe.get(), fresh.get()};
      if (k % 2) std::swap(order[0], order[1]);
      EstimatorSummary e;
      for (ForceEstimator* estimator : order) {
        if (!estimator) continue;
        const double start = ThreadCpuTime();
        const EstimatorSummary summary = estimator->Update(time, s);
        const double elapsed = ThreadCpuTime() - start;
        if (estimator != mhe.get()) {
          if (timed) fresh_times.push_back(elapsed);
          continue;
        }
        if (timed) long_run_times.push_back(elapsed);
        e = summary;
      }
      resets += e.status == EstimatorStatus::kReset;
      failures += e.status == EstimatorStatus::kSolverFailure;
      ASSERT_TRUE(e.state.allFinite()) << "t = " << time;
      if (k < minute_steps) {
        first_iterations += e.iterations;
        ++first_updates;
        first_window = std::max(first_window, e.window_size);
      } else if (timed) {
        last_iterations += e.iterations;
        ++last_updates;
        last_window = std::max(last_window, e.window_size);
      }
    }
    if (k + 1 == minute_steps) memory_after_first_minute = HeapInUse();
  }
  fresh.reset();
  const std::size_t memory_at_end = HeapInUse();
  const double growth = static_cast<double>(memory_at_end) - memory_after_first_minute;
  const double first_mean_iterations = static_cast<double>(first_iterations) / first_updates;
  const double last_mean_iterations = static_cast<double>(last_iterations) / last_updates;
  const double long_run_fast = FastTenth(long_run_times);
  const double fresh_fast = FastTenth(fresh_times);
  std::printf(
      "%.0f min at %.0f Hz: %d resets, %d solver failures; heap in use %+.1f kB after "
      "the first minute; window %d nodes and %.2f iterations a step in the first minute, "
      "%d and %.2f in the last; the fastest tenth of the last minute's steps under %.3f ms "
      "of CPU, a fresh estimator's on the same samples %.3f ms\n",
      minutes, kRate, resets, failures, growth / 1024.0, first_window, first_mean_iterations,
      last_window, last_mean_iterations, 1e3 * long_run_fast, 1e3 * fresh_fast);
  EXPECT_GE(resets, static_cast<int>(minutes * 60.0 / 50.0));
  EXPECT_EQ(failures, 0);
  EXPECT_LT(growth, 64.0 * 1024.0);  // flat: no per-step or per-reset leak
  EXPECT_EQ(last_window, first_window);
  EXPECT_LT(last_mean_iterations, 1.2 * first_mean_iterations + 0.1);
  EXPECT_LT(long_run_fast, 1.5 * fresh_fast);
}

}  // namespace
}  // namespace proxima
