#ifndef PROXIMA_OFFLINE_LOG_TUNING_H_
#define PROXIMA_OFFLINE_LOG_TUNING_H_

#include "proxima/datasets/flight_log.h"
#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/noise_tuning.h"
#include "proxima/offline/log_estimation.h"
#include "proxima/offline/plausibility.h"

namespace proxima {

/// What TuneEstimator fits and from where.
struct LogTuningOptions {
  /// The estimator to tune: its window, bounds, solver and arrival weights
  /// are kept, its noise levels are the starting point.
  EstimatorOptions base = DefaultEstimatorOptions();
  double mass = 0.0;  ///< vehicle mass [kg], required
  RotorDrag drag;     ///< the vehicle's, in the model
  /// The estimator's rate: the samples tuned on are those the estimator
  /// will see (LogEstimationOptions::rate) [Hz].
  double rate = 0.0;
  /// As the estimator holds them (LogEstimationOptions::interval_input).
  IntervalInput interval_input = IntervalInput::kMean;
  /// Samples beyond these are left out of the fit, as the estimator leaves
  /// them out (LogEstimationOptions::limits).
  PlausibilityLimits limits;
  /// Likelihood settings (force_models: the models to choose from); its
  /// mass, drag, dt, max_gap and integrator are taken from the fields above
  /// and from `base`.
  NoiseTuningOptions tuning;
};

struct LogTuningResult {
  /// `base` with the tuned noise model (TunedEstimatorOptions), or `base`
  /// itself when the tuning failed (see tuning.status and its messages).
  EstimatorOptions options;
  NoiseTuningResult tuning;
  /// With the accelerometer: its white noise as measured in the log
  /// (SpecificForceNoise; 0 when too few consecutive samples) [m/s^2].
  double specific_force_noise = 0.0;
};

/// The accelerometer's white noise in a log's ax, ay, az: the robust spread
/// (1.4826 median absolute deviation) of the second differences of
/// consecutive fresh samples over sqrt(6), pooled over the axes (a flight's
/// own specific force changes little between samples at 100 Hz and more,
/// so vibration and sensor noise dominate); repeated values (a held sample)
/// are skipped. 0 with fewer than 50 differences. TuneEstimator uses at
/// least kMinSpecificForceNoise: PX4 low-passes its accelerometer
/// (IMU_ACCEL_CUTOFF, 30 Hz by default), which hides white noise from
/// differences at 250 Hz while the samples stay correlated.
double SpecificForceNoise(const FlightLog& log);

/// The floor of SpecificForceNoise [m/s^2].
inline constexpr double kMinSpecificForceNoise = 0.1;

/// The noise model of the translational estimators fitted to a v1 log
/// (columns t, x..yaw, thrust) by maximum likelihood (TuneNoiseLevels), on
/// the samples with position and velocity (a multi-rate log's position
/// rate). With the accelerometer in `base`, the paper's model is tuned
/// (random-walk force) and the accelerometer's white noise is the log's
/// (SpecificForceNoise), its bias levels `base`'s. A set-point thrust
/// (the log's `# thrust_source: setpoint`) has its noise held at its floor
/// (NoiseTuningOptions::held_levels), with a note saying so.
/// Throws std::invalid_argument for invalid options.
LogTuningResult TuneEstimator(const FlightLog& log, const LogTuningOptions& options);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_LOG_TUNING_H_
