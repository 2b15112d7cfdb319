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

/// What EstimateHoverThrottle reads from a log.
struct HoverThrottleOptions {
  /// Less airborne flight than this: no estimate [s].
  double min_airborne_time = 3.0;
  /// The throttle map's shape f (ThrustModel::curve): thrust over T_max is
  /// (1 - f) u + f u^2. PX4's MPC_THR_HOVER lives on its linearised map, 0.
  double curve = 0.0;
  /// Rows of a log with `ceiling_distance` closer than this are left out
  /// (they end a stretch): close under a ceiling the same thrust takes less
  /// throttle [m]. 0 keeps every row.
  double min_ceiling_distance = 0.0;
};

/// Estimates the hover throttle u_hover of a log with `throttle`, `vz`,
/// `roll` and `pitch`, where the throttle map's thrust N(u) = (1 - f) u +
/// f u^2 equals the weight, from the vertical momentum of its airborne
/// stretches: over each stretch, g sum(N(u_k) cos(roll) cos(pitch) dt_k) /
/// N(u_hover) - g sum(dt_k) = the change of vz, so no mass is needed and
/// manoeuvres average out. Airborne: a throttle above AirborneThrottle, in
/// stretches of at least 1 s without gaps over 0.25 s. nullopt when under
/// `min_airborne_time` of flight remains or the result is not in (0, 1).
/// With the accelerometer's az on the airborne rows, the specific force
/// along the body z axis gives it instead, as PX4's own hover-thrust
/// estimator does: az = g N(u) / N(u_hover) on average (exact for any tilt,
/// free of PX4's velocity estimate; a calibrated accelerometer's 0.1 m/s^2
/// bias moves it by 1 %). Both read the mean external force over the flight
/// as zero.
std::optional<HoverThrottleEstimate> EstimateHoverThrottle(
    const FlightLog& log, const HoverThrottleOptions& options = {});

}  // namespace proxima

#endif  // PROXIMA_DATASETS_HOVER_THROTTLE_H_
