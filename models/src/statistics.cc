#include "proxima/models/statistics.h"

#include <algorithm>

namespace proxima {

Percentiles ComputePercentiles(std::vector<double> samples) {
  Percentiles p;
  p.count = static_cast<int>(samples.size());
  if (samples.empty()) return p;
  std::sort(samples.begin(), samples.end());
  auto at = [&](double q) {
    return samples[std::min(samples.size() - 1,
                            static_cast<size_t>(q * (samples.size() - 1) + 0.5))];
  };
  p.median = at(0.5);
  p.p99 = at(0.99);
  p.max = samples.back();
  return p;
}

}  // namespace proxima
