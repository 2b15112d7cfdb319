#include "proxima/datasets/flight_log.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace proxima {

void FlightLog::AddColumn(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("log column name is empty");
  if (HasColumn(name)) {
    throw std::invalid_argument("log column '" + name + "' already exists");
  }
  if (num_rows() > 0) {
    throw std::invalid_argument("cannot add column '" + name +
                                "' after rows were added; use SetColumn");
  }
  names_.push_back(name);
  columns_.emplace_back();
}

void FlightLog::AppendRow(const std::vector<double>& values) {
  if (values.size() != columns_.size()) {
    throw std::invalid_argument("log row has " + std::to_string(values.size()) +
                                " values, expected " + std::to_string(columns_.size()));
  }
  for (std::size_t i = 0; i < values.size(); ++i) columns_[i].push_back(values[i]);
}

void FlightLog::SetColumn(const std::string& name, std::vector<double> values) {
  if (!columns_.empty() && values.size() != num_rows()) {
    throw std::invalid_argument("column '" + name + "' has " + std::to_string(values.size()) +
                                " values, the log has " + std::to_string(num_rows()) + " rows");
  }
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it != names_.end()) {
    columns_[it - names_.begin()] = std::move(values);
    return;
  }
  if (name.empty()) throw std::invalid_argument("log column name is empty");
  names_.push_back(name);
  columns_.push_back(std::move(values));
}

bool FlightLog::HasColumn(const std::string& name) const {
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

const std::vector<double>& FlightLog::Column(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end()) {
    throw std::out_of_range("log has no column '" + name + "'");
  }
  return columns_[it - names_.begin()];
}

std::size_t FlightLog::num_rows() const { return columns_.empty() ? 0 : columns_.front().size(); }

void FlightLog::SetMetadata(const std::string& key, const std::string& value) {
  for (auto& entry : metadata_) {
    if (entry.first == key) {
      entry.second = value;
      return;
    }
  }
  metadata_.emplace_back(key, value);
}

std::optional<std::string> FlightLog::Metadata(const std::string& key) const {
  for (const auto& entry : metadata_) {
    if (entry.first == key) return entry.second;
  }
  return std::nullopt;
}

ThrustSource FlightLog::thrust_source() const {
  const std::optional<std::string> text = Metadata(kThrustSourceMetadataKey);
  if (!text) return ThrustSource::kUnknown;
  if (const std::optional<ThrustSource> source = ParseThrustSource(*text)) return *source;
  throw std::invalid_argument(std::string("metadata '") + kThrustSourceMetadataKey + ": " + *text +
                              "' is neither setpoint nor measured");
}

std::optional<double> FlightLog::MetadataNumber(const std::string& key) const {
  const std::optional<std::string> text = Metadata(key);
  if (!text) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text->c_str(), &end);
  if (end == text->c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
    throw std::invalid_argument("metadata '" + key + ": " + *text + "' is not a finite number");
  }
  return value;
}

}  // namespace proxima
