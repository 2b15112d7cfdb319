#include "proxima/offline/log_tuning.h"

#include <stdexcept>
#include <vector>

#include "log_samples.h"
#include "proxima/estimation/noise_levels.h"

namespace proxima {

LogTuningResult TuneEstimator(const FlightLog& log, const LogTuningOptions& options) {
  NoiseTuningOptions tuning = options.tuning;
  tuning.mass = options.mass;
  tuning.linear_drag = options.linear_drag;
  tuning.dt = options.base.dt;
  tuning.max_gap = options.base.max_gap;
  tuning.integrator = options.base.integrator;
  tuning.integrator_steps = options.base.integrator_steps;
  std::string error;
  if (!(options.rate >= 0.0)) throw std::invalid_argument("tuning rate must be >= 0 Hz");
  if (!options.base.IsValid(EstimatorStateCount(options.base), 10, &error) ||
      !tuning.IsValid(&error)) {
    throw std::invalid_argument(error);
  }
  const internal::LogSamples samples(log, options.rate);
  std::vector<double> times;
  std::vector<TuningMeasurement> measurements;
  times.reserve(samples.rows().size());
  measurements.reserve(samples.rows().size());
  for (const std::size_t r : samples.rows()) {
    times.push_back(samples.Time(r));
    measurements.push_back(samples.At(r));
  }
  LogTuningResult result;
  result.tuning = TuneNoiseLevels(times, measurements, NoiseLevelsOf(options.base), tuning);
  result.options = result.tuning.usable() ? TunedEstimatorOptions(options.base, result.tuning)
                                          : options.base;
  return result;
}

}  // namespace proxima
