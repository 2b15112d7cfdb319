// EstimatorOptions: the MHE's and the EKF's tuning, field by field.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "proxima/estimation/estimator_options.h"

namespace py = pybind11;

namespace proxima::python {
namespace {

// A field named by an enum's text, parsed (ValueError naming the choices).
template <class Enum>
void EnumProperty(py::class_<EstimatorOptions>& c, const char* name, Enum EstimatorOptions::*field,
                  std::string (*to_name)(Enum), Enum (*parse)(const std::string&),
                  const char* doc) {
  c.def_property(
      name, [field, to_name](const EstimatorOptions& o) { return to_name(o.*field); },
      [field, parse](EstimatorOptions& o, const std::string& text) { o.*field = parse(text); },
      doc);
}

}  // namespace

void BindEstimatorOptions(py::module_& m) {
  py::class_<EstimatorOptions> c(m, "EstimatorOptions", R"(Options of the MHE and the EKF.

Weights are inverse variances on squared residuals. State vectors follow the force model:
[p, v, F] (9), [p, v, F, dF] (12, force-rate) or [p, v, F, b] (12, with the accelerometer).
Setting force_model or accelerometer resizes them as the config file does. Checked against
the model by the estimators' constructors (ValueError with the rule).)");
  c.def(py::init(
            [](const std::string& preset, double mass) { return EstimatorPreset(preset, mass); }),
        py::arg("preset") = "default", py::arg("mass") = kReferenceMass,
        "The preset (default, fast, paper, paper-inverse) for a vehicle of `mass` [kg].")
      .def_property(
          "force_model",
          [](const EstimatorOptions& o) { return ForceModelName(o.model.force_model); },
          [](EstimatorOptions& o, const std::string& name) {
            o = WithForceModel(o, ParseForceModel(name));
          },
          "random-walk, force-rate or gauss-markov (resizes the state vectors).")
      .def_property(
          "accelerometer", [](const EstimatorOptions& o) { return o.model.accelerometer; },
          [](EstimatorOptions& o, bool on) {
            if (on != o.model.accelerometer)
              o = on ? WithAccelerometer(o) : WithoutAccelerometer(o);
          },
          "Measure the body specific force, with a bias state (random-walk force only).")
      .def_readwrite("force_time_constant", &EstimatorOptions::force_time_constant,
                     "tau of the Gauss-Markov force [s]")
      .def_readwrite("window", &EstimatorOptions::window, "MHE nodes N")
      .def_readwrite("dt", &EstimatorOptions::dt, "nominal interval of process_weight [s]")
      .def_readwrite("integrator_steps", &EstimatorOptions::integrator_steps)
      .def_readwrite("measurement_weight", &EstimatorOptions::measurement_weight)
      .def_readwrite("process_weight", &EstimatorOptions::process_weight)
      .def_readwrite("arrival_weight", &EstimatorOptions::arrival_weight)
      .def_readwrite("state_lower", &EstimatorOptions::state_lower)
      .def_readwrite("state_upper", &EstimatorOptions::state_upper)
      .def_readwrite("max_iterations", &EstimatorOptions::max_iterations,
                     "Gauss-Newton iterations per update (1: real-time iteration)")
      .def_readwrite("loss_scale", &EstimatorOptions::loss_scale)
      .def_readwrite("compute_covariance", &EstimatorOptions::compute_covariance)
      .def_readwrite("max_gap", &EstimatorOptions::max_gap,
                     "a longer gap between samples restarts the estimator [s]")
      .def_property_readonly("states",
                             [](const EstimatorOptions& o) { return o.model.StateCount(); })
      .def_property_readonly("measurements",
                             [](const EstimatorOptions& o) { return o.model.MeasurementCount(); })
      // Every field, in declaration order: a new field must be added here too.
      .def(py::pickle(
          [](const EstimatorOptions& o) {
            return py::make_tuple(
                ForceModelName(o.model.force_model), o.model.accelerometer, o.force_time_constant,
                o.window, o.dt, IntegratorKindName(o.integrator), o.integrator_steps,
                o.measurement_weight, o.process_weight, o.arrival_weight, o.state_lower,
                o.state_upper, ArrivalCostUpdateName(o.arrival_update), WindowSolverName(o.solver),
                o.max_iterations, RobustLossName(o.loss), o.loss_scale, o.compute_covariance,
                o.max_gap);
          },
          [](const py::tuple& s) {
            EstimatorOptions o;
            o.model.force_model = ParseForceModel(s[0].cast<std::string>());
            o.model.accelerometer = s[1].cast<bool>();
            o.force_time_constant = s[2].cast<double>();
            o.window = s[3].cast<int>();
            o.dt = s[4].cast<double>();
            o.integrator = ParseIntegratorKind(s[5].cast<std::string>());
            o.integrator_steps = s[6].cast<int>();
            o.measurement_weight = s[7].cast<Eigen::VectorXd>();
            o.process_weight = s[8].cast<Eigen::VectorXd>();
            o.arrival_weight = s[9].cast<Eigen::VectorXd>();
            o.state_lower = s[10].cast<Eigen::VectorXd>();
            o.state_upper = s[11].cast<Eigen::VectorXd>();
            o.arrival_update = ParseArrivalCostUpdate(s[12].cast<std::string>());
            o.solver = ParseWindowSolver(s[13].cast<std::string>());
            o.max_iterations = s[14].cast<int>();
            o.loss = ParseRobustLoss(s[15].cast<std::string>());
            o.loss_scale = s[16].cast<double>();
            o.compute_covariance = s[17].cast<bool>();
            o.max_gap = s[18].cast<double>();
            return o;
          }))
      .def("__copy__", [](const EstimatorOptions& o) { return o; })
      .def("__deepcopy__", [](const EstimatorOptions& o, py::dict) { return o; });
  EnumProperty<IntegratorKind>(c, "integrator", &EstimatorOptions::integrator, &IntegratorKindName,
                               &ParseIntegratorKind, "gl4 or rk4");
  EnumProperty<ArrivalCostUpdate>(c, "arrival_update", &EstimatorOptions::arrival_update,
                                  &ArrivalCostUpdateName, &ParseArrivalCostUpdate, "ekf or frozen");
  EnumProperty<WindowSolver>(c, "solver", &EstimatorOptions::solver, &WindowSolverName,
                             &ParseWindowSolver, "gauss-newton or ceres");
  EnumProperty<RobustLoss>(c, "loss", &EstimatorOptions::loss, &RobustLossName, &ParseRobustLoss,
                           "none, huber or cauchy");
  m.def("estimator_presets", &EstimatorPresetNames, "The names EstimatorOptions(preset=) takes.");
}

}  // namespace proxima::python
