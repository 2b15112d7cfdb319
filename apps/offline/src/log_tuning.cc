#include "proxima/offline/log_tuning.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "log_samples.h"
#include "proxima/estimation/noise_levels.h"
#include "proxima/models/statistics.h"
#include "proxima/models/string_printf.h"

namespace proxima {

LogTuningResult TuneEstimator(const FlightLog& log, const LogTuningOptions& options) {
  NoiseTuningOptions tuning = options.tuning;
  tuning.mass = options.mass;
  tuning.drag = options.drag;
  tuning.dt = options.base.dt;
  tuning.max_gap = options.base.max_gap;
  tuning.integrator = options.base.integrator;
  tuning.integrator_steps = options.base.integrator_steps;
  std::string error;
  if (!(options.rate >= 0.0)) throw std::invalid_argument("tuning rate must be >= 0 Hz");
  if (!options.base.IsValid(&error) || !tuning.IsValid(&error)) {
    throw std::invalid_argument(error);
  }
  const EstimatorOptions plain = WithoutAccelerometer(options.base);
  // With the accelerometer, its noise as the estimator will have it; the
  // likelihood's filter measures the force with it too.
  const bool accelerometer = options.base.model.accelerometer;
  std::optional<AccelerometerNoise> accelerometer_noise;
  double log_specific_force_noise = 0.0;
  if (accelerometer) {
    tuning.force_models.erase(std::remove_if(tuning.force_models.begin(), tuning.force_models.end(),
                                             [](ForceModel m) {
                                               return !EstimatorModel{m, true}.Conflict().empty();
                                             }),
                              tuning.force_models.end());
    accelerometer_noise = AccelerometerNoiseOf(options.base);
    log_specific_force_noise = SpecificForceNoise(log);
    if (log_specific_force_noise > 0.0) {
      accelerometer_noise->specific_force =
          std::max(log_specific_force_noise, kMinSpecificForceNoise);
    }
    tuning.accelerometer = accelerometer_noise;
  }
  if (!options.limits.IsValid(&error)) throw std::invalid_argument(error);
  const internal::LogSamples samples(
      log, options.rate, options.limits, options.mass,
      options.base.model.accelerometer ? IntervalInput::kHeld : options.interval_input,
      options.base.max_gap);
  const std::vector<double>& t = log.Column("t");
  std::vector<double> times;
  std::vector<TuningMeasurement> measurements;
  times.reserve(samples.rows().size());
  measurements.reserve(samples.rows().size());
  int saturated = 0;  // samples with position or velocity but no thrust to trust
  int kept = 0;       // and those kept
  const Eigen::Vector3d absent = Eigen::Vector3d::Constant(std::nan(""));
  for (const std::size_t r : samples.rows()) {
    const FlightSample s = samples.At(r);
    const bool measured = s.has_position || s.has_velocity;
    if (!s.thrust_reliable) {
      saturated += measured;
      continue;
    }
    // A multi-rate log's rows between fixes carry the inputs the filter
    // predicts with; their position or velocity is absent (NaN).
    TuningMeasurement y;
    y << (s.has_position ? s.position : absent), (s.has_velocity ? s.velocity : absent), s.thrust,
        s.attitude, (accelerometer && s.has_specific_force ? s.specific_force : absent);
    if (!std::isfinite(
            y.unaryExpr([](double v) { return std::isnan(v) ? 0.0 : v; }).squaredNorm())) {
      continue;  // would overflow: the estimator skips it too
    }
    kept += measured;
    times.push_back(t[r]);
    measurements.push_back(y);
  }
  // A set-point thrust is exact as the command it is: what the rotors did
  // otherwise (their lag, a thrust-map error) is not white noise but part
  // of the force the estimator reports, so its noise is not fitted.
  NoiseLevels start = NoiseLevelsOf(plain);
  const bool setpoint = log.thrust_source() == ThrustSource::kSetpoint;
  const double thrust_floor = DefaultNoiseTuningBounds(options.mass).lower[NoiseLevels::kThrust];
  if (setpoint) {
    start[NoiseLevels::kThrust] = thrust_floor;
    tuning.held_levels.push_back(NoiseLevels::kThrust);
  }
  LogTuningResult result;
  result.tuning = TuneNoiseLevels(times, measurements, start, tuning);
  if (saturated > 0) {
    // Where the throttle saturated, the thrust is unknown: too many such
    // samples is why a tuning fails on a log flown at full throttle.
    (result.tuning.usable() ? result.tuning.notes : result.tuning.messages)
        .push_back(StringPrintf("%d of %d samples with position or velocity left out: their "
                                "throttle was saturated (>= %.2f), so their thrust is unknown",
                                saturated, saturated + kept, kSaturatedThrottle));
  }
  if (setpoint) {
    result.tuning.notes.push_back(StringPrintf(
        "thrust is the set-point (# thrust_source: setpoint): its noise held at %.3g N, so what "
        "the rotors did otherwise (lag, thrust-map error) is part of the force",
        thrust_floor));
  }
  result.options = result.tuning.usable() ? TunedEstimatorOptions(plain, result.tuning) : plain;
  if (accelerometer) {
    result.specific_force_noise = log_specific_force_noise;
    result.options = WithAccelerometer(result.options, *accelerometer_noise);
  }
  return result;
}

double SpecificForceNoise(const FlightLog& log) {
  std::vector<double> second_differences;
  const std::vector<double>& t = log.Column("t");
  for (const char* axis : {"ax", "ay", "az"}) {
    if (!log.HasColumn(axis)) return 0.0;
    const std::vector<double>& a = log.Column(axis);
    // Consecutive fresh samples, evenly spaced within 10 %.
    std::size_t previous = a.size(), before = a.size();
    for (std::size_t r = 0; r < a.size(); ++r) {
      // A value repeated from the row before is a held sample, not a new one.
      if (!std::isfinite(a[r]) || (previous < a.size() && a[r] == a[previous])) continue;
      if (before < a.size()) {
        const double h1 = t[previous] - t[before], h2 = t[r] - t[previous];
        if (std::abs(h2 - h1) <= 0.1 * h1) {
          second_differences.push_back(a[r] - 2.0 * a[previous] + a[before]);
        }
      }
      before = previous;
      previous = r;
    }
  }
  if (second_differences.size() < 50) return 0.0;
  const double median = ComputePercentiles(second_differences).median;
  for (double& d : second_differences) d = std::abs(d - median);
  return 1.4826 * ComputePercentiles(std::move(second_differences)).median / std::sqrt(6.0);
}

}  // namespace proxima
