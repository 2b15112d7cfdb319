#ifndef PROXIMA_OFFLINE_LOG_ESTIMATION_H_
#define PROXIMA_OFFLINE_LOG_ESTIMATION_H_

#include <functional>
#include <string>
#include <vector>

#include "proxima/datasets/flight_log.h"
#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/force_estimator.h"
#include "proxima/models/statistics.h"
#include "proxima/offline/plausibility.h"

namespace proxima {

enum class EstimationMode {
  /// Causal: the estimate a controller would have had at each sample.
  kFilter,
  /// Offline fixed-interval estimate: the MHE's residuals over long
  /// overlapping windows solved to convergence from the EKF's estimate,
  /// each sample taken from the middle of a window (so it sees as much
  /// future as past).
  kSmooth,
};

/// "filter" or "smooth"; throws std::invalid_argument.
EstimationMode ParseEstimationMode(const std::string& name);
std::string EstimationModeName(EstimationMode mode);
std::vector<std::string> EstimationModeNames();

/// The inputs (thrust, attitude) an offline estimate holds over each
/// interval between two samples.
enum class IntervalInput {
  /// The mean of the interval's two samples (angles along their shortest
  /// difference): second order in the interval. Holding the first sample's
  /// lags the thrust by half an interval, which on an aggressive flight
  /// reads as a force (m h / 2 times the acceleration's rate: at 100 Hz a
  /// figure-8's error falls from 0.95 to 0.24 N, docs/estimator.md). Each
  /// sample's input then includes the next sample's, which a filter's
  /// newest state does not depend on; not used with the accelerometer
  /// model, whose specific force is rotated by each sample's own attitude.
  kMean,
  /// The first sample's, as a real-time estimator holds it.
  kHeld,
};
/// "mean", "held"; throws std::invalid_argument.
IntervalInput ParseIntervalInput(const std::string& name);
std::string IntervalInputName(IntervalInput input);

struct LogEstimationOptions {
  EstimatorKind estimator = EstimatorKind::kMhe;
  EstimationMode mode = EstimationMode::kFilter;
  /// The estimator's options, e.g. DefaultEstimatorOptions(mass) or a
  /// tuning's (TuneEstimator); its force_model picks the model.
  EstimatorOptions estimator_options = DefaultEstimatorOptions();
  double mass = 0.0;  ///< vehicle mass [kg], required
  /// The rotor drag in the model; the output's force includes its share.
  RotorDrag drag;
  /// Estimator rate: 0 (the default) uses every sample, which offline is
  /// the most accurate; else the log is decimated to the first sample at or
  /// after each tick of this grid, and each interval keeps its own dt; a
  /// multi-rate log (rows without position or velocity) also keeps every
  /// row that has them [Hz].
  double rate = 0.0;
  /// What each interval holds (the sample's own input with the
  /// accelerometer model, whatever this says).
  IntervalInput interval_input = IntervalInput::kMean;
  /// Values beyond physics: flagged as outliers and skipped (counted in
  /// LogEstimationSummary::skipped).
  PlausibilityLimits limits;
  /// Smoothing window (nodes); samples are emitted from its middle half.
  int smoothing_window = 400;
  /// Called with the fraction done, now and then.
  std::function<void(double)> progress;

  bool IsValid(std::string* error) const;
};

/// How often each channel reached the estimator [Hz].
struct ChannelRates {
  double samples = 0.0;  ///< estimator updates
  double position = 0.0;
  double velocity = 0.0;
  double specific_force = 0.0;  ///< the accelerometer, 0 without
};

/// The log has the accelerometer's columns ax, ay, az.
bool LogHasSpecificForce(const FlightLog& log);

/// Per-run statistics.
struct LogEstimationSummary {
  int steps = 0;               ///< estimator samples
  ChannelRates rates;          ///< what the estimator actually ran at
  bool multi_rate = false;     ///< rows without position or velocity
  bool accelerometer = false;  ///< the accelerometer model ran
  /// Samples whose throttle was saturated (>= kSaturatedThrottle): their
  /// thrust was left to the model, not made a force.
  int thrust_unreliable = 0;
  /// What was left out, one kind each: values beyond the plausibility
  /// limits, and entries the estimator found not finite once weighted
  /// (EstimatorSummary::skipped_entries). Nothing else is dropped.
  std::vector<SkippedSamples> skipped;
  int resets = 0;
  /// Solves that failed or stopped at the iteration limit: per sample when
  /// filtering, per window when smoothing (each sample's status is then
  /// its window's).
  int solver_failures = 0;
  int iteration_limits = 0;
  int windows = 0;         ///< smoothing windows solved (0 when filtering)
  int on_bound = 0;        ///< samples whose newest estimate sat on a bound
  Percentiles solve_time;  ///< per solve [s]
  bool has_truth = false;
  double rms_error[3] = {0.0, 0.0, 0.0};  ///< force vs f*_true, per axis [N]
};

struct LogEstimationResult {
  /// Columns t, fx, fy, fz, sigma_fx, sigma_fy, sigma_fz, status (a code:
  /// 0 converged, 1 iteration limit, 2 reset, 3 solver failure), on_bound,
  /// x, y, z, vx, vy, vz (estimated), thrust (the thrust used, estimated
  /// where the log's was unreliable), thrust_reliable (0 where the throttle
  /// was saturated), fbx, fby, fbz (the force in the body frame, forward-
  /// left-up), with the accelerometer bx, by, bz (its bias [m/s^2]), the
  /// log's airborne column if it has one, fx_true... when the log has
  /// them, and with a rotor drag its share fx_drag, fy_drag, fz_drag (fx...
  /// and fbx... are the whole external force, drag included; sigma is the
  /// rest's). sigma is NaN where no covariance was computed (smoothing).
  /// The log's metadata are kept.
  FlightLog estimate;
  LogEstimationSummary summary;
};

/// Runs an estimator over a v1.1 log (columns t, x..yaw, thrust; ax, ay, az
/// for the accelerometer model). Throws std::invalid_argument for invalid
/// options, the accelerometer model on a log without ax, ay, az, or a row
/// without an input.
LogEstimationResult EstimateLog(const FlightLog& log, const LogEstimationOptions& options);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_LOG_ESTIMATION_H_
