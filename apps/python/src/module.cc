// The C++ core of the `proxima` Python package (apps/python/proxima).
#include "bindings.h"

PYBIND11_MODULE(_proxima, m) {
  m.doc() = "proxima's C++ library: logs, estimation, control, simulation, calibration";
  proxima::python::BindErrors(m);
  proxima::python::BindLogs(m);
  proxima::python::BindEstimatorOptions(m);
  proxima::python::BindEstimate(m);
  proxima::python::BindRealTime(m);
  proxima::python::BindNmpc(m);
  proxima::python::BindFlights(m);
  proxima::python::BindCalibration(m);
}
