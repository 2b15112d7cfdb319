#ifndef PROXIMA_DATASETS_HOVER_THROTTLE_H_
#define PROXIMA_DATASETS_HOVER_THROTTLE_H_

#include <optional>
#include <vector>

#include "proxima/datasets/flight_log.h"

namespace proxima {

/// The hover throttle a log implies, from its own flight.
struct HoverThrottleEstimate {
  double throttle = 0.0;       ///< u_hover [-]
  double airborne_time = 0.0;  ///< the flight it was estimated from [s]
  /// From the accelerometer's specific force (ax, ay, az), else from the
  /// vertical momentum.
  bool from_specific_force = false;
};

/// The throttle above which a vehicle is taken to be airborne where nothing
/// better says so: half the 99th percentile of the throttles above idle
/// (0.02), which leaves out idling on the ground however long it is (a
/// climb's throttle is some 1.3 u_hover). nullopt without such throttles.
std::optional<double> AirborneThrottle(const std::vector<double>& throttle);

/// Estimates the hover throttle u_hover of a log with `throttle`, `vz`,
/// `roll` and `pitch` (PX4's linearised thrust, F = m g u / u_hover) from
/// the vertical momentum of its airborne stretches: over each stretch,
/// g sum(u_k cos(roll) cos(pitch) dt_k) / u_hover - g sum(dt_k) = the change
/// of vz, so no mass is needed and manoeuvres average out. Airborne: a
/// throttle above AirborneThrottle, in stretches of at least 1 s without gaps over 0.25 s. nullopt
/// when under `min_airborne_time` of flight remains or the result is not in (0, 1). With the
/// accelerometer's az on the airborne rows, the specific force along the body z axis gives it
/// instead, as PX4's own hover-thrust estimator does: az = g u / u_hover on average, so u_hover =
/// g sum(u_k dt_k) / sum(az_k dt_k) (exact for any tilt, free of PX4's
/// velocity estimate; a calibrated accelerometer's 0.1 m/s^2 bias moves it
/// by 1 %). Both read the mean external force over the flight as zero.
std::optional<HoverThrottleEstimate> EstimateHoverThrottle(const FlightLog& log,
                                                           double min_airborne_time = 3.0);

}  // namespace proxima

#endif  // PROXIMA_DATASETS_HOVER_THROTTLE_H_
