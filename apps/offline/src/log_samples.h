#ifndef PROXIMA_APPS_OFFLINE_SRC_LOG_SAMPLES_H_
#define PROXIMA_APPS_OFFLINE_SRC_LOG_SAMPLES_H_

#include <cstddef>
#include <vector>

#include "proxima/datasets/flight_log.h"
#include "proxima/estimation/force_estimator.h"
#include "proxima/offline/log_estimation.h"
#include "proxima/offline/plausibility.h"

namespace proxima::internal {

/// Which limits a log row breaks (bits).
enum Implausible : unsigned char {
  kPosition = 1,
  kVelocity = 2,
  kSpecificForce = 4,
  kThrust = 8,
  kAngle = 16,
};

/// Per log row, the channels beyond the limits (bits of Implausible): the
/// thrust only where the log has `thrust` [N] (its limit in weights of
/// `mass`), the others where the log has them; absent cells are not
/// implausible.
std::vector<unsigned char> FindImplausible(const FlightLog& log, const PlausibilityLimits& limits,
                                           double mass);

/// What those flags leave out, a kind each that occurred, with the
/// estimator's action per kind or `action` for every kind when given.
std::vector<SkippedSamples> DescribeImplausible(const std::vector<unsigned char>& flags,
                                                const PlausibilityLimits& limits,
                                                const char* action = nullptr);

/// The rows of a v1.1 log an estimator running at `rate` sees, as samples:
/// position, velocity and the specific force (ax, ay, az) where their cells
/// are present and plausible, the inputs on every row, the thrust unreliable
/// where the throttle is saturated (>= kSaturatedThrottle) or the thrust
/// implausible; rows with an implausible attitude are left out.
class LogSamples {
 public:
  /// Rows: the first at or after each tick of a grid at `rate` (every row
  /// for 0), and every row with a fresh position or velocity (multi-rate
  /// logs keep all of those). `mass` scales the thrust limit. With
  /// IntervalInput::kMean a sample's inputs are the mean of its own and the
  /// next kept row's (no further than `max_gap` [s], both plausible).
  /// Throws std::invalid_argument if an input is missing on a row.
  LogSamples(const FlightLog& log, double rate, const PlausibilityLimits& limits, double mass,
             IntervalInput interval_input, double max_gap);

  const std::vector<std::size_t>& rows() const { return rows_; }
  FlightSample At(std::size_t row) const;
  /// Some rows lack position or velocity (a multi-rate log).
  bool multi_rate() const { return multi_rate_; }
  /// How often each channel is fresh in the kept rows.
  ChannelRates rates() const;
  bool has_specific_force() const { return specific_force_[0] != nullptr; }
  /// What the limits left out, a kind each (only kinds that occurred).
  std::vector<SkippedSamples> skipped() const;

 private:
  bool Fresh(const std::vector<double>* const* channel, std::size_t row) const;

  const std::vector<double>* time_;
  const std::vector<double>* position_[3];
  const std::vector<double>* velocity_[3];
  const std::vector<double>* specific_force_[3] = {nullptr, nullptr, nullptr};
  const std::vector<double>* inputs_[4];  // thrust, roll, pitch, yaw
  const std::vector<double>* throttle_ = nullptr;
  PlausibilityLimits limits_;
  bool multi_rate_ = false;
  std::vector<unsigned char> implausible_;  // per log row
  std::vector<std::size_t> rows_;
  std::vector<std::size_t> next_;  // per log row: the next kept row to average with, or itself
};

}  // namespace proxima::internal

#endif  // PROXIMA_APPS_OFFLINE_SRC_LOG_SAMPLES_H_
