// Per-call percentiles of a benchmark's timed calls, as counters that the
// summary table of ./bench.sh reads (test/benchmarks/bench_table.py).
#ifndef PROXIMA_TEST_BENCHMARKS_PERCENTILES_H_
#define PROXIMA_TEST_BENCHMARKS_PERCENTILES_H_

#include <algorithm>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

namespace proxima {

/// Sets the counters median_<unit>, p99_<unit> and max_<unit> from the
/// calls' times in seconds; `per_second` converts (1e3 for ms, 1e6 for us).
inline void ReportPercentiles(benchmark::State& state, std::vector<double> seconds,
                              double per_second, const std::string& unit) {
  if (seconds.empty()) return;
  std::sort(seconds.begin(), seconds.end());
  auto at = [&](double q) {
    return per_second * seconds[static_cast<size_t>(q * (seconds.size() - 1))];
  };
  state.counters["median_" + unit] = at(0.5);
  state.counters["p99_" + unit] = at(0.99);
  state.counters["max_" + unit] = per_second * seconds.back();
}

}  // namespace proxima

#endif  // PROXIMA_TEST_BENCHMARKS_PERCENTILES_H_
