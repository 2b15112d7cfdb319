#ifndef PROXIMA_DATASETS_FLIGHT_LOG_SCHEMA_H_
#define PROXIMA_DATASETS_FLIGHT_LOG_SCHEMA_H_

#include <optional>
#include <string>
#include <vector>

namespace proxima {

/// One column of the v1 flight-log schema.
struct ColumnSpec {
  const char* name;
  const char* unit;
  const char* meaning;
};

/// Version of the CSV schema this library writes. v1.1 adds to v1 the
/// accelerometer and gyro columns and multi-rate rows (the measurement
/// channels may be empty on a row); every v1 log is a v1.1 log.
inline constexpr const char* kFlightLogSchemaVersion = "1.1";

/// Columns every v1 log has (world frame z up, ZYX Euler angles).
const std::vector<ColumnSpec>& RequiredLogColumns();

/// A measurement channel: three columns measured together, present or
/// absent together on a row. In v1.1 a row may leave a channel empty where
/// it was not fresh (a multi-rate log: position at 10 Hz, the accelerometer
/// at 250 Hz); the inputs (thrust or throttle, roll, pitch, yaw) and t are
/// on every row.
struct MeasurementChannel {
  const char* name;  ///< "position", "velocity", "specific force", "body rates"
  const char* columns[3];
};
const std::vector<MeasurementChannel>& MeasurementChannels();
/// The channel `column` belongs to, or nullptr.
const MeasurementChannel* ChannelOfColumn(const std::string& column);
/// Columns with a defined meaning that a log may have; any other column is
/// kept as is.
const std::vector<ColumnSpec>& OptionalLogColumns();

/// A throttle at or above this is a saturated setpoint: the vehicle asked for
/// more than its motors give, so the thrust it implies is not to be trusted.
inline constexpr double kSaturatedThrottle = 0.99;

/// Metadata key holding the vehicle mass [kg].
inline constexpr const char* kMassMetadataKey = "mass_kg";

/// What a log's `thrust` is, from its `# thrust_source:` line.
enum class ThrustSource {
  kUnknown,   ///< no line: its noise is fitted, as a measurement's
  kSetpoint,  ///< "setpoint": what the controller commanded (PX4, a throttle)
  kMeasured,  ///< "measured": from motor speeds or a load cell
};
/// Metadata key of the thrust's source: "setpoint" or "measured".
inline constexpr const char* kThrustSourceMetadataKey = "thrust_source";
/// "setpoint" or "measured" (nullopt for anything else).
std::optional<ThrustSource> ParseThrustSource(const std::string& value);

}  // namespace proxima

#endif  // PROXIMA_DATASETS_FLIGHT_LOG_SCHEMA_H_
