# No precompiled headers: the readers use neither Eigen nor Jets, and the
# fuzz build instruments them with flags that no shared header set fits.
proxima_add_library(datasets NO_PRECOMPILED_HEADERS
  SOURCES
    src/csv_log.cc
    src/flight_log.cc
    src/flight_log_schema.cc
    src/hover_throttle.cc
    src/input_error.cc
    src/log_info.cc
    src/read_flight_log.cc
    src/ulog_flight_log.cc
    src/ulog_reader.cc
  DEPENDS proxima::models)
