// ULog reader after PX4's file-format specification
// (docs.px4.io, "ULog File Format"): a 16-byte header, then messages of
// {uint16 size, uint8 type, payload}. Every read is bounds-checked: the
// reader is fuzzed.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "proxima/datasets/ulog.h"

namespace proxima {
namespace {

constexpr char kMagic[] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr unsigned char kSyncMagic[] = {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};
constexpr std::size_t kHeaderSize = 16;
constexpr std::size_t kMessageHeaderSize = 3;
constexpr int kMaxNesting = 8;
constexpr std::size_t kMaxProblems = 100;
// An unknown message type longer than this is taken as corruption, not as
// a newer message kind to skip (pyulog's heuristic).
constexpr std::size_t kMaxUnknownMessageSize = 10000;

enum class Basic {
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat,
  kDouble,
  kBool,
  kChar
};

struct BasicInfo {
  const char* name;
  Basic type;
  std::size_t size;
};

constexpr BasicInfo kBasicTypes[] = {{"int8_t", Basic::kInt8, 1},   {"uint8_t", Basic::kUint8, 1},
                                     {"int16_t", Basic::kInt16, 2}, {"uint16_t", Basic::kUint16, 2},
                                     {"int32_t", Basic::kInt32, 4}, {"uint32_t", Basic::kUint32, 4},
                                     {"int64_t", Basic::kInt64, 8}, {"uint64_t", Basic::kUint64, 8},
                                     {"float", Basic::kFloat, 4},   {"double", Basic::kDouble, 8},
                                     {"bool", Basic::kBool, 1},     {"char", Basic::kChar, 1}};

const BasicInfo* FindBasic(std::string_view name) {
  for (const BasicInfo& b : kBasicTypes) {
    if (name == b.name) return &b;
  }
  return nullptr;
}

template <typename T>
T Load(const char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));  // ULog is little-endian, as are our hosts
  return value;
}

double Decode(Basic type, const char* p) {
  switch (type) {
    case Basic::kInt8:
      return Load<std::int8_t>(p);
    case Basic::kUint8:
      return Load<std::uint8_t>(p);
    case Basic::kInt16:
      return Load<std::int16_t>(p);
    case Basic::kUint16:
      return Load<std::uint16_t>(p);
    case Basic::kInt32:
      return Load<std::int32_t>(p);
    case Basic::kUint32:
      return Load<std::uint32_t>(p);
    case Basic::kInt64:
      return static_cast<double>(Load<std::int64_t>(p));
    case Basic::kUint64:
      return static_cast<double>(Load<std::uint64_t>(p));
    case Basic::kFloat:
      return Load<float>(p);
    case Basic::kDouble:
      return Load<double>(p);
    case Basic::kBool:
      return Load<std::uint8_t>(p) != 0 ? 1.0 : 0.0;
    case Basic::kChar:
      return Load<char>(p);
  }
  return std::nan("");
}

// A field of a format definition: "type[n] name".
struct FormatField {
  std::string type;
  std::size_t array_size = 1;
  bool is_array = false;
  std::string name;
};

// A numeric field of a flattened message: where it is and what it is.
struct FlatField {
  std::size_t offset;
  Basic type;
};

// A subscription's decoding plan.
struct Subscription {
  std::size_t topic;              // index into ULogFile::topics
  std::vector<FlatField> layout;  // parallel to the topic's fields
  std::size_t timestamp_offset = 0;
  std::size_t min_size = 0;  // without trailing padding (may be omitted)
  std::size_t full_size = 0;
  bool decode = false;
};

// Thrown inside a message's payload parser: the payload is malformed.
struct MalformedPayload {
  std::string what;
};

