#ifndef PROXIMA_DATASETS_FLIGHT_LOG_SCHEMA_H_
#define PROXIMA_DATASETS_FLIGHT_LOG_SCHEMA_H_

#include <string>
#include <vector>

namespace proxima {

/// One column of the v1 flight-log schema.
struct ColumnSpec {
  const char* name;
  const char* unit;
  const char* meaning;
};

/// Version of the CSV schema this library reads and writes.
inline constexpr int kFlightLogSchemaVersion = 1;

/// Columns every v1 log has (world frame z up, ZYX Euler angles).
const std::vector<ColumnSpec>& RequiredLogColumns();
/// Columns with a defined meaning that a log may have; any other column is
/// kept as is.
const std::vector<ColumnSpec>& OptionalLogColumns();

/// Metadata key holding the vehicle mass [kg].
inline constexpr const char* kMassMetadataKey = "mass_kg";

}  // namespace proxima

#endif  // PROXIMA_DATASETS_FLIGHT_LOG_SCHEMA_H_
