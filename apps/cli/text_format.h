#ifndef PROXIMA_APPS_CLI_TEXT_FORMAT_H_
#define PROXIMA_APPS_CLI_TEXT_FORMAT_H_

#include <cstdio>
#include <string>

namespace proxima::cli {

/// One number printf-formatted, e.g. Format("%.3f", 1.4) == "1.400".
inline std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_TEXT_FORMAT_H_