// A bounds-checked view of one message's payload.
class Payload {
 public:
  explicit Payload(std::string_view bytes) : bytes_(bytes) {}
  std::size_t remaining() const { return bytes_.size() - pos_; }
  template <typename T>
  T Read() {
    Need(sizeof(T));
    const T value = Load<T>(bytes_.data() + pos_);
    pos_ += sizeof(T);
    return value;
  }
  std::string_view Take(std::size_t n) {
    Need(n);
    const std::string_view piece = bytes_.substr(pos_, n);
    pos_ += n;
    return piece;
  }
  std::string_view Rest() { return Take(remaining()); }

 private:
  void Need(std::size_t n) const {
    if (remaining() < n) {
      throw MalformedPayload{"needs " + std::to_string(n) + " more bytes, has " +
                             std::to_string(remaining())};
    }
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

// Strings in ULog are not NUL-terminated, but some writers pad with NULs.
std::string CString(std::string_view s) {
  const std::size_t end = s.find('\0');
  return std::string(end == std::string_view::npos ? s : s.substr(0, end));
}

std::size_t ParseArraySize(std::string_view digits) {
  if (digits.empty() || digits.size() > 5) throw MalformedPayload{"bad array size"};
  std::size_t n = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') throw MalformedPayload{"bad array size"};
    n = 10 * n + static_cast<std::size_t>(c - '0');
  }
  if (n == 0) throw MalformedPayload{"array size 0"};
  return n;
}

FormatField ParseFormatField(std::string_view text) {
  const std::size_t space = text.find(' ');
  if (space == std::string_view::npos || space == 0 || space + 1 >= text.size()) {
    throw MalformedPayload{"field '" + std::string(text) + "' is not 'type name'"};
  }
  FormatField field;
  std::string_view type = text.substr(0, space);
  field.name = std::string(text.substr(space + 1));
  const std::size_t bracket = type.find('[');
  if (bracket != std::string_view::npos) {
    if (type.back() != ']') throw MalformedPayload{"unclosed array in '" + std::string(text) + "'"};
    field.array_size = ParseArraySize(type.substr(bracket + 1, type.size() - bracket - 2));
    field.is_array = true;
    type = type.substr(0, bracket);
  }
  field.type = std::string(type);
  return field;
}

// "name:type field;type field;..."
std::pair<std::string, std::vector<FormatField>> ParseFormat(std::string_view text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0) {
    throw MalformedPayload{"format has no 'name:'"};
  }
  std::vector<FormatField> fields;
  std::string_view rest = text.substr(colon + 1);
  while (!rest.empty()) {
    const std::size_t semicolon = rest.find(';');
    const std::string_view piece = rest.substr(0, semicolon);
    if (!piece.empty()) fields.push_back(ParseFormatField(piece));
    if (semicolon == std::string_view::npos) break;
    rest = rest.substr(semicolon + 1);
  }
  return {std::string(text.substr(0, colon)), std::move(fields)};
}

// "type key" followed by the value bytes (info, multi-info, parameters).
std::pair<std::string, ULogValue> ParseKeyValue(Payload& payload) {
  const std::uint8_t key_length = payload.Read<std::uint8_t>();
  const std::string type_and_key(payload.Take(key_length));
  const std::size_t space = type_and_key.find(' ');
  if (space == std::string::npos) throw MalformedPayload{"key '" + type_and_key + "' has no type"};
  ULogValue value;
  value.type = type_and_key.substr(0, space);
  const std::string key = type_and_key.substr(space + 1);
  const std::string_view bytes = payload.Rest();
  const BasicInfo* basic = FindBasic(value.type);
  if (value.type.rfind("char[", 0) == 0) {
    value.text = CString(bytes);
  } else if (basic && basic->type != Basic::kChar) {
    if (bytes.size() != basic->size)
      throw MalformedPayload{"value of '" + key + "' has the wrong size"};
    value.number = Decode(basic->type, bytes.data());
    value.is_number = true;
  } else {
    value.text = std::string(bytes);
  }
  return {key, value};
}

class Parser {
 public:
  Parser(std::string_view bytes, const std::string& name, const ULogReadOptions& options)
      : bytes_(bytes), name_(name), options_(options) {}

