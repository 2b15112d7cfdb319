#ifndef PROXIMA_MODELS_STATISTICS_H_
#define PROXIMA_MODELS_STATISTICS_H_

#include <vector>

namespace proxima {

/// Median, 99th percentile and maximum of a set of samples (e.g. solve
/// times); zeros for an empty set.
struct Percentiles {
  double median = 0.0;
  double p99 = 0.0;
  double max = 0.0;
  int count = 0;
};

/// Nearest-rank percentiles of the samples (taken by value: it sorts them).
Percentiles ComputePercentiles(std::vector<double> samples);

}  // namespace proxima

#endif  // PROXIMA_MODELS_STATISTICS_H_
