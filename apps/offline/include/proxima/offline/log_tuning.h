#ifndef PROXIMA_OFFLINE_LOG_TUNING_H_
#define PROXIMA_OFFLINE_LOG_TUNING_H_

#include "proxima/datasets/flight_log.h"
#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/noise_tuning.h"

namespace proxima {

/// What TuneEstimator fits and from where.
struct LogTuningOptions {
  /// The estimator to tune: its window, bounds, solver and arrival weights
  /// are kept, its noise levels are the starting point.
  EstimatorOptions base = DefaultEstimatorOptions();
  double mass = 0.0;         ///< vehicle mass [kg], required
  double linear_drag = 0.0;  ///< [N s/m]
  /// The estimator's rate: the samples tuned on are those the estimator
  /// will see (LogEstimationOptions::rate) [Hz].
  double rate = 100.0;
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
};

/// The noise model of the translational estimators fitted to a v1 log
/// (columns t, x..yaw, thrust) by maximum likelihood (TuneNoiseLevels).
/// Throws std::invalid_argument for invalid options.
LogTuningResult TuneEstimator(const FlightLog& log, const LogTuningOptions& options);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_LOG_TUNING_H_
