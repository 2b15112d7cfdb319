#ifndef PROXIMA_DATASETS_ULOG_H_
#define PROXIMA_DATASETS_ULOG_H_

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "proxima/datasets/input_error.h"

namespace proxima {

/// An info, multi-info or parameter value: numbers as `number`, strings
/// (char[n]) as `text`; other types keep their raw bytes in `text`.
struct ULogValue {
  std::string type;  ///< as declared, e.g. "float", "int32_t", "char[40]"
  double number = 0.0;
  std::string text;
  bool is_number = false;
};

/// One topic instance (a subscription): its field layout, how many samples
/// the file holds, and their values if the topic was decoded.
struct ULogTopic {
  std::string name;
  int multi_id = 0;
  /// Flattened numeric fields ("x", "q[0]", "esc[1].esc_rpm"); char fields
  /// and padding are left out.
  std::vector<std::string> fields;
  std::size_t samples = 0;
  /// Smallest and largest sample timestamp [us].
  std::uint64_t first_timestamp = 0, last_timestamp = 0;
  /// Decoded values, one vector per field (empty when not decoded), and
  /// the `timestamp` field [us].
  std::vector<std::vector<double>> values;
  std::vector<std::uint64_t> timestamps;

  bool decoded() const { return !timestamps.empty() || samples == 0; }
  bool HasField(const std::string& field) const;
  /// The values of a field; throws std::out_of_range naming topic and field
  /// if it does not exist or the topic was not decoded.
  const std::vector<double>& Field(const std::string& field) const;
  /// Mean rate over the file [Hz]; 0 with fewer than two samples.
  double Rate() const;
};

/// A logged text message ('L', or 'C' with a tag).
struct ULogLoggedString {
  int level = 0;  ///< 0 emergency .. 7 debug
  std::optional<int> tag;
  std::uint64_t timestamp = 0;  ///< [us]
  std::string text;
};

/// A parameter change during the flight.
struct ULogParameterChange {
  std::uint64_t timestamp = 0;  ///< [us], of the last data before it
  std::string name;
  double value = 0.0;
};

/// Something the reader recovered from (or stopped at) in a readable file.
struct ULogProblem {
  std::uint64_t offset = 0;  ///< byte offset in the file
  std::string what;
};

/// A parsed ULog file (PX4's format specification, versions 0 and 1).
struct ULogFile {
  int version = 0;
  std::uint64_t start_timestamp = 0;                       ///< [us]
  std::vector<std::uint8_t> compat_flags, incompat_flags;  ///< 8 each, or empty
  std::vector<std::uint64_t> appended_offsets;
  std::map<std::string, ULogValue> info;
  /// Multi-info: every value of a key; continued pieces are joined.
  std::map<std::string, std::vector<ULogValue>> multi_info;
  std::map<std::string, double> parameters;  ///< initial values
  std::vector<ULogParameterChange> parameter_changes;
  /// Default parameters by kind: bit 0 of the message's default_types is
  /// the system default, bit 1 the current airframe's.
  std::map<std::string, double> system_defaults, airframe_defaults;
  std::vector<ULogTopic> topics;
  std::vector<ULogLoggedString> logged_strings;
  struct Dropout {
    std::uint64_t timestamp = 0;  ///< [us]
    int duration_ms = 0;
  };
  std::vector<Dropout> dropouts;
  int sync_messages = 0;
  /// Corruption skipped (resynchronised at a sync marker), unknown message
  /// types skipped, a truncated end. Empty for a clean file.
  std::vector<ULogProblem> problems;
  bool truncated = false;  ///< the file ends inside a message

  /// A topic instance, or nullptr.
  const ULogTopic* FindTopic(const std::string& name, int multi_id = 0) const;
  /// A parameter's value during the flight at `timestamp` (initial value
  /// plus the changes up to then); nullopt if never set.
  std::optional<double> Parameter(const std::string& name, std::uint64_t timestamp = 0) const;
  std::uint64_t last_timestamp = 0;  ///< of all data [us]
  /// From the header's start to the last data timestamp, as pyulog [s].
  double Duration() const;
};

struct ULogReadOptions {
  /// Topics whose values are decoded; nullopt decodes all. The others are
  /// only counted (samples, first and last timestamp).
  std::optional<std::vector<std::string>> decode_topics;
};

/// Reads a ULog file. Throws ULogFormatError (input_error.h) when the file
/// cannot be read at all (bad magic, an unknown incompatible flag,
/// malformed definitions); corruption further in is recovered from and
/// reported in ULogFile::problems.
ULogFile ReadULog(const std::string& path, const ULogReadOptions& options = {});
/// The same from bytes in memory; `source_name` is used in messages.
ULogFile ParseULog(std::string_view bytes, const std::string& source_name,
                   const ULogReadOptions& options = {});

/// True if the bytes start with the ULog magic.
bool LooksLikeULog(std::string_view bytes);

}  // namespace proxima

#endif  // PROXIMA_DATASETS_ULOG_H_
