#include "proxima/datasets/input_error.h"

namespace proxima {

InputError::InputError(const std::string& file, int line, int column, const std::string& rule)
    : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         rule),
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
