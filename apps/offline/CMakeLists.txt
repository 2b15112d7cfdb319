proxima_add_library(offline
  SOURCES src/log_estimation.cc
  DEPENDS proxima::estimation proxima::datasets)
