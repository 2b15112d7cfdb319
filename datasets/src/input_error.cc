#include "proxima/datasets/input_error.h"

namespace proxima {

namespace {

// "file:line:column: rule", without the parts that are not known (0).
std::string AtPosition(const std::string& file, int line, int column, const std::string& rule) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  if (line > 0 && column > 0) where += ":" + std::to_string(column);
  return where + ": " + rule;
}

}  // namespace

InputError::InputError(const std::string& file, int line, int column, const std::string& rule)
    : std::runtime_error(AtPosition(file, line, column, rule)),
      file_(file),
      line_(line),
      column_(column),
      rule_(rule) {}

InputError::InputError(const std::string& file, std::uint64_t byte_offset, const std::string& rule)
    : std::runtime_error(file + ": byte " + std::to_string(byte_offset) + ": " + rule),
      file_(file),
      byte_offset_(byte_offset),
      rule_(rule) {}

}  // namespace proxima