  ULogFile Parse() {
    ReadHeader();
    std::size_t pos = kHeaderSize;
    std::size_t next_appended = 0;
    while (pos < bytes_.size()) {
      // Appended data: the regular data ends before the offset (possibly
      // mid-message, after a crash); reading resumes at the offset.
      std::size_t limit = bytes_.size();
      while (next_appended < file_.appended_offsets.size() &&
             file_.appended_offsets[next_appended] <= pos) {
        ++next_appended;
      }
      if (next_appended < file_.appended_offsets.size()) {
        limit = static_cast<std::size_t>(
            std::min<std::uint64_t>(file_.appended_offsets[next_appended], bytes_.size()));
      }
      if (bytes_.size() - pos < kMessageHeaderSize) {
        Truncated(pos, "the file ends inside a message header");
        break;
      }
      const std::size_t size = Load<std::uint16_t>(bytes_.data() + pos);
      const char type = bytes_[pos + 2];
      const std::size_t end = pos + kMessageHeaderSize + size;
      if (end > limit) {
        if (limit < bytes_.size()) {
          pos = limit;  // jump to the appended data
          ++next_appended;
          continue;
        }
        Truncated(pos, "the message at byte " + std::to_string(pos) + " needs " +
                           std::to_string(size) + " bytes, " +
                           std::to_string(bytes_.size() - pos - kMessageHeaderSize) + " remain");
        break;
      }
      const std::string_view payload = bytes_.substr(pos + kMessageHeaderSize, size);
      std::string error;
      bool known = true;
      try {
        known = Handle(type, payload, pos);
      } catch (const MalformedPayload& e) {
        error = "malformed '" + std::string(1, type) + "' message: " + e.what;
      }
      if (!known) {
        if (size == 0 || size > kMaxUnknownMessageSize || type == 0) {
          error = "corrupt message header (type " +
                  std::to_string(static_cast<unsigned char>(type)) + ", size " +
                  std::to_string(size) + ")";
        } else {
          ++unknown_skipped_;
        }
      }
      if (!error.empty()) {
        const std::optional<std::size_t> resume = FindSync(pos + 1);
        if (!resume) {
          AddProblem(pos, error + "; no sync marker follows, the last " +
                              std::to_string(bytes_.size() - pos) + " bytes are skipped");
          break;
        }
        AddProblem(pos, error + "; resumed after the sync marker at byte " +
                            std::to_string(*resume - sizeof(kSyncMagic)));
        pos = *resume;
        continue;
      }
      pos = end;
    }
    if (unknown_skipped_ > 0) {
      AddProblem(0, std::to_string(unknown_skipped_) +
                        " messages of unknown types skipped (a newer ULog version?)");
    }
    if (unsubscribed_data_ > 0) {
      AddProblem(
          0, std::to_string(unsubscribed_data_) + " data messages without a subscription skipped");
    }
    if (problems_dropped_ > 0) {
      AddProblem(0, std::to_string(problems_dropped_) + " more problems not listed");
    }
    return std::move(file_);
  }

 private:
  [[noreturn]] void Fail(std::size_t offset, const std::string& rule) const {
    throw ULogFormatError(name_, offset, rule);
  }

  void AddProblem(std::size_t offset, const std::string& what) {
    if (file_.problems.size() >= kMaxProblems) {
      ++problems_dropped_;
      return;
    }
    file_.problems.push_back({offset, what});
  }

  void Truncated(std::size_t offset, const std::string& what) {
    file_.truncated = true;
    AddProblem(offset, "truncated: " + what + "; the data before it is kept");
  }

  std::optional<std::size_t> FindSync(std::size_t from) const {
    if (from >= bytes_.size()) return std::nullopt;
    const std::string_view magic(reinterpret_cast<const char*>(kSyncMagic), sizeof(kSyncMagic));
    const std::size_t at = bytes_.find(magic, from);
    if (at == std::string_view::npos) return std::nullopt;
    return at + sizeof(kSyncMagic);
  }

