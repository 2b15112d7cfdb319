#include "proxima/datasets/csv_log.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "proxima/datasets/flight_log_schema.h"

namespace proxima {
namespace {

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

// The comma-separated cells of a line, trimmed (none for an empty line; a
// trailing comma ends with an empty cell).
std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  if (line.empty()) return cells;
  for (std::size_t begin = 0;;) {
    const std::size_t comma = line.find(',', begin);
    cells.push_back(Trim(line.substr(begin, comma - begin)));
    if (comma == std::string::npos) return cells;
    begin = comma + 1;
  }
}

bool IsMissing(const std::string& cell) {
  return cell.empty() || cell == "nan" || cell == "NaN" || cell == "NAN";
}

// Parses a whole cell as a double; false if it is not a number or overflows.
bool ParseNumber(const std::string& cell, double* value, bool* out_of_range) {
  // std::from_chars first (several times faster; both round correctly), and
  // strtod where it does not take the whole cell: a '+' sign, hexadecimal,
  // under- or overflow keep strtod's rules.
  const char* const last = cell.data() + cell.size();
  const auto [end_of_number, error] = std::from_chars(cell.data(), last, *value);
  *out_of_range = false;
  if (error == std::errc() && end_of_number == last && !cell.empty()) return true;
  errno = 0;
  char* end = nullptr;
  *value = std::strtod(cell.c_str(), &end);
  *out_of_range = errno == ERANGE && std::abs(*value) > 1.0;
  return end != cell.c_str() && *end == '\0' && !*out_of_range;
}

// Parses "# key: value" metadata; false for a plain comment.
bool ParseMetadata(const std::string& line, std::string* key, std::string* value) {
  const std::string body = Trim(line.substr(1));
  const auto colon = body.find(':');
  if (colon == std::string::npos || colon == 0) return false;
  *key = Trim(body.substr(0, colon));
  if (key->find(' ') != std::string::npos) return false;
  *value = Trim(body.substr(colon + 1));
  return true;
}

}  // namespace

namespace {

// A channel's cells are all present or all empty on a row (v1.1).
void CheckChannelsWhole(const std::vector<std::string>& header,
                        const std::vector<const MeasurementChannel*>& channel_of,
                        const std::vector<double>& row, const std::string& source_name,
                        int line_number) {
  for (std::size_t c = 0; c < row.size(); ++c) {
    const MeasurementChannel* channel = channel_of[c];
    if (!channel || !std::isnan(row[c])) continue;
    for (std::size_t other = 0; other < row.size(); ++other) {
      if (channel_of[other] == channel && !std::isnan(row[other])) {
        throw LogFormatError(source_name, line_number, static_cast<int>(c) + 1,
                             "missing value in column '" + header[c] + "' while '" + header[other] +
                                 "' has one: the " + channel->name + " cells " +
                                 channel->columns[0] + ", " + channel->columns[1] + ", " +
                                 channel->columns[2] + " are all present or all empty");
      }
    }
  }
}

}  // namespace

FlightLog ParseCsvLog(std::istream& input, const std::string& source_name) {
  return ParseCsvLog(input, source_name, CsvReadOptions());
}

