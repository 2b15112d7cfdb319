#ifndef PROXIMA_DATASETS_CSV_LOG_H_
#define PROXIMA_DATASETS_CSV_LOG_H_

#include <istream>
#include <string>

#include "proxima/datasets/flight_log.h"
#include "proxima/datasets/input_error.h"

namespace proxima {

/// Reads a v1 (or v1.1) CSV flight log. Rules (each broken one throws LogFormatError):
/// a header row of unique, non-empty names including every required column;
/// every row has as many cells as the header; every cell is a number; required
/// columns are finite, but for the measurement channels (position, velocity:
/// MeasurementChannels), which may be empty on a row where they were not
/// fresh, all three cells of a channel or none (schema v1.1); optional
/// columns are finite or empty/"nan" (missing);
/// time strictly increases; at least one data row. Lines starting with '#'
/// are comments, `# key: value` lines metadata. Blank lines are skipped,
/// CRLF line ends and a UTF-8 byte-order mark are accepted.
FlightLog ReadCsvLog(const std::string& path);
/// The same from a stream; `source_name` is used in error messages.
FlightLog ParseCsvLog(std::istream& input, const std::string& source_name);

/// Relaxations of the v1 rules for callers that can fill in a column.
struct CsvReadOptions {
  /// Accept a log with `throttle` but no `thrust` (the caller converts it
  /// with a thrust model); `throttle` then counts as required.
  bool throttle_may_replace_thrust = false;
};
FlightLog ReadCsvLog(const std::string& path, const CsvReadOptions& options);
FlightLog ParseCsvLog(std::istream& input, const std::string& source_name,
                      const CsvReadOptions& options);

/// Writes a log as v1 CSV (metadata first, shortest round-trip numbers).
/// Throws std::runtime_error naming the path if it cannot be written.
void WriteCsvLog(const FlightLog& log, const std::string& path);
void WriteCsvLog(const FlightLog& log, std::ostream& output);

}  // namespace proxima

#endif  // PROXIMA_DATASETS_CSV_LOG_H_
