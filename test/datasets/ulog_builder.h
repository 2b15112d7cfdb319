// Writes small ULog files byte by byte, for tests that need known content.
#ifndef PROXIMA_TEST_DATASETS_ULOG_BUILDER_H_
#define PROXIMA_TEST_DATASETS_ULOG_BUILDER_H_

#include <cstdint>
#include <cstring>
#include <string>

namespace proxima::testing {

template <typename T>
std::string Bytes(T value) {
  std::string out(sizeof(T), '\0');
  std::memcpy(out.data(), &value, sizeof(T));
  return out;
}

class ULogBuilder {
 public:
  explicit ULogBuilder(std::uint8_t version = 1, std::uint64_t start = 1000) {
    bytes_ = std::string("ULog\x01\x12\x35", 7) + static_cast<char>(version) + Bytes(start);
  }
  void Message(char type, const std::string& payload) {
    bytes_ += Bytes(static_cast<std::uint16_t>(payload.size())) + type + payload;
  }
  void FlagBits(std::uint8_t incompat0 = 0, std::uint64_t appended = 0,
                std::uint8_t incompat1 = 0) {
    std::string incompat(8, '\0');
    incompat[0] = static_cast<char>(incompat0);
    incompat[1] = static_cast<char>(incompat1);
    Message('B', std::string(8, '\0') + incompat + Bytes(appended) + Bytes<std::uint64_t>(0) +
                     Bytes<std::uint64_t>(0));
  }
  void Format(const std::string& text) { Message('F', text); }
  void Info(const std::string& type_and_key, const std::string& value) {
    Message('I', static_cast<char>(type_and_key.size()) + type_and_key + value);
  }
  void MultiInfo(bool continued, const std::string& type_and_key, const std::string& value) {
    Message('M', std::string(1, continued ? 1 : 0) + static_cast<char>(type_and_key.size()) +
                     type_and_key + value);
  }
  void Parameter(const std::string& name, float value) {
    const std::string key = "float " + name;
    Message('P', static_cast<char>(key.size()) + key + Bytes(value));
  }
  void DefaultParameter(std::uint8_t kinds, const std::string& name, std::int32_t value) {
    const std::string key = "int32_t " + name;
    Message('Q', std::string(1, static_cast<char>(kinds)) + static_cast<char>(key.size()) + key +
                     Bytes(value));
  }
  void Subscribe(std::uint8_t multi_id, std::uint16_t msg_id, const std::string& name) {
    Message('A', std::string(1, static_cast<char>(multi_id)) + Bytes(msg_id) + name);
  }
  void Unsubscribe(std::uint16_t msg_id) { Message('R', Bytes(msg_id)); }
  void Data(std::uint16_t msg_id, const std::string& fields) {
    Message('D', Bytes(msg_id) + fields);
  }
  void Logged(std::uint8_t level, std::uint64_t timestamp, const std::string& text) {
    Message('L', std::string(1, static_cast<char>(level)) + Bytes(timestamp) + text);
  }
  void Tagged(std::uint8_t level, std::uint16_t tag, std::uint64_t timestamp,
              const std::string& text) {
    Message('C', std::string(1, static_cast<char>(level)) + Bytes(tag) + Bytes(timestamp) + text);
  }
  void Sync() { Message('S', "\x2F\x73\x13\x20\x25\x0C\xBB\x12"); }
  void Dropout(std::uint16_t ms) { Message('O', Bytes(ms)); }
  void Raw(const std::string& bytes) { bytes_ += bytes; }

  const std::string& bytes() const { return bytes_; }
  std::size_t size() const { return bytes_.size(); }

 private:
  std::string bytes_;
};

}  // namespace proxima::testing

#endif  // PROXIMA_TEST_DATASETS_ULOG_BUILDER_H_
