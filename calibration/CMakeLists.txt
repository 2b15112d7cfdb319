find_package(NLopt REQUIRED)
proxima_add_library(calibration
  SOURCES
    src/calibrate.cc
    src/calibration_data.cc
    src/prediction_error.cc
    src/vehicle_calibration.cc
  DEPENDS proxima::models proxima::datasets proxima::estimation NLopt::nlopt)