  void ReadHeader() {
    if (bytes_.size() < kHeaderSize) {
      Fail(0, "not a ULog file: " + std::to_string(bytes_.size()) +
                  " bytes, shorter than the 16-byte header");
    }
    if (!LooksLikeULog(bytes_)) Fail(0, "not a ULog file: the header's magic bytes differ");
    file_.version = static_cast<unsigned char>(bytes_[7]);
    file_.start_timestamp = Load<std::uint64_t>(bytes_.data() + 8);
  }

  // Returns false for an unknown message type.
  bool Handle(char type, std::string_view bytes, std::size_t offset) {
    Payload payload(bytes);
    switch (type) {
      case 'B':
        FlagBits(payload, offset);
        return true;
      case 'F': {
        auto [name, fields] = ParseFormat(payload.Rest());
        formats_[name] = std::move(fields);
        return true;
      }
      case 'I': {
        auto [key, value] = ParseKeyValue(payload);
        file_.info[key] = value;
        return true;
      }
      case 'M': {
        const bool continued = payload.Read<std::uint8_t>() != 0;
        auto [key, value] = ParseKeyValue(payload);
        std::vector<ULogValue>& values = file_.multi_info[key];
        if (continued && !values.empty()) {
          values.back().text += value.text;
        } else {
          values.push_back(value);
        }
        return true;
      }
      case 'P': {
        auto [key, value] = ParseKeyValue(payload);
        if (!value.is_number) throw MalformedPayload{"parameter '" + key + "' is not a number"};
        if (seen_data_) {
          file_.parameter_changes.push_back({last_timestamp_, key, value.number});
        } else {
          file_.parameters[key] = value.number;
        }
        return true;
      }
      case 'Q': {
        const std::uint8_t kinds = payload.Read<std::uint8_t>();
        auto [key, value] = ParseKeyValue(payload);
        if (!value.is_number) throw MalformedPayload{"default '" + key + "' is not a number"};
        if (kinds & 1) file_.system_defaults[key] = value.number;
        if (kinds & 2) file_.airframe_defaults[key] = value.number;
        return true;
      }
      case 'A':
        Subscribe(payload);
        return true;
      case 'R':
        subscriptions_.erase(payload.Read<std::uint16_t>());
        return true;
      case 'D':
        Data(payload);
        return true;
      case 'L':
      case 'C': {
        ULogLoggedString s;
        s.level = payload.Read<std::uint8_t>();
        if (s.level >= '0' && s.level <= '7') s.level -= '0';
        if (type == 'C') s.tag = payload.Read<std::uint16_t>();
        s.timestamp = payload.Read<std::uint64_t>();
        s.text = CString(payload.Rest());
        file_.logged_strings.push_back(std::move(s));
        return true;
      }
      case 'S': {
        const std::string_view magic = payload.Take(sizeof(kSyncMagic));
        if (std::memcmp(magic.data(), kSyncMagic, sizeof(kSyncMagic)) != 0) {
          throw MalformedPayload{"sync message without the sync magic"};
        }
        ++file_.sync_messages;
        return true;
      }
      case 'O':
        file_.dropouts.push_back({last_timestamp_, payload.Read<std::uint16_t>()});
        return true;
      default:
        return false;
    }
  }

  void FlagBits(Payload& payload, std::size_t offset) {
    if (offset != kHeaderSize) Fail(offset, "the flag-bits message must come first");
    const std::string_view compat = payload.Take(8), incompat = payload.Take(8);
    file_.compat_flags.assign(compat.begin(), compat.end());
    file_.incompat_flags.assign(incompat.begin(), incompat.end());
    for (int i = 0; i < 3; ++i) {
      const std::uint64_t appended = payload.Read<std::uint64_t>();
      if (appended != 0) file_.appended_offsets.push_back(appended);
    }
    // Bit 0 of byte 0 is DATA_APPENDED; any other is unknown and means the
    // file cannot be parsed correctly (the specification's rule).
    if ((file_.incompat_flags[0] & ~1u) != 0 ||
        std::any_of(file_.incompat_flags.begin() + 1, file_.incompat_flags.end(),
                    [](std::uint8_t b) { return b != 0; })) {
      Fail(offset, "unknown incompatible flag set: the file needs a newer reader");
    }
    if ((file_.incompat_flags[0] & 1u) == 0) file_.appended_offsets.clear();
    std::sort(file_.appended_offsets.begin(), file_.appended_offsets.end());
  }

