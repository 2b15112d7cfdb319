// The real-time pieces: the force estimators and the NMPC, step by step.
#include <memory>
#include <optional>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "proxima/control/nonlinear_mpc.h"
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

// IndexError beyond the plan's nodes.
void CheckNode(const NonlinearMpc&, int k, int last) {
  if (k < 0 || k > last) {
    throw py::index_error("node " + std::to_string(k) + " is outside 0.." + std::to_string(last));
  }
}

void BindNmpc(py::module_& m) {
  py::class_<NmpcOptions>(m, "NmpcOptions", R"(Options of the NMPC (weights on squared errors;
thrust in units of m g). Checked by NonlinearMpc's constructor (ValueError with the rule).)")
      .def(py::init<>())
      .def_static("paper", &PaperNmpcOptions, "Table II of the paper.")
      .def_readwrite("horizon", &NmpcOptions::horizon)
      .def_readwrite("dt", &NmpcOptions::dt)
      .def_readwrite("integrator_steps", &NmpcOptions::integrator_steps)
      .def_readwrite("state_weight", &NmpcOptions::state_weight)
      .def_readwrite("terminal_weight", &NmpcOptions::terminal_weight)
      .def_readwrite("input_weight", &NmpcOptions::input_weight)
      .def_readwrite("min_thrust", &NmpcOptions::min_thrust)
      .def_readwrite("max_thrust", &NmpcOptions::max_thrust)
      .def_readwrite("max_tilt", &NmpcOptions::max_tilt)
      .def_readwrite("max_yaw_error", &NmpcOptions::max_yaw_error)
      .def_readwrite("state_lower", &NmpcOptions::state_lower)
      .def_readwrite("state_upper", &NmpcOptions::state_upper)
      .def_readwrite("state_bound_l1", &NmpcOptions::state_bound_l1)
      .def_readwrite("state_bound_l2", &NmpcOptions::state_bound_l2)
      .def_readwrite("max_sqp_iterations", &NmpcOptions::max_sqp_iterations)
      .def_readwrite("sqp_tolerance", &NmpcOptions::sqp_tolerance)
      .def_property(
          "nominal_input",
          [](const NmpcOptions& o) {
            return o.nominal_input == NominalInput::kHover ? "hover" : "equilibrium";
          },
          [](NmpcOptions& o, const std::string& n) { o.nominal_input = ParseNominalInput(n); })
      .def_property(
          "input_weight_order",
          [](const NmpcOptions& o) {
            return o.input_weight_order == InputWeightOrder::kPaper ? "paper" : "symmetric";
          },
          [](NmpcOptions& o, const std::string& n) {
            o.input_weight_order = ParseInputWeightOrder(n);
          });

  py::class_<NmpcSummary>(m, "NmpcStep", "What a feedback step returns.")
      .def_property_readonly("status",
                             [](const NmpcSummary& s) { return NmpcStatusName(s.status); })
      .def_property_readonly("qp_status",
                             [](const NmpcSummary& s) { return QpStatusName(s.qp_status); })
      .def_readonly("input", &NmpcSummary::input, "[thrust N, roll, pitch, yaw rad] to apply")
      .def_readonly("fallback_used", &NmpcSummary::fallback_used)
      .def_readonly("constraints_active", &NmpcSummary::constraints_active)
      .def_readonly("sqp_iterations", &NmpcSummary::sqp_iterations)
      .def_readonly("qp_iterations", &NmpcSummary::qp_iterations)
      .def_readonly("step_norm", &NmpcSummary::step_norm);

  using State = NonlinearMpc::State;
  py::class_<NonlinearMpc>(m, "NonlinearMpc", R"(The Gauss-Newton real-time-iteration NMPC.

Call preparation() between samples and feedback(x) when the state [p, v] arrives.)")
      .def(
          py::init([](const NmpcOptions& options, double mass, double horizontal, double vertical) {
            return NonlinearMpc(options, mass, {horizontal, vertical});
          }),
          py::arg("options"), py::arg("mass"), py::arg("drag_horizontal") = 0.0,
          py::arg("drag_vertical") = 0.0,
          "For a vehicle of `mass` [kg] and rotor drag [N s/m], which it predicts; ValueError "
          "for invalid options.")
      .def("set_setpoint", &NonlinearMpc::SetSetpoint, py::arg("state"), py::arg("yaw") = 0.0,
           "The same reference [p, v] and yaw at every node.")
      .def(
          "set_reference",
          [](NonlinearMpc& n, int k, const State& x, double yaw) {
            CheckNode(n, k, n.horizon());
            n.SetReference(k, x, yaw);
          },
          py::arg("k"), py::arg("state"), py::arg("yaw"), "The reference of node k (0..horizon).")
      .def("set_force", &NonlinearMpc::SetForce, py::arg("force"),
           "The external force held over the horizon (world frame) [N].")
      .def("preparation", &NonlinearMpc::Preparation, py::call_guard<py::gil_scoped_release>(),
           "Shifts the last solution and linearises along it.")
      .def(
          "feedback", [](NonlinearMpc& n, const State& x) { return n.Feedback(x); }, py::arg("x"),
          py::call_guard<py::gil_scoped_release>(),
          "Solves for the measured state [p, v] and returns the step (NmpcStep).")
      .def("reset", &NonlinearMpc::Reset)
      .def(
          "predicted_state",
          [](const NonlinearMpc& n, int k) -> State {
            CheckNode(n, k, n.horizon());
            return n.PredictedState(k);
          },
          py::arg("k"), "[p, v] of node k (0..horizon) of the current plan.")
      .def(
          "planned_input",
          [](const NonlinearMpc& n, int k) -> Eigen::Vector4d {
            CheckNode(n, k, n.horizon() - 1);
            return n.PlannedInput(k);
          },
          py::arg("k"), "The input of interval k (0..horizon-1) of the current plan.")
      .def_property_readonly("horizon", &NonlinearMpc::horizon)
      .def_property_readonly("options", &NonlinearMpc::options);
}

}  // namespace

void BindRealTime(py::module_& m) {
  BindEstimatorUpdate(m);
  BindEstimator<EstimatorKind::kMhe>(
      m, "MovingHorizonEstimator",
      "The moving-horizon estimator of the external force (the options' force model).");
  BindEstimator<EstimatorKind::kEkf>(m, "EkfForceObserver",
                                     "The EKF force observer (the options' force model).");
  BindNmpc(m);
}

}  // namespace proxima::python
