// The NMPC step by step: its options (with the QP solver's), a ceiling it
// predicts under, and the controller's real-time phases.
#include <optional>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "proxima/control/nonlinear_mpc.h"
#include "proxima/models/ceiling_thrust_gain.h"

namespace py = pybind11;

namespace proxima::python {
namespace {

// IndexError beyond the plan's nodes.
void CheckNode(int k, int last) {
  if (k < 0 || k > last) {
    throw py::index_error("node " + std::to_string(k) + " is outside 0.." + std::to_string(last));
  }
}

void BindQpOptions(py::module_& m) {
  py::class_<QpOptions>(m, "QpOptions",
                        R"(Options of the NMPC's structured QP solver (NmpcOptions.qp).

warm_start: start from the last solution's active bounds, changed as a primal-dual active-set
method changes them within active_set_budget full Riccati recursions before the interior point
runs (0: the set as remembered or nothing); polish: the interior point's solution replaced by its
active set's exact one where that is optimal.)")
      .def(py::init<>())
      .def_readwrite("max_iterations", &QpOptions::max_iterations,
                     "interior-point iterations at most")
      .def_readwrite("tolerance", &QpOptions::tolerance,
                     "on the KKT residuals, relative to 1 + the largest linear term")
      .def_readwrite("polish", &QpOptions::polish)
      .def_readwrite("warm_start", &QpOptions::warm_start)
      .def_readwrite("active_set_budget", &QpOptions::active_set_budget);
}

void BindCeiling(py::module_& m) {
  py::class_<CeilingKnowledge>(m, "CeilingKnowledge", R"(A ceiling the NMPC predicts under.

Its world height [m], the proximity model of each rotor's thrust gain (ceiling_model: none,
momentum or stress; alpha, e.g. from calibrate(fit=["ceiling_alpha"])), the rotor radius and arm
length [m]. Checked by NonlinearMpc.set_ceiling (ValueError with the rule).)")
      .def(py::init([](double height, double alpha, const std::string& ceiling_model,
                       double rotor_radius, double arm_length) {
             CeilingKnowledge c;
             c.height = height;
             c.proximity.alpha = alpha;
             c.proximity.ceiling_model = ParseCeilingModel(ceiling_model);
             c.rotor_radius = rotor_radius;
             c.arm_length = arm_length;
             return c;
           }),
           py::arg("height"), py::arg("alpha") = ProximityEffectOptions().alpha,
           py::arg("ceiling_model") = CeilingModelName(ProximityEffectOptions().ceiling_model),
           py::arg("rotor_radius") = CeilingKnowledge().rotor_radius,
           py::arg("arm_length") = CeilingKnowledge().arm_length)
      .def_readwrite("height", &CeilingKnowledge::height)
      .def_property(
          "alpha", [](const CeilingKnowledge& c) { return c.proximity.alpha; },
          [](CeilingKnowledge& c, double alpha) { c.proximity.alpha = alpha; })
      .def_property(
          "ceiling_model",
          [](const CeilingKnowledge& c) { return CeilingModelName(c.proximity.ceiling_model); },
          [](CeilingKnowledge& c, const std::string& n) {
            c.proximity.ceiling_model = ParseCeilingModel(n);
          })
      .def_readwrite("rotor_radius", &CeilingKnowledge::rotor_radius)
      .def_readwrite("arm_length", &CeilingKnowledge::arm_length);
  m.def(
      "ceiling_thrust_gain",
      [](const CeilingKnowledge& c, double z, double roll, double pitch) {
        return CeilingThrustGain(c, z, roll, pitch);
      },
      py::arg("ceiling"), py::arg("z"), py::arg("roll") = 0.0, py::arg("pitch") = 0.0,
      "The collective thrust's gain under the ceiling at the centre height z [m] and the roll and "
      "pitch [rad]: an estimator's thrust measurement is the command times it.");
}

}  // namespace

void BindNmpc(py::module_& m) {
  BindQpOptions(m);
  BindCeiling(m);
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
      .def_readwrite("qp", &NmpcOptions::qp, "the QP solver's options (QpOptions)")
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
      .def_readonly("constraints_active", &NmpcSummary::constraints_active,
                    "a bound binds (qp_iterations 0: the active set solved it)")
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
            CheckNode(k, n.horizon());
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
      .def("set_ceiling", &NonlinearMpc::SetCeiling, py::arg("ceiling"),
           "Predicts under a known ceiling (CeilingKnowledge; None for the force alone); the "
           "force to set is then the one the ceiling does not explain. ValueError for an invalid "
           "ceiling.")
      .def_property_readonly("has_ceiling", &NonlinearMpc::HasCeiling)
      .def("reset", &NonlinearMpc::Reset)
      .def(
          "predicted_state",
          [](const NonlinearMpc& n, int k) -> State {
            CheckNode(k, n.horizon());
            return n.PredictedState(k);
          },
          py::arg("k"), "[p, v] of node k (0..horizon) of the current plan.")
      .def(
          "planned_input",
          [](const NonlinearMpc& n, int k) -> Eigen::Vector4d {
            CheckNode(k, n.horizon() - 1);
            return n.PlannedInput(k);
          },
          py::arg("k"), "The input of interval k (0..horizon-1) of the current plan.")
      .def_property_readonly("horizon", &NonlinearMpc::horizon)
      .def_property_readonly("options", &NonlinearMpc::options);
}

}  // namespace proxima::python
