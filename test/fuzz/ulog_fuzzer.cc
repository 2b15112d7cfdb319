// libFuzzer target: the ULog reader and the mapping to the v1 schema must
// never crash, hang or touch memory they do not own, whatever the bytes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/ulog.h"
#include "proxima/datasets/ulog_flight_log.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const proxima::ULogFile file = proxima::ParseULog(bytes, "fuzz.ulg");
    proxima::ULogToFlightLog(file, "fuzz.ulg");
  } catch (const proxima::ULogFormatError&) {
    // an unreadable file: the expected outcome for most inputs
  } catch (const proxima::LogFormatError&) {
    // readable, but without the topics a flight log needs
  }
  return 0;
}
