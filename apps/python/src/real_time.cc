// The real-time force estimators, sample by sample.
#include <memory>
#include <optional>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "proxima/estimation/force_estimator.h"

namespace py = pybind11;

namespace proxima::python {
namespace {

// One estimator of a kind chosen at construction, as ForceEstimator holds it.
template <EstimatorKind kKind>
struct Estimator {
  Estimator(double mass, const EstimatorOptions& given, double drag_horizontal,
            double drag_vertical)
      : options(given),
        estimator(MakeForceEstimator(kKind, given, mass, {drag_horizontal, drag_vertical})) {}
  EstimatorOptions options;
  std::unique_ptr<ForceEstimator> estimator;
};

template <EstimatorKind kKind>
void BindEstimator(py::module_& m, const char* name, const char* doc) {
  using E = Estimator<kKind>;
  py::class_<E>(m, name, doc)
      .def(py::init<double, const EstimatorOptions&, double, double>(), py::arg("mass"),
           py::arg("options"), py::arg("drag_horizontal") = 0.0, py::arg("drag_vertical") = 0.0,
           "For a vehicle of `mass` [kg] and rotor drag along body x, y and along body z "
           "[N s/m] (in the model: the estimated force is the rest); ValueError for options "
           "that do not fit the model.")
      .def(
          "update",
          [](E& e, double time, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
             double thrust, const Eigen::Vector3d& attitude,
             std::optional<Eigen::Vector3d> specific_force, bool has_position, bool has_velocity,
             bool thrust_reliable) {
            FlightSample s;
            s.position = position;
            s.velocity = velocity;
            s.thrust = thrust;
            s.attitude = attitude;
            s.has_position = has_position;
            s.has_velocity = has_velocity;
            s.thrust_reliable = thrust_reliable;
            if (specific_force) {
              s.specific_force = *specific_force;
              s.has_specific_force = true;
            }
            py::gil_scoped_release release;
            return e.estimator->Update(time, s);
          },
          py::arg("time"), py::arg("position"), py::arg("velocity"), py::arg("thrust"),
          py::arg("attitude"), py::arg("specific_force") = py::none(),
          py::arg("has_position") = true, py::arg("has_velocity") = true,
          py::arg("thrust_reliable") = true,
          "Adds a sample (world z up; attitude roll, pitch, yaw [rad]; thrust [N]) and returns "
          "the newest estimate (EstimatorUpdate).")
      .def(
          "reset", [](E& e) { e.estimator->Reset(); }, "Forgets everything.")
      .def_readonly("options", &E::options);
}

void BindEstimatorUpdate(py::module_& m) {
  py::class_<EstimatorSummary>(m, "EstimatorUpdate", "The newest estimate of an update.")
      .def_property_readonly(
          "status", [](const EstimatorSummary& s) { return EstimatorStatusName(s.status); },
          "converged, iteration_limit, reset or solver_failure")
      .def_property_readonly("message", [](const EstimatorSummary& s) { return s.message.str(); })
      .def_readonly("time", &EstimatorSummary::time)
      .def_property_readonly(
          "state", [](const EstimatorSummary& s) { return Eigen::VectorXd(s.state); },
          "[p, v, F, ...] of the newest node")
      .def_property_readonly(
          "force",
          [](const EstimatorSummary& s) {
            return Eigen::Vector3d(s.state.segment<3>(state::kForce));
          },
          "the external force, world frame [N]")
      .def_property_readonly("input",
                             [](const EstimatorSummary& s) { return Eigen::VectorXd(s.input); })
      .def_property_readonly(
          "covariance", [](const EstimatorSummary& s) { return Eigen::MatrixXd(s.covariance); },
          "of the newest state; empty unless options.compute_covariance")
      .def_readonly("on_bound", &EstimatorSummary::on_bound)
      .def_readonly("iterations", &EstimatorSummary::iterations)
      .def_readonly("window_size", &EstimatorSummary::window_size)
      .def_readonly("solve_time", &EstimatorSummary::solve_time);
}

}  // namespace

void BindRealTime(py::module_& m) {
  BindEstimatorUpdate(m);
  BindEstimator<EstimatorKind::kMhe>(
      m, "MovingHorizonEstimator",
      "The moving-horizon estimator of the external force (the options' force model).");
  BindEstimator<EstimatorKind::kEkf>(m, "EkfForceObserver",
                                     "The EKF force observer (the options' force model).");
}

}  // namespace proxima::python
