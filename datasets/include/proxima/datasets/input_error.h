#ifndef PROXIMA_DATASETS_INPUT_ERROR_H_
#define PROXIMA_DATASETS_INPUT_ERROR_H_

#include <cstdint>
#include <stdexcept>
#include <string>

namespace proxima {

/// A bad input file: a flight log, a vehicle or configuration file. It says
/// where: a text position ("file:line:column: rule", 1-based; a part that is
/// 0, "not at one place", is left out: "file:line: rule", "file: rule") or,
/// for a binary file, a byte offset ("file: byte N: rule"). Catch this one
/// type for every malformed input.
class InputError : public std::runtime_error {
 public:
  /// At a text position.
  InputError(const std::string& file, int line, int column, const std::string& rule);
  /// At a byte of a binary file.
  InputError(const std::string& file, std::uint64_t byte_offset, const std::string& rule);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  /// The byte offset for a binary file; 0 for a text position.
  std::uint64_t byte_offset() const { return byte_offset_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string file_;
  int line_ = 0, column_ = 0;
  std::uint64_t byte_offset_ = 0;
  std::string rule_;
};

/// A malformed flight log (CSV, or a ULog that lacks what the conversion
/// needs), at a text position.
class LogFormatError : public InputError {
 public:
  using InputError::InputError;
};

/// A malformed ULog file, at a byte offset.
class ULogFormatError : public InputError {
 public:
  ULogFormatError(const std::string& file, std::uint64_t offset, const std::string& rule)
      : InputError(file, offset, rule) {}
  std::uint64_t offset() const { return byte_offset(); }
};

}  // namespace proxima

#endif  // PROXIMA_DATASETS_INPUT_ERROR_H_
