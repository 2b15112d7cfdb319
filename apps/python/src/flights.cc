// Simulated flights and the studies over them: simulate, the ceiling
// experiment, the Monte Carlo.
#include <optional>
#include <utility>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "proxima/closed_loop/experiment_report.h"
#include "proxima/closed_loop/monte_carlo_report.h"
#include "proxima/offline/vehicle_file.h"

namespace py = pybind11;

namespace proxima::python {
namespace {

// A flight's options as keywords: the library's SimulationOptions (its
// defaults) plus what is resolved against the vehicle when it flies.
struct FlightOptions {
  SimulationOptions options;
  std::string vehicle;  ///< a vehicle YAML file; empty: the default vehicle
  std::optional<double> mass;
  std::optional<EstimatorOptions> estimator_options;  ///< else the fast preset for the mass
  std::optional<double> nmpc_clearance;
};

// The options a flight flies with (as the command line resolves its flags).
SimulationOptions Resolve(const FlightOptions& f) {
  SimulationOptions o = f.options;
  if (!f.vehicle.empty()) o.plant.vehicle = ReadVehicleFile(f.vehicle, o.plant.vehicle);
  if (f.mass) o.plant.vehicle.mass = *f.mass;
  ApplyVehicleDefaults(&o);
  if (f.estimator_options) o.estimator = *f.estimator_options;
  if (f.nmpc_clearance) SetNmpcClearance(&o, *f.nmpc_clearance);
  return o;  // the library's runs check it
}

// A number of the options, read and written through `field` (a generic
// lambda returning a reference to it).
template <class Field>
void Number(py::class_<FlightOptions>& c, const char* name, Field field, const char* doc) {
  c.def_property(
      name, [field](const FlightOptions& f) { return field(f.options); },
      [field](FlightOptions& f, double v) { field(f.options) = v; }, doc);
}

// A field named by an enum's text.
template <class Get, class Set>
void Named(py::class_<FlightOptions>& c, const char* name, Get get, Set set, const char* doc) {
  c.def_property(
      name, [get](const FlightOptions& f) { return get(f.options); },
      [set](FlightOptions& f, const std::string& text) { set(f.options, text); }, doc);
}

void BindFlightOptions(py::module_& m) {
  py::class_<FlightOptions> c(m, "FlightOptions",
                              "A simulated flight under a ceiling (SimulationOptions).");
  c.def(py::init<>())
      .def_readwrite("vehicle", &FlightOptions::vehicle, "vehicle YAML file")
      .def_readwrite("mass", &FlightOptions::mass, "[kg], overrides the vehicle's")
      .def_readwrite("estimator_options", &FlightOptions::estimator_options)
      .def_readwrite("nmpc_clearance", &FlightOptions::nmpc_clearance, "[m] soft height bound")
      .def_property(
          "seed", [](const FlightOptions& f) { return f.options.mocap.seed; },
          [](FlightOptions& f, std::uint64_t s) { f.options.mocap.seed = s; },
          "of the sensor noise")
      .def_property(
          "sqp_iterations",
          [](const FlightOptions& f) { return f.options.nmpc.max_sqp_iterations; },
          [](FlightOptions& f, int n) { f.options.nmpc.max_sqp_iterations = n; })
      .def_property(
          "ground_effect",
          [](const FlightOptions& f) { return f.options.plant.proximity.ground_effect; },
          [](FlightOptions& f, bool on) { f.options.plant.proximity.ground_effect = on; })
      .def_property(
          "log_throttle", [](const FlightOptions& f) { return f.options.log_throttle; },
          [](FlightOptions& f, bool on) { f.options.log_throttle = on; })
      .def_property(
          "delay_compensation", [](const FlightOptions& f) { return f.options.delay_compensation; },
          [](FlightOptions& f, bool on) { f.options.delay_compensation = on; },
          "predict each frame over the motion capture's latency; estimate at the capture times")
      .def_property(
          "force_step", [](const FlightOptions& f) { return f.options.force_step; },
          [](FlightOptions& f, const Eigen::Vector3d& v) { f.options.force_step = v; },
          "world-frame step of external force from force_step_time [N]")
      .def_property(
          "force_sine", [](const FlightOptions& f) { return f.options.force_sine_amplitude; },
          [](FlightOptions& f, const Eigen::Vector3d& v) { f.options.force_sine_amplitude = v; },
          "world-frame amplitudes of a sinusoidal force at force_sine_frequency [N]");
  Number(
      c, "ceiling_distance", [](auto& o) -> auto& { return o.approach.target_distance; },
      "distance to hold, vehicle top to ceiling [m]");
  Number(
      c, "start_distance", [](auto& o) -> auto& { return o.approach.start_distance; }, "[m]");
  Number(
      c, "hover_time", [](auto& o) -> auto& { return o.approach.hover_time; }, "[s]");
  Number(
      c, "climb_time", [](auto& o) -> auto& { return o.approach.climb_time; }, "[s]");
  Number(
      c, "settle_time", [](auto& o) -> auto& { return o.approach.settle_time; }, "[s]");
  Number(
      c, "duration", [](auto& o) -> auto& { return o.duration; }, "[s]");
  Number(
      c, "switch_time", [](auto& o) -> auto& { return o.force_switch_time; },
      "when the Force-NMPC starts using the estimate [s]");
  Number(
      c, "alpha", [](auto& o) -> auto& { return o.plant.proximity.alpha; },
      "momentum-model coefficient [-]");
  Number(
      c, "ceiling_height", [](auto& o) -> auto& { return o.plant.ceiling_height; }, "[m]");
  Number(
      c, "mocap_rate", [](auto& o) -> auto& { return o.mocap.rate; }, "[Hz]");
  Number(
      c, "mocap_noise", [](auto& o) -> auto& { return o.mocap.position_noise; }, "[m]");
  Number(
      c, "mocap_latency", [](auto& o) -> auto& { return o.mocap.latency; }, "[s]");
  Number(
      c, "mocap_drop", [](auto& o) -> auto& { return o.mocap.drop_probability; }, "[0, 1)");
  Number(
      c, "mocap_outliers", [](auto& o) -> auto& { return o.mocap.outlier_probability; }, "[0, 1)");
  Number(
      c, "plant_rate", [](auto& o) -> auto& { return o.plant_rate; }, "[Hz]");
  Number(
      c, "controller_rate", [](auto& o) -> auto& { return o.controller_rate; }, "[Hz]");
  Number(
      c, "force_step_time", [](auto& o) -> auto& { return o.force_step_time; }, "[s]");
  Number(
      c, "force_sine_frequency", [](auto& o) -> auto& { return o.force_sine_frequency; }, "[Hz]");
  Named(
      c, "controller", [](const SimulationOptions& o) { return ControllerKindName(o.controller); },
      [](SimulationOptions& o, const std::string& n) { o.controller = ParseControllerKind(n); },
      "pid, nmpc or force-nmpc");
  Named(
      c, "estimator",
      [](const SimulationOptions& o) { return FlightEstimatorName(o.force_estimator); },
      [](SimulationOptions& o, const std::string& n) {
        o.force_estimator = ParseFlightEstimator(n);
      },
      "default, none, mhe or ekf");
  Named(
      c, "ceiling_model",
      [](const SimulationOptions& o) { return CeilingModelName(o.plant.proximity.ceiling_model); },
      [](SimulationOptions& o, const std::string& n) {
        o.plant.proximity.ceiling_model = ParseCeilingModel(n);
      },
      "momentum, stress or none");
  Number(
      c, "nmpc_alpha", [](auto& o) -> auto& { return o.nmpc_alpha; },
      "the alpha the proximity NMPC believes (0: the plant's) [-]");
  Named(
      c, "nmpc_force",
      [](const SimulationOptions& o) { return NmpcForcePredictionName(o.nmpc_force); },
      [](SimulationOptions& o, const std::string& n) {
        o.nmpc_force = ParseNmpcForcePrediction(n);
      },
      "constant (the estimate held) or proximity (the ceiling's pull at each node's height)");
  Named(
      c, "nominal_input",
      [](const SimulationOptions& o) {
        return std::string(o.nmpc.nominal_input == NominalInput::kHover ? "hover" : "equilibrium");
      },
      [](SimulationOptions& o, const std::string& n) {
        o.nmpc.nominal_input = ParseNominalInput(n);
      },
      "equilibrium or hover");
}

py::dict SummaryDict(const SimulationSummary& s) {
  py::dict d;
  d["hold_start"] = s.hold_start;
  d["mean_distance_error"] = s.mean_distance_error;
  d["std_distance_error"] = s.std_distance_error;
  d["mean_position_error"] = s.mean_position_error;
  d["std_position_error"] = s.std_position_error;
  d["contact_time"] = s.contact_time;
  d["ended_stuck"] = s.ended_stuck;
  d["max_tilt"] = s.max_tilt;
  d["lost_control"] = s.lost_control;
  d["mean_hold_power"] = s.mean_hold_power;
  d["mean_hold_current"] = s.mean_hold_current;
  d["mean_hover_power"] = s.mean_hover_power;
  d["mocap_frames"] = s.mocap_frames;
  d["mocap_dropped"] = s.mocap_dropped;
  d["saturated_steps"] = s.saturated_steps;
  d["nmpc_time"] = PercentilesDict(s.nmpc_time);
  d["estimator_time"] = PercentilesDict(s.mhe_time);
  d["controller_fallbacks"] = s.controller_fallbacks;
  d["estimator_failures"] = s.estimator_failures;
  return d;
}

py::dict Simulate(const FlightOptions& f) {
  SimulationResult result;
  {
    const SimulationOptions o = Resolve(f);
    py::gil_scoped_release release;
    result = proxima::Simulate(o);
  }
  py::dict out;
  out["report"] = result.FullReport();
  out["summary"] = SummaryDict(result.summary);
  out["log"] = MakeLog(std::move(result.log));
  return out;
}

std::vector<ControllerKind> Controllers(const std::vector<std::string>& names) {
  std::vector<ControllerKind> kinds;
  for (const std::string& n : names) kinds.push_back(ParseControllerKind(n));
  return kinds;
}

py::dict Ceiling(const FlightOptions& f, const std::vector<double>& distances,
                 const std::vector<std::string>& controllers, int seeds, int first_seed,
                 const std::vector<std::string>& sensitivity, bool paper_only, int threads,
                 const std::string& output_dir) {
  CeilingExperimentOptions o;
  o.base = Resolve(f);
  if (paper_only) o.variants = {BaselineVariant()};
  o.distances = distances;
  o.controllers = Controllers(controllers);
  o.seeds = seeds;
  o.first_seed = first_seed;
  o.threads = threads;
  if (!sensitivity.empty()) {
    for (ExperimentVariant& v : SensitivityVariants(sensitivity, o.base)) {
      o.variants.push_back(std::move(v));
    }
  }
  CeilingExperimentResult result;
  std::string summary;
  {
    py::gil_scoped_release release;
    if (output_dir.empty()) {
      result = RunCeilingExperiment(o);
      summary = ExperimentSummaryMarkdown(o, result);
    } else {
      result = RunCeilingExperimentInto(o, output_dir, {}, &summary);
    }
  }
  py::list runs, aggregates;
  for (const ExperimentRun& r : result.runs) {
    py::dict d = SummaryDict(r.summary);
    d["variant"] = r.key.variant;
    d["controller"] = ControllerKindName(r.key.controller);
    d["distance"] = r.key.distance;
    d["seed"] = r.key.seed;
    d["power_change"] = r.power_change;
    d["current_change"] = r.current_change;
    runs.append(d);
  }
  for (const ExperimentAggregate& a : result.aggregates) {
    py::dict d;
    d["variant"] = a.variant;
    d["controller"] = ControllerKindName(a.controller);
    d["distance"] = a.distance;
    d["runs"] = a.runs;
    d["mean_position_error"] = a.mean_position_error;
    d["std_position_error"] = a.std_position_error;
    d["mean_distance_error"] = a.mean_distance_error;
    d["std_distance_error"] = a.std_distance_error;
    d["mean_contact_time"] = a.mean_contact_time;
    d["stuck_runs"] = a.stuck_runs;
    d["lost_control_runs"] = a.lost_control_runs;
    d["mean_power_change"] = a.mean_power_change;
    d["mean_current_change"] = a.mean_current_change;
    aggregates.append(d);
  }
  py::dict out;
  out["runs"] = runs;
  out["aggregates"] = aggregates;
  out["summary"] = summary;
  return out;
}

py::dict MonteCarlo(const FlightOptions& f, int draws, std::uint64_t seed,
                    const std::vector<std::string>& controllers, int threads,
                    const std::string& output_dir, bool failure_logs) {
  MonteCarloOptions o;
  o.base = Resolve(f);
  o.draws = draws;
  o.seed = seed;
  o.controllers = ParseMonteCarloControllers(controllers);
  o.threads = threads;
  o.keep_failure_logs = failure_logs;
  MonteCarloStudy study;
  {
    py::gil_scoped_release release;
    study = RunMonteCarloStudy(o, output_dir);
  }
  py::list flights, bins, rates;
  for (MonteCarloFlight& fl : study.result.flights) {
    py::dict d;
    d["draw"] = fl.draw;
    d["controller"] = MonteCarloControllerName(fl.controller);
    for (int i = 0; i < kMonteCarloFactors; ++i) d[MonteCarloFactorName(i)] = fl.factors[i];
    d["outcome"] = FlightOutcomeName(fl.outcome);
    d["mean_position_error"] = fl.summary.mean_position_error;
    d["contact_time"] = fl.summary.contact_time;
    d["max_tilt"] = fl.summary.max_tilt;
    d["nan_count"] = fl.nan_count;
    d["error"] = fl.error;
    if (failure_logs) {
      d["log"] = fl.log.num_rows() > 0 ? py::cast(MakeLog(std::move(fl.log))) : py::none();
    }
    flights.append(d);
  }
  for (const MonteCarloBin& b : study.bins) {
    py::dict d;
    d["factor"] = MonteCarloFactorName(b.factor);
    d["bin"] = b.bin;
    d["low"] = b.low;
    d["high"] = b.high;
    d["controller"] = MonteCarloControllerName(b.controller);
    d["flights"] = b.flights;
    d["holds"] = b.holds;
    bins.append(d);
  }
  for (const MonteCarloRates& r : study.rates) {
    py::dict d;
    d["controller"] = MonteCarloControllerName(r.controller);
    d["flights"] = r.flights;
    d["holds"] = r.Rate(r.holds);
    d["touches"] = r.Rate(r.touches);
    d["stuck"] = r.Rate(r.stuck);
    d["lost_control"] = r.Rate(r.lost_control);
    d["crashed"] = r.crashed;
    d["nan_values"] = r.nan_values;
    d["controller_fallbacks"] = r.controller_fallbacks;
    d["estimator_failures"] = r.estimator_failures;
    rates.append(d);
  }
  py::dict out;
  out["flights"] = flights;
  out["bins"] = bins;
  out["rates"] = rates;
  out["summary"] = study.summary;
  out["seconds"] = study.seconds;
  return out;
}

}  // namespace

void BindFlights(py::module_& m) {
  BindFlightOptions(m);
  m.def("_simulate", &Simulate, py::arg("options"));
  m.def("_ceiling_experiment", &Ceiling, py::arg("options"), py::arg("distances"),
        py::arg("controllers"), py::arg("seeds"), py::arg("first_seed"), py::arg("sensitivity"),
        py::arg("paper_only"), py::arg("threads"), py::arg("output_dir"));
  m.def("_monte_carlo", &MonteCarlo, py::arg("options"), py::arg("draws"), py::arg("seed"),
        py::arg("controllers"), py::arg("threads"), py::arg("output_dir"), py::arg("failure_logs"));
}

}  // namespace proxima::python
