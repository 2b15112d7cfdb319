// Shared pieces of the _proxima extension: one Bind* function per source
// file, and the log type that estimates and simulations return.
#ifndef PROXIMA_APPS_PYTHON_BINDINGS_H_
#define PROXIMA_APPS_PYTHON_BINDINGS_H_

#include <memory>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "proxima/datasets/flight_log.h"
#include "proxima/models/statistics.h"

namespace proxima::python {

/// A flight log as Python sees it: the columns, the metadata, and what
/// reading it noted (ULog conversion, thrust source). Held by shared_ptr so
/// column views can keep it alive.
struct PyLog {
  FlightLog log;
  std::vector<std::string> notes;
  std::string path;  ///< where it was read from; empty for a result's table
};
using PyLogPtr = std::shared_ptr<PyLog>;

PyLogPtr MakeLog(FlightLog log, std::vector<std::string> notes = {}, std::string path = {});

/// {"median": .., "p99": .., "max": .., "count": ..} [s].
pybind11::dict PercentilesDict(const Percentiles& p);

void BindErrors(pybind11::module_& m);
void BindLogs(pybind11::module_& m);
void BindEstimatorOptions(pybind11::module_& m);
void BindEstimate(pybind11::module_& m);
void BindRealTime(pybind11::module_& m);
void BindNmpc(pybind11::module_& m);
void BindFlights(pybind11::module_& m);
void BindCalibration(pybind11::module_& m);

}  // namespace proxima::python

#endif  // PROXIMA_APPS_PYTHON_BINDINGS_H_
