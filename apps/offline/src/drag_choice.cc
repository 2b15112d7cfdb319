#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "proxima/models/string_printf.h"
#include "proxima/offline/log_file_estimation.h"

namespace proxima {
namespace {

// A whole non-negative finite number, or nothing.
bool ParseCoefficient(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size() && std::isfinite(*value) && *value >= 0.0;
}

}  // namespace

DragChoice ParseDragChoice(const std::string& text) {
  DragChoice choice;
  if (text == "auto") return choice;
  if (text == "none") {
    choice.source = DragChoice::Source::kNone;
    return choice;
  }
  choice.source = DragChoice::Source::kGiven;
  const std::size_t comma = text.find(',');
  const bool ok = comma == std::string::npos
                      ? ParseCoefficient(text, &choice.given.horizontal)
                      : ParseCoefficient(text.substr(0, comma), &choice.given.horizontal) &&
                            ParseCoefficient(text.substr(comma + 1), &choice.given.vertical);
  if (!ok) {
    throw std::invalid_argument("drag: '" + text +
                                "' is not auto, none, K or KH,KV (coefficients >= 0 N s/m)");
  }
  if (comma == std::string::npos) choice.given.vertical = choice.given.horizontal;
  return choice;
}

std::string DragChoiceName(const DragChoice& choice) {
  switch (choice.source) {
    case DragChoice::Source::kAuto:
      return "auto";
    case DragChoice::Source::kNone:
      return "none";
    case DragChoice::Source::kGiven:
      break;
  }
  return StringPrintf("%.17g,%.17g", choice.given.horizontal, choice.given.vertical);
}

}  // namespace proxima
