#include "proxima/models/string_printf.h"

#include <cstdarg>
#include <cstdio>

namespace proxima {
namespace {

void AppendV(std::string* text, const char* format, va_list arguments) {
  va_list copy;
  va_copy(copy, arguments);
  const int size = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  if (size <= 0) return;
  const std::size_t old_size = text->size();
  text->resize(old_size + static_cast<std::size_t>(size) + 1);
  std::vsnprintf(text->data() + old_size, static_cast<std::size_t>(size) + 1, format, arguments);
  text->resize(old_size + static_cast<std::size_t>(size));  // drop the terminator
}

}  // namespace

std::string StringPrintf(const char* format, ...) {
  std::string text;
  va_list arguments;
  va_start(arguments, format);
  AppendV(&text, format, arguments);
  va_end(arguments);
  return text;
}

void StringAppendF(std::string* text, const char* format, ...) {
  va_list arguments;
  va_start(arguments, format);
  AppendV(text, format, arguments);
  va_end(arguments);
}

}  // namespace proxima
