#ifndef PROXIMA_CLOSED_LOOP_CEILING_APPROACH_H_
#define PROXIMA_CLOSED_LOOP_CEILING_APPROACH_H_

#include <string>

#include "proxima/control/position_reference.h"

namespace proxima {

/// The flight of the paper's Section VI: hover below the ceiling, climb to
/// the commanded distance along a minimum-jerk profile, and hold. Distances
/// are from the vehicle's top to the ceiling.
struct CeilingApproach {
  double start_distance = 0.5;    ///< while hovering at the start [m]
  double target_distance = 0.16;  ///< to climb to and hold [m]
  double hover_time = 2.0;        ///< before the climb starts [s]
  double climb_time = 4.0;        ///< duration of the climb [s]
  /// Time after the climb before the hold statistics start [s].
  double settle_time = 2.0;
  double x = 0.0, y = 0.0, yaw = 0.0;  ///< horizontal set-point [m, rad]

  bool IsValid(std::string* error) const;
  /// Start of the hold window [s].
  double HoldStart() const { return hover_time + climb_time + settle_time; }
  /// Reference of the centre of mass at time t for a ceiling at world height
  /// `ceiling_height` and a vehicle top `top_offset` above the centre [m].
  PositionReference ReferenceAt(double t, double ceiling_height, double top_offset) const;
};

}  // namespace proxima

#endif  // PROXIMA_CLOSED_LOOP_CEILING_APPROACH_H_
