// proxima.calibrate: the library's CalibrateLogFiles job.
#include <map>
#include <utility>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "proxima/offline/log_file_calibration.h"
#include "proxima/offline/vehicle_file.h"

namespace py = pybind11;

namespace proxima::python {
namespace {

// Names to parameters, for the keyword arguments' dictionaries.
template <class Value>
std::map<CalibrationParameter, Value> ByParameter(const std::map<std::string, Value>& named) {
  std::map<CalibrationParameter, Value> out;
  for (const auto& [name, value] : named) out[ParseCalibrationParameter(name)] = value;
  return out;
}

py::dict PerParameter(const std::array<double, kNumCalibrationParameters>& values) {
  py::dict d;
  for (int i = 0; i < kNumCalibrationParameters; ++i) {
    d[CalibrationParameterName(static_cast<CalibrationParameter>(i)).c_str()] = values[i];
  }
  return d;
}

py::dict VehicleDict(const VehicleParameters& v) {
  py::dict d;
  d["mass"] = v.mass;
  d["drag_horizontal"] = v.drag.horizontal;
  d["drag_vertical"] = v.drag.vertical;
  d["throttle_max_thrust"] = v.thrust_model.max_thrust;
  d["throttle_curve"] = v.thrust_model.curve;
  d["arm_length"] = v.arm_length;
  d["rotor_radius"] = v.rotor_radius;
  d["top_offset"] = v.top_offset;
  return d;
}

py::dict Calibrate(const std::vector<std::string>& paths, const std::vector<std::string>& fit,
                   std::optional<double> mass, const std::string& vehicle,
                   const std::map<std::string, double>& fixed,
                   const std::map<std::string, std::pair<double, double>>& priors,
                   const std::map<std::string, std::pair<double, double>>& bounds,
                   const std::vector<double>& payloads, const std::string& objective,
                   const std::string& algorithm, bool global_start, bool hover_shortcut,
                   const std::string& output) {
  LogFileCalibrationOptions o;
  o.vehicle = ReadVehicleSource(vehicle, mass, "the mass argument");
  o.fit.clear();
  for (const std::string& name : fit) o.fit.push_back(ParseCalibrationParameter(name));
  o.fixed = ByParameter(fixed);
  o.priors = ByParameter(priors);
  o.bounds = ByParameter(bounds);
  o.payloads = payloads;
  o.settings.objective = ParseCalibrationObjective(objective);
  o.settings.algorithm = ParseCalibrationAlgorithm(algorithm);
  o.settings.global_start = global_start;
  o.hover_shortcut = hover_shortcut;
  LogFileCalibration c;
  {
    py::gil_scoped_release release;
    c = CalibrateLogFiles(paths, o);
  }
  const CalibrationResult& r = c.result;
  py::dict out;
  out["status"] = CalibrationStatusName(r.status);
  out["message"] = r.message;
  out["usable"] = r.IsUsable();
  out["values"] = PerParameter(r.values);
  out["sigmas"] = PerParameter(r.sigmas);
  std::vector<std::string> fitted;
  for (const CalibrationParameter p : r.fitted) fitted.push_back(CalibrationParameterName(p));
  out["fitted"] = fitted;
  out["correlation"] = r.correlation;
  out["reduced_chi_square"] = r.reduced_chi_square;
  out["rms_position_error"] = r.rms_position_error;
  out["rms_velocity_error"] = r.rms_velocity_error;
  out["at_bounds"] = r.at_bounds;
  out["report"] = c.FullReport();
  out["notes"] = c.notes;
  out["vehicle"] = VehicleDict(c.Vehicle());
  if (!output.empty() && !c.ReasonNotToWrite(/*force_write=*/false)) {
    WriteVehicleFile(output, c.Vehicle(), c.VehicleFileComments());
  }
  return out;
}

}  // namespace

void BindCalibration(py::module_& m) {
  m.def("_calibrate", &Calibrate, py::arg("paths"), py::arg("fit"), py::arg("mass"),
        py::arg("vehicle"), py::arg("fixed"), py::arg("priors"), py::arg("bounds"),
        py::arg("payloads"), py::arg("objective"), py::arg("algorithm"), py::arg("global_start"),
        py::arg("hover_shortcut"), py::arg("output"));
}

}  // namespace proxima::python
