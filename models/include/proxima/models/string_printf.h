#ifndef PROXIMA_MODELS_STRING_PRINTF_H_
#define PROXIMA_MODELS_STRING_PRINTF_H_

#include <string>

namespace proxima {

/// printf into a std::string, for the reports that result types return
/// (FullReport()), so every front end prints the same words.
[[gnu::format(printf, 1, 2)]] std::string StringPrintf(const char* format, ...);

/// Appends printf output to *text.
[[gnu::format(printf, 2, 3)]] void StringAppendF(std::string* text, const char* format, ...);

}  // namespace proxima

#endif  // PROXIMA_MODELS_STRING_PRINTF_H_