  // Flattens a format into numeric fields; returns the size in bytes.
  std::size_t Flatten(const std::string& format, const std::string& prefix, std::size_t offset,
                      int depth, std::vector<std::string>* names, std::vector<FlatField>* layout,
                      std::size_t* min_size, std::size_t* timestamp_offset) {
    if (depth > kMaxNesting) throw MalformedPayload{"formats nest deeper than 8 (a cycle?)"};
    const auto it = formats_.find(format);
    if (it == formats_.end()) throw MalformedPayload{"no format for '" + format + "'"};
    const std::size_t start = offset;
    for (const FormatField& field : it->second) {
      const bool padding = field.name.rfind("_padding", 0) == 0;
      const BasicInfo* basic = FindBasic(field.type);
      for (std::size_t i = 0; i < field.array_size; ++i) {
        const std::string name =
            prefix + field.name + (field.is_array ? "[" + std::to_string(i) + "]" : "");
        if (basic) {
          if (!padding && basic->type != Basic::kChar) {
            if (name == "timestamp") *timestamp_offset = offset;
            names->push_back(name);
            layout->push_back({offset, basic->type});
          }
          offset += basic->size;
        } else {
          offset += Flatten(field.type, name + ".", offset, depth + 1, names, layout, min_size,
                            timestamp_offset);
        }
        if (!padding) *min_size = std::max(*min_size, offset);
        if (offset > std::numeric_limits<std::uint16_t>::max()) {
          throw MalformedPayload{"format '" + format + "' is larger than a message can be"};
        }
      }
    }
    return offset - start;
  }

  void Subscribe(Payload& payload) {
    const int multi_id = payload.Read<std::uint8_t>();
    const std::uint16_t msg_id = payload.Read<std::uint16_t>();
    const std::string name = CString(payload.Rest());
    Subscription sub;
    std::vector<std::string> fields;
    std::size_t timestamp_offset = std::numeric_limits<std::size_t>::max();
    sub.full_size = Flatten(name, "", 0, 0, &fields, &sub.layout, &sub.min_size, &timestamp_offset);
    if (timestamp_offset == std::numeric_limits<std::size_t>::max()) {
      throw MalformedPayload{"topic '" + name + "' has no timestamp field"};
    }
    sub.timestamp_offset = timestamp_offset;
    sub.decode = !options_.decode_topics ||
                 std::find(options_.decode_topics->begin(), options_.decode_topics->end(), name) !=
                     options_.decode_topics->end();
    // A topic re-added after a removal continues its instance.
    auto same = std::find_if(file_.topics.begin(), file_.topics.end(), [&](const ULogTopic& t) {
      return t.name == name && t.multi_id == multi_id && t.fields == fields;
    });
    if (same == file_.topics.end()) {
      ULogTopic topic;
      topic.name = name;
      topic.multi_id = multi_id;
      topic.fields = std::move(fields);
      if (sub.decode) topic.values.resize(topic.fields.size());
      file_.topics.push_back(std::move(topic));
      sub.topic = file_.topics.size() - 1;
    } else {
      sub.topic = static_cast<std::size_t>(same - file_.topics.begin());
    }
    subscriptions_[msg_id] = std::move(sub);
  }