FlightLog ParseCsvLog(std::istream& input, const std::string& source_name,
                      const CsvReadOptions& options) {
  FlightLog log;
  std::vector<std::string> header;
  std::vector<bool> required;
  std::vector<const MeasurementChannel*> channel_of;  // per column
  int time_index = -1;
  double previous_time = 0.0;
  int previous_time_line = 0;
  std::string line;
  int line_number = 0;
  while (std::getline(input, line)) {
    ++line_number;
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) {
      line.erase(0, 3);
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) continue;
    if (Trim(line)[0] == '#') {
      std::string key, value;
      if (ParseMetadata(Trim(line), &key, &value)) {
        if (key == kThrustSourceMetadataKey && !ParseThrustSource(value)) {
          throw LogFormatError(source_name, line_number, 1,
                               "'# thrust_source: " + value + "' must be setpoint or measured");
        }
        log.SetMetadata(key, value);
      }
      continue;
    }
    const std::vector<std::string> cells = SplitCells(line);
    if (header.empty()) {
      std::set<std::string> seen;
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const int column = static_cast<int>(c) + 1;
        if (cells[c].empty()) {
          throw LogFormatError(source_name, line_number, column, "empty column name in the header");
        }
        if (!seen.insert(cells[c]).second) {
          throw LogFormatError(source_name, line_number, column,
                               "duplicate column name '" + cells[c] + "'");
        }
      }
      std::vector<std::string> required_names;
      for (const ColumnSpec& spec : RequiredLogColumns()) {
        std::string name = spec.name;
        if (name == "thrust" && options.throttle_may_replace_thrust && !seen.count(name) &&
            seen.count("throttle")) {
          name = "throttle";
        }
        required_names.push_back(name);
        if (!seen.count(name)) {
          throw LogFormatError(source_name, line_number, 0,
                               std::string("missing required column '") + spec.name + "' [" +
                                   spec.unit +
                                   "] (v1 schema requires t,x,y,z,vx,vy,vz,roll,"
                                   "pitch,yaw,thrust)");
        }
      }
      header = cells;
      for (std::size_t c = 0; c < header.size(); ++c) {
        channel_of.push_back(ChannelOfColumn(header[c]));
        log.AddColumn(header[c]);
        bool is_required = false;
        for (const std::string& name : required_names) {
          is_required = is_required || header[c] == name;
        }
        required.push_back(is_required);
        if (header[c] == "t") time_index = static_cast<int>(c);
      }
      continue;
    }
    if (cells.size() != header.size()) {
      throw LogFormatError(source_name, line_number,
                           static_cast<int>(std::min(cells.size(), header.size())) + 1,
                           "row has " + std::to_string(cells.size()) + " cells, the header has " +
                               std::to_string(header.size()));
    }
    std::vector<double> row(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const int column = static_cast<int>(c) + 1;
      const std::string where = " in column '" + header[c] + "'";
      if (IsMissing(cells[c])) {
        if (required[c] && !channel_of[c]) {
          throw LogFormatError(source_name, line_number, column,
                               "missing value" + where + " (required columns must be finite)");
        }
        row[c] = std::nan("");
        continue;
      }
      bool out_of_range = false;
      if (!ParseNumber(cells[c], &row[c], &out_of_range)) {
        throw LogFormatError(source_name, line_number, column,
                             "'" + cells[c] + "'" +
                                 (out_of_range ? " overflows a double" : " is not a number") +
                                 where);
      }
      if (!std::isfinite(row[c])) {
        throw LogFormatError(source_name, line_number, column,
                             "non-finite value '" + cells[c] + "'" + where);
      }
    }
    CheckChannelsWhole(header, channel_of, row, source_name, line_number);
    const double t = row[time_index];
    if (previous_time_line > 0 && !(t > previous_time)) {
      std::ostringstream rule;
      rule.precision(17);
      rule << "time must strictly increase: t = " << t << " follows t = " << previous_time
           << " on line " << previous_time_line;
      throw LogFormatError(source_name, line_number, time_index + 1, rule.str());
    }
    previous_time = t;
    previous_time_line = line_number;
    log.AppendRow(row);
  }
  if (input.bad()) {
    throw LogFormatError(source_name, line_number, 0, "read error");
  }
  if (header.empty()) {
    throw LogFormatError(source_name, line_number, 0, "empty log: no header row");
  }
  if (log.num_rows() == 0) {
    throw LogFormatError(source_name, line_number, 0, "log has a header but no data rows");
  }
  return log;
}

FlightLog ReadCsvLog(const std::string& path) { return ReadCsvLog(path, CsvReadOptions()); }

FlightLog ReadCsvLog(const std::string& path, const CsvReadOptions& options) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw LogFormatError(path, 0, 0, "cannot open file for reading");
  }
  return ParseCsvLog(file, path, options);
}

void WriteCsvLog(const FlightLog& log, std::ostream& output) {
  output << "# proxima flight log, schema v" << kFlightLogSchemaVersion << "\n";
  for (const auto& [key, value] : log.metadata()) {
    output << "# " << key << ": " << value << "\n";
  }
  const auto& names = log.column_names();
  for (std::size_t c = 0; c < names.size(); ++c) {
    output << (c ? "," : "") << names[c];
  }
  output << "\n";
  std::vector<const std::vector<double>*> columns;
  for (const auto& name : names) columns.push_back(&log.Column(name));
  char buffer[64];
  std::string row;
  for (std::size_t r = 0; r < log.num_rows(); ++r) {
    row.clear();
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) row += ',';
      const double v = (*columns[c])[r];
      if (std::isnan(v)) continue;  // an empty cell is a missing value
      const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
      row.append(buffer, result.ptr);
    }
    row += '\n';
    output << row;
  }
}

void WriteCsvLog(const FlightLog& log, const std::string& path) {
  std::ofstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot open file for writing");
  WriteCsvLog(log, file);
  file.close();
  if (!file) throw std::runtime_error(path + ": write failed");
}

}  // namespace proxima
