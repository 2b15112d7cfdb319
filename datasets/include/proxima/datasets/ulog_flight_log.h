#ifndef PROXIMA_DATASETS_ULOG_FLIGHT_LOG_H_
#define PROXIMA_DATASETS_ULOG_FLIGHT_LOG_H_

#include <cstddef>
#include <string>
#include <vector>

#include "proxima/datasets/flight_log.h"
#include "proxima/datasets/ulog.h"

namespace proxima {

/// How a PX4 log becomes a v1 flight log.
///
/// Frames: PX4's local frame is NED and its body frame FRD; both are turned
/// by 180 deg about their x axis, giving a world frame x north, y west, z up
/// and a body frame forward-left-up: (x, y, z) -> (x, -y, -z), and the ZYX
/// angles (roll, pitch, yaw) -> (roll, -pitch, -yaw).
///
/// Time base (schema v1.1, multi-rate): with an accelerometer topic, one row
/// per sample of the faster of the accelerometer and vehicle_local_position
/// (instance 0), within the position's span; the body specific force in ax,
/// ay, az (FRD turned to forward-left-up: +g on z at rest) and, from
/// sensor_combined, the gyro in wx, wy, wz. Each sample of the slower sits
/// on the row nearest it (a position moved to the row's time by its
/// velocity); the other rows leave its cells empty. The accelerometer is
/// vehicle_acceleration or sensor_combined, whichever is logged faster
/// (the default profile: 20 Hz and 200-250 Hz). Without one (or with
/// `accelerometer` false), one row per position sample, as schema v1.
/// t is in seconds since boot. At each row the attitude is interpolated
/// between its neighbouring samples (normalised quaternion blend); the
/// throttle, the battery and vehicle_land_detected (column airborne, 1 in
/// the air; without the topic, a throttle above AirborneThrottle, and 0
/// throughout if it never leaves idle) are the
/// latest sample at or before the row (held, as the
/// vehicle applied them). A row is dropped when the attitude or throttle
/// would be held longer than max_hold, or its time does not increase.
struct ULogConversionOptions {
  double max_hold = 0.5;      ///< [s]
  bool accelerometer = true;  ///< rows at the accelerometer's samples
};

/// What the conversion used and dropped.
struct ULogConversionSummary {
  std::string thrust_source;         ///< e.g. "vehicle_thrust_setpoint (-xyz[2])"
  std::string battery_source;        ///< empty without battery data
  std::string accelerometer_source;  ///< empty without an accelerometer topic
  std::size_t rows = 0;
  std::size_t position_rows = 0;       ///< rows with position and velocity
  std::size_t accelerometer_rows = 0;  ///< rows with a finite specific force
  std::size_t dropped_stale = 0;       ///< attitude or throttle too old
  std::size_t dropped_time = 0;        ///< non-increasing time
  /// NaN position or velocity: the row is dropped (one per position
  /// sample) or, with the accelerometer, has no position.
  std::size_t dropped_non_finite = 0;
  /// Rows whose position estimate PX4 flagged invalid (xy_valid, z_valid,
  /// v_xy_valid or v_z_valid 0); they are kept with flags in the columns
  /// of the same names.
  std::size_t rows_position_invalid = 0;
};

/// The ULog topics the conversion reads (to decode only these).
std::vector<std::string> ULogTopicsForFlightLog();

/// Maps a parsed ULog file to a v1 flight log with `throttle` (normalised
/// collective thrust from vehicle_thrust_setpoint, else actuator_controls_0,
/// else the mean of actuator_motors) and no `thrust`: newtons need a thrust
/// model. Metadata keep the source, the vehicle's identity and the
/// parameters that matter (px4_THR_MDL_FAC, px4_MPC_THR_HOVER, ...), and the
/// mean of PX4's hover-thrust estimate if logged. Throws LogFormatError
/// (line 0) naming the file and the missing topic or field.
FlightLog ULogToFlightLog(const ULogFile& ulog, const std::string& source_name,
                          const ULogConversionOptions& options = {},
                          ULogConversionSummary* summary = nullptr);

/// Reads a .ulg file and converts it (decoding only the topics needed).
FlightLog ReadULogFlightLog(const std::string& path, const ULogConversionOptions& options = {},
                            ULogConversionSummary* summary = nullptr);

/// Metadata key of the hover throttle the log implies (PX4's hover-thrust
/// estimate, else MPC_THR_HOVER) [-].
inline constexpr const char* kHoverThrottleMetadataKey = "hover_throttle";

}  // namespace proxima

#endif  // PROXIMA_DATASETS_ULOG_FLIGHT_LOG_H_
