#ifndef PROXIMA_OFFLINE_PLAUSIBILITY_H_
#define PROXIMA_OFFLINE_PLAUSIBILITY_H_

#include <cstddef>
#include <string>
#include <vector>

namespace proxima {

/// Values far outside physics that a log's reader lets through (they are
/// finite numbers) but no vehicle flies. A sample beyond a limit is flagged
/// as an outlier and skipped, and counted: the position, velocity or
/// specific-force channel beyond its limit is left out of that sample; a
/// thrust beyond its limit is left to the model (as a saturated throttle);
/// an attitude beyond its limit drops the sample (the estimator needs it).
struct PlausibilityLimits {
  double position = 1e4;              ///< |x|, |y|, |z| [m]
  double velocity = 1e3;              ///< |vx|, |vy|, |vz| [m/s]
  double thrust_in_weights = 100.0;   ///< thrust in [0, this times m g] [-]
  double angle = 12.566370614359172;  ///< |roll|, |pitch|, |yaw|: 4 pi [rad]
  double specific_force = 1e3;        ///< |ax|, |ay|, |az|: some 100 g [m/s^2]

  /// Every limit > 0; else false with the rule in *error.
  bool IsValid(std::string* error) const;
};

/// Samples of a log left out, of one kind.
struct SkippedSamples {
  std::string what;               ///< e.g. "an implausible position (|x|, |y| or |z| > 10000 m)"
  std::string action;             ///< "position skipped", "thrust left to the model", ...
  std::vector<std::size_t> rows;  ///< data rows, 1-based, increasing
};

/// "3 samples with an implausible position (...): position skipped, data
/// rows 121-123": one line per kind, at most `ranges` row ranges listed.
std::string DescribeSkipped(const SkippedSamples& skipped, std::size_t ranges = 6);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_PLAUSIBILITY_H_
