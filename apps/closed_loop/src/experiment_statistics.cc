// Statistics of the ceiling experiment over its seeds.
#include <algorithm>
#include <cmath>

#include "proxima/closed_loop/ceiling_experiment.h"

namespace proxima {
namespace {

// Pooled mean and standard deviation of groups of equal size given by their
// means and standard deviations: total variance = mean within-group
// variance + variance of the group means.
void Pool(const std::vector<double>& means, const std::vector<double>& stds, double* mean,
          double* std) {
  const double n = static_cast<double>(means.size());
  double sum = 0.0;
  for (double m : means) sum += m;
  *mean = sum / n;
  double variance = 0.0;
  for (std::size_t i = 0; i < means.size(); ++i) {
    variance += stds[i] * stds[i] + (means[i] - *mean) * (means[i] - *mean);
  }
  *std = std::sqrt(variance / n);
}

// Median of the runs' medians; the worst p99 and max.
Percentiles CombineTimes(const std::vector<Percentiles>& runs) {
  std::vector<double> medians;
  Percentiles combined;
  for (const Percentiles& p : runs) {
    if (p.count == 0) continue;
    medians.push_back(p.median);
    combined.p99 = std::max(combined.p99, p.p99);
    combined.max = std::max(combined.max, p.max);
    combined.count += p.count;
  }
  combined.median = ComputePercentiles(medians).median;
  return combined;
}

bool SameSetting(const ExperimentAggregate& a, const ExperimentRunKey& key) {
  return a.variant == key.variant && a.controller == key.controller && a.distance == key.distance;
}

}  // namespace

std::vector<ExperimentAggregate> AggregateExperimentRuns(const std::vector<ExperimentRun>& runs) {
  std::vector<ExperimentAggregate> aggregates;
  for (const ExperimentRun& run : runs) {
    if (run.key.is_reference()) continue;
    const bool seen =
        std::any_of(aggregates.begin(), aggregates.end(),
                    [&run](const ExperimentAggregate& a) { return SameSetting(a, run.key); });
    if (seen) continue;
    ExperimentAggregate a;
    a.variant = run.key.variant;
    a.controller = run.key.controller;
    a.distance = run.key.distance;
    std::vector<double> position_means, position_stds, distance_means, distance_stds;
    std::vector<Percentiles> nmpc_times, mhe_times;
    for (const ExperimentRun& r : runs) {
      if (r.key.is_reference() || !SameSetting(a, r.key)) continue;
      const SimulationSummary& s = r.summary;
      ++a.runs;
      position_means.push_back(s.mean_position_error);
      position_stds.push_back(s.std_position_error);
      distance_means.push_back(s.mean_distance_error);
      distance_stds.push_back(s.std_distance_error);
      a.mean_contact_time += s.contact_time;
      if (s.ended_stuck) ++a.stuck_runs;
      if (s.lost_control) ++a.lost_control_runs;
      a.mean_power += s.mean_hold_power;
      a.mean_current += s.mean_hold_current;
      a.mean_power_change += r.power_change;
      a.mean_current_change += r.current_change;
      nmpc_times.push_back(s.nmpc_time);
      mhe_times.push_back(s.mhe_time);
      a.controller_fallbacks += s.controller_fallbacks;
    }
    Pool(position_means, position_stds, &a.mean_position_error, &a.std_position_error);
    Pool(distance_means, distance_stds, &a.mean_distance_error, &a.std_distance_error);
    a.mean_contact_time /= a.runs;
    a.mean_power /= a.runs;
    a.mean_current /= a.runs;
    a.mean_power_change /= a.runs;
    a.mean_current_change /= a.runs;
    a.nmpc_time = CombineTimes(nmpc_times);
    a.mhe_time = CombineTimes(mhe_times);
    aggregates.push_back(a);
  }
  return aggregates;
}

}  // namespace proxima
