#include "proxima/datasets/read_flight_log.h"

#include <fstream>
#include <string_view>

#include "proxima/datasets/ulog.h"

namespace proxima {
namespace {

FlightLogRead ReadULogWithNotes(const std::string& path, const ULogConversionOptions& options) {
  ULogReadOptions read;
  read.decode_topics = ULogTopicsForFlightLog();
  const ULogFile ulog = ReadULog(path, read);
  FlightLogRead result;
  result.from_ulog = true;
  for (const ULogProblem& problem : ulog.problems) {
    result.notes.push_back("warning: " + path + ": byte " + std::to_string(problem.offset) + ": " +
                           problem.what);
  }
  ULogConversionSummary summary;
  result.log = ULogToFlightLog(ulog, path, options, &summary);
  const std::string rows = summary.accelerometer_source.empty()
                               ? std::to_string(summary.rows) + " rows at vehicle_local_position"
                               : std::to_string(summary.rows) + " rows at the accelerometer, " +
                                     summary.accelerometer_source + ", " +
                                     std::to_string(summary.position_rows) +
                                     " with a vehicle_local_position sample";
  result.notes.push_back("ULog: " + rows + ", throttle from " + summary.thrust_source +
                         (summary.battery_source.empty()
                              ? ", no battery data"
                              : ", battery from " + summary.battery_source));
  if (summary.dropped_stale + summary.dropped_time + summary.dropped_non_finite > 0) {
    result.notes.push_back("ULog: dropped " + std::to_string(summary.dropped_stale) +
                           " rows without a fresh attitude or throttle, " +
                           std::to_string(summary.dropped_time) + " with non-increasing time, " +
                           std::to_string(summary.dropped_non_finite) + " with NaN position");
  }
  if (summary.rows_position_invalid > 0) {
    result.notes.push_back("warning: PX4 flagged the position estimate invalid in " +
                           std::to_string(summary.rows_position_invalid) + " of " +
                           std::to_string(summary.position_rows) +
                           " position samples (columns xy_valid, z_valid, v_xy_valid, "
                           "v_z_valid)");
  }
  return result;
}

}  // namespace

bool IsULogFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof(magic));
  return LooksLikeULog(std::string_view(magic, static_cast<std::size_t>(in.gcount())));
}

FlightLogRead ReadFlightLog(const std::string& path, const FlightLogReadOptions& options) {
  if (IsULogFile(path)) return ReadULogWithNotes(path, options.ulog);
  FlightLogRead result;
  result.log = ReadCsvLog(path, options.csv);
  return result;
}

}  // namespace proxima
