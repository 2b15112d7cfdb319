#ifndef PROXIMA_DATASETS_READ_FLIGHT_LOG_H_
#define PROXIMA_DATASETS_READ_FLIGHT_LOG_H_

#include <string>
#include <vector>

#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/flight_log.h"
#include "proxima/datasets/ulog_flight_log.h"

namespace proxima {

struct FlightLogReadOptions {
  /// v1 CSV: by default `throttle` may stand in for `thrust` (a thrust
  /// model turns it into newtons later), as a ULog always gives throttle.
  CsvReadOptions csv;
  ULogConversionOptions ulog;
  FlightLogReadOptions() { csv.throttle_may_replace_thrust = true; }
};

/// A log read into the v1 schema and what reading it did.
struct FlightLogRead {
  FlightLog log;
  bool from_ulog = false;
  /// One line each: the ULog conversion (rows, where throttle and battery
  /// came from, rows dropped and why), problems recovered from in a
  /// corrupted ULog ("warning: ...").
  std::vector<std::string> notes;
};

/// True if the file starts with the ULog magic bytes.
bool IsULogFile(const std::string& path);

/// Reads a v1 CSV or a PX4 ULog (recognised by its magic bytes, converted
/// by ULogToFlightLog). Throws an InputError (LogFormatError,
/// ULogFormatError) naming the file and where.
FlightLogRead ReadFlightLog(const std::string& path, const FlightLogReadOptions& options = {});

}  // namespace proxima

#endif  // PROXIMA_DATASETS_READ_FLIGHT_LOG_H_
