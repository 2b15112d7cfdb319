#include "proxima/closed_loop/ceiling_approach.h"

#include <algorithm>

namespace proxima {

bool CeilingApproach::IsValid(std::string* error) const {
  if (!(target_distance >= 0.0) || !(start_distance > target_distance)) {
    *error = "ceiling approach needs start_distance > target_distance >= 0, got " +
             std::to_string(start_distance) + " and " + std::to_string(target_distance);
    return false;
  }
  if (!(hover_time >= 0.0) || !(climb_time > 0.0) || !(settle_time >= 0.0)) {
    *error =
        "ceiling approach needs hover_time >= 0, climb_time > 0, "
        "settle_time >= 0";
    return false;
  }
  return true;
}

PositionReference CeilingApproach::ReferenceAt(double t, double ceiling_height,
                                               double top_offset) const {
  // Minimum-jerk blend s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5.
  const double tau = std::clamp((t - hover_time) / climb_time, 0.0, 1.0);
  const double s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
  const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / climb_time;
  const double dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (climb_time * climb_time);
  const double rise = start_distance - target_distance;
  PositionReference r;
  r.position = {x, y, ceiling_height - top_offset - start_distance + rise * s};
  r.velocity = {0.0, 0.0, rise * ds};
  r.acceleration = {0.0, 0.0, rise * dds};
  r.yaw = yaw;
  return r;
}

}  // namespace proxima
