// libFuzzer target: the v1 CSV reader (both its strict and relaxed rules)
// must never crash on any bytes; bad input is a LogFormatError.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "proxima/datasets/csv_log.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const bool relaxed : {false, true}) {
    proxima::CsvReadOptions options;
    options.throttle_may_replace_thrust = relaxed;
    std::istringstream in(text);
    try {
      const proxima::FlightLog log = proxima::ParseCsvLog(in, "fuzz.csv", options);
      std::ostringstream out;
      proxima::WriteCsvLog(log, out);  // what was read can be written
    } catch (const proxima::LogFormatError&) {
    }
  }
  return 0;
}
