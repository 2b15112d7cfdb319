#ifndef PROXIMA_DATASETS_FLIGHT_LOG_H_
#define PROXIMA_DATASETS_FLIGHT_LOG_H_

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "proxima/datasets/flight_log_schema.h"

namespace proxima {

/// A flight log in memory: named columns of equal length, plus `key: value`
/// metadata. Columns are stored column-major; the schema (which columns are
/// required and their units) is in flight_log_schema.h.
class FlightLog {
 public:
  /// Adds an empty column. Throws std::invalid_argument if the name is empty
  /// or taken, or if rows were already added.
  void AddColumn(const std::string& name);
  /// Appends one row, a value per column in column order. Throws
  /// std::invalid_argument on a size mismatch.
  void AppendRow(const std::vector<double>& values);
  /// Replaces or adds a whole column; its length must match the log's.
  void SetColumn(const std::string& name, std::vector<double> values);

  bool HasColumn(const std::string& name) const;
  /// The column's values; throws std::out_of_range naming a missing column.
  const std::vector<double>& Column(const std::string& name) const;
  const std::vector<std::string>& column_names() const { return names_; }
  std::size_t num_rows() const;

  /// Sets (or replaces) a metadata entry.
  void SetMetadata(const std::string& key, const std::string& value);
  std::optional<std::string> Metadata(const std::string& key) const;
  /// A metadata value parsed as a number; nullopt if absent, throws
  /// std::invalid_argument if present but not a finite number.
  std::optional<double> MetadataNumber(const std::string& key) const;
  const std::vector<std::pair<std::string, std::string>>& metadata() const { return metadata_; }
  /// The `thrust_source` metadata (kUnknown if absent); throws
  /// std::invalid_argument if it is neither "setpoint" nor "measured".
  ThrustSource thrust_source() const;

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::vector<std::pair<std::string, std::string>> metadata_;
};

}  // namespace proxima

#endif  // PROXIMA_DATASETS_FLIGHT_LOG_H_