  void Data(Payload& payload) {
    const std::uint16_t msg_id = payload.Read<std::uint16_t>();
    const auto it = subscriptions_.find(msg_id);
    if (it == subscriptions_.end()) {
      ++unsubscribed_data_;  // skipped, as pyulog does: the header was sound
      return;
    }
    const Subscription& sub = it->second;
    const std::string_view data = payload.Rest();
    if (data.size() < sub.min_size || data.size() > sub.full_size) {
      throw MalformedPayload{"data of " + std::to_string(data.size()) + " bytes for '" +
                             file_.topics[sub.topic].name + "', which has " +
                             std::to_string(sub.min_size) + " to " + std::to_string(sub.full_size)};
    }
    ULogTopic& topic = file_.topics[sub.topic];
    const std::uint64_t timestamp = Load<std::uint64_t>(data.data() + sub.timestamp_offset);
    if (topic.samples == 0 || timestamp < topic.first_timestamp) {
      topic.first_timestamp = timestamp;
    }
    topic.last_timestamp = std::max(topic.last_timestamp, timestamp);
    ++topic.samples;
    if (sub.decode) {
      topic.timestamps.push_back(timestamp);
      for (std::size_t f = 0; f < sub.layout.size(); ++f) {
        topic.values[f].push_back(Decode(sub.layout[f].type, data.data() + sub.layout[f].offset));
      }
    }
    seen_data_ = true;
    last_timestamp_ = std::max(last_timestamp_, timestamp);
    file_.last_timestamp = last_timestamp_;
  }

  std::string_view bytes_;
  const std::string& name_;
  const ULogReadOptions& options_;
  ULogFile file_;
  std::map<std::string, std::vector<FormatField>> formats_;
  std::map<std::uint16_t, Subscription> subscriptions_;
  bool seen_data_ = false;
  std::uint64_t last_timestamp_ = 0;
  int unknown_skipped_ = 0;
  int unsubscribed_data_ = 0;
  int problems_dropped_ = 0;
};

}  // namespace

bool LooksLikeULog(std::string_view bytes) {
  return bytes.size() >= sizeof(kMagic) && std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) == 0;
}

bool ULogTopic::HasField(const std::string& field) const {
  return std::find(fields.begin(), fields.end(), field) != fields.end();
}

const std::vector<double>& ULogTopic::Field(const std::string& field) const {
  const auto it = std::find(fields.begin(), fields.end(), field);
  if (it == fields.end()) {
    throw std::out_of_range("topic '" + name + "' has no field '" + field + "'");
  }
  if (values.empty()) throw std::out_of_range("topic '" + name + "' was not decoded");
  return values[static_cast<std::size_t>(it - fields.begin())];
}

double ULogTopic::Rate() const {
  if (samples < 2 || last_timestamp <= first_timestamp) return 0.0;
  return 1e6 * static_cast<double>(samples - 1) /
         static_cast<double>(last_timestamp - first_timestamp);
}

const ULogTopic* ULogFile::FindTopic(const std::string& name, int multi_id) const {
  for (const ULogTopic& topic : topics) {
    if (topic.name == name && topic.multi_id == multi_id) return &topic;
  }
  return nullptr;
}

std::optional<double> ULogFile::Parameter(const std::string& name, std::uint64_t timestamp) const {
  std::optional<double> value;
  if (const auto it = parameters.find(name); it != parameters.end()) value = it->second;
  for (const ULogParameterChange& change : parameter_changes) {
    if (change.name == name && change.timestamp <= timestamp) value = change.value;
  }
  return value;
}

double ULogFile::Duration() const {
  // As pyulog: from the header's start to the last data timestamp.
  return last_timestamp > start_timestamp
             ? 1e-6 * static_cast<double>(last_timestamp - start_timestamp)
             : 0.0;
}

ULogFile ParseULog(std::string_view bytes, const std::string& source_name,
                   const ULogReadOptions& options) {
  return Parser(bytes, source_name, options).Parse();
}

ULogFile ReadULog(const std::string& path, const ULogReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ULogFormatError(path, 0, "cannot open the file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ULogFormatError(path, 0, "error while reading the file");
  return ParseULog(bytes, path, options);
}

}  // namespace proxima
