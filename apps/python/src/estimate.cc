// proxima.estimate / proxima.tune: the library's EstimateLogFile job.
#include <optional>
#include <utility>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "proxima/estimation/noise_levels.h"
#include "proxima/models/string_printf.h"
#include "proxima/offline/estimator_config.h"
#include "proxima/offline/log_file_estimation.h"
#include "proxima/offline/vehicle_file.h"

namespace py = pybind11;

namespace proxima::python {
namespace {

// The options of the job, with the estimator's options given whole (they
// then replace the preset) instead of a callback.
struct EstimateOptions {
  LogFileEstimationOptions job;
  std::optional<EstimatorOptions> estimator_options;
  std::string config;          ///< a config file whose `estimator:` section applies to the preset
  std::string vehicle;         ///< a vehicle YAML file (mass, drag, thrust model)
  std::optional<double> mass;  ///< overrides the vehicle's [kg]
};

// A job's result; its table moved into a Log that Python can view.
struct Estimate {
  LogFileEstimate job;
  PyLogPtr table;  ///< null after tune()
};

// The job's options; reads the vehicle file (InputError for a bad one).
LogFileEstimationOptions JobOptions(const EstimateOptions& o) {
  LogFileEstimationOptions job = o.job;
  job.vehicle = ReadVehicleSource(o.vehicle, o.mass, "the mass argument");
  if (o.estimator_options) {
    job.configure = [given = *o.estimator_options](EstimatorOptions* options) { *options = given; };
  } else if (!o.config.empty()) {
    // The drag a tuning fitted, as the command line reads it from the config.
    const std::optional<std::string> drag = ReadConfigKey(o.config, "drag");
    if (drag && job.drag.source == DragChoice::Source::kAuto) job.drag = ParseDragChoice(*drag);
    const std::optional<std::string> input = ReadConfigKey(o.config, "interval-input");
    if (input) job.interval_input = ParseIntervalInput(*input);
    job.configure = [path = o.config](EstimatorOptions* options) {
      ReadEstimatorConfigFile(path, options);
    };
  }
  return job;
}

Estimate Finish(LogFileEstimate job) {
  Estimate result;
  if (job.estimation) result.table = MakeLog(std::move(job.estimation->estimate), {}, job.path);
  result.job = std::move(job);
  return result;
}

// Runs the job on a path or an already read Log, without the GIL.
Estimate Run(const py::object& source, const EstimateOptions& options) {
  if (options.estimator_options && !options.config.empty()) {
    throw std::invalid_argument("estimator_options: give it or config, not both");
  }
  const LogFileEstimationOptions job = JobOptions(options);
  if (py::isinstance<PyLog>(source)) {
    const PyLog& log = source.cast<const PyLog&>();
    FlightLogRead read;
    read.log = log.log;
    read.notes = log.notes;
    py::gil_scoped_release release;
    return Finish(EstimatePreparedLog(
        PrepareFlightLog(std::move(read), log.path, job.vehicle, /*need_thrust=*/true), log.path,
        job));
  }
  const std::string path = py::str(source);
  py::gil_scoped_release release;
  return Finish(EstimateLogFile(path, job));
}

void BindOptions(py::module_& m) {
  py::class_<EstimateOptions>(m, "EstimateOptions",
                              "Options of estimate() and tune(); see proxima.estimate.")
      .def(py::init<>())
      .def_readwrite("mass", &EstimateOptions::mass, "[kg]; None: the vehicle's or the log's")
      .def_property(
          "drag", [](const EstimateOptions& o) { return DragChoiceName(o.job.drag); },
          [](EstimateOptions& o, const py::object& drag) {
            // A number or a pair (horizontal, vertical) as the CLI's K or KH,KV.
            if (py::isinstance<py::str>(drag)) {
              o.job.drag = ParseDragChoice(drag.cast<std::string>());
            } else if (py::isinstance<py::sequence>(drag)) {
              const auto pair = drag.cast<std::pair<double, double>>();
              o.job.drag = ParseDragChoice(StringPrintf("%.17g,%.17g", pair.first, pair.second));
            } else {
              o.job.drag = ParseDragChoice(StringPrintf("%.17g", drag.cast<double>()));
            }
          },
          "Rotor drag: 'auto' (the vehicle's, else fitted by the tuning), 'none', K or "
          "(KH, KV) [N s/m]")
      .def_property(
          "preset", [](const EstimateOptions& o) { return o.job.preset; },
          [](EstimateOptions& o, const std::string& p) { o.job.preset = p; })
      .def_property(
          "estimator", [](const EstimateOptions& o) { return EstimatorKindName(o.job.estimator); },
          [](EstimateOptions& o, const std::string& n) { o.job.estimator = ParseEstimatorKind(n); })
      .def_property(
          "mode", [](const EstimateOptions& o) { return EstimationModeName(o.job.mode); },
          [](EstimateOptions& o, const std::string& n) { o.job.mode = ParseEstimationMode(n); })
      .def_property(
          "rate", [](const EstimateOptions& o) { return o.job.rate; },
          [](EstimateOptions& o, double r) { o.job.rate = r; })
      .def_property(
          "interval_input",
          [](const EstimateOptions& o) { return IntervalInputName(o.job.interval_input); },
          [](EstimateOptions& o, const std::string& n) {
            o.job.interval_input = ParseIntervalInput(n);
          },
          "What each interval between samples holds: 'mean' of its two samples (the "
          "default) or 'held' (the first's, as a real-time estimator)")
      .def_property(
          "iterations", [](const EstimateOptions& o) { return o.job.iterations; },
          [](EstimateOptions& o, int i) { o.job.iterations = i; })
      .def_property(
          "tune", [](const EstimateOptions& o) { return o.job.tune; },
          [](EstimateOptions& o, bool t) { o.job.tune = t; })
      .def_property(
          "force_model",
          [](const EstimateOptions& o) {
            return o.job.force_model ? ForceModelName(*o.job.force_model) : "auto";
          },
          [](EstimateOptions& o, const std::string& n) {
            o.job.force_model =
                n == "auto" ? std::nullopt : std::optional<ForceModel>(ParseForceModel(n));
          })
      .def_property(
          "accelerometer",
          [](const EstimateOptions& o) { return AccelerometerUseName(o.job.accelerometer); },
          [](EstimateOptions& o, const std::string& n) {
            o.job.accelerometer = ParseAccelerometerUse(n);
          })
      .def_property(
          "max_position", [](const EstimateOptions& o) { return o.job.limits.position; },
          [](EstimateOptions& o, double v) { o.job.limits.position = v; })
      .def_property(
          "max_velocity", [](const EstimateOptions& o) { return o.job.limits.velocity; },
          [](EstimateOptions& o, double v) { o.job.limits.velocity = v; })
      .def_property(
          "max_thrust", [](const EstimateOptions& o) { return o.job.limits.thrust_in_weights; },
          [](EstimateOptions& o, double v) { o.job.limits.thrust_in_weights = v; })
      .def_property(
          "max_angle", [](const EstimateOptions& o) { return o.job.limits.angle; },
          [](EstimateOptions& o, double v) { o.job.limits.angle = v; })
      .def_property(
          "max_specific_force",
          [](const EstimateOptions& o) { return o.job.limits.specific_force; },
          [](EstimateOptions& o, double v) { o.job.limits.specific_force = v; })
      .def_readwrite("estimator_options", &EstimateOptions::estimator_options)
      .def_readwrite("config", &EstimateOptions::config)
      .def_readwrite("vehicle", &EstimateOptions::vehicle)
      .def_property(
          "tune_only", [](const EstimateOptions& o) { return o.job.tune_only; },
          [](EstimateOptions& o, bool t) { o.job.tune_only = t; })
      .def_property(
          "parallel_tuning", [](const EstimateOptions& o) { return o.job.parallel_tuning; },
          [](EstimateOptions& o, bool p) { o.job.parallel_tuning = p; })
      .def("validate", [](const EstimateOptions& o) {
        LogFileEstimationOptions job = o.job;  // without reading the vehicle file
        job.vehicle.mass = o.mass;
        std::string error;
        if (!job.IsValid(&error)) throw std::invalid_argument(error);
      });
}

// One value per noise level, keyed by its name.
template <class Values>
py::dict ByLevel(const Values& values) {
  py::dict d;
  for (int i = 0; i < NoiseLevels::kCount; ++i) d[NoiseLevels::Name(i)] = values[i];
  return d;
}

void BindTuning(py::module_& m) {
  py::class_<LogTuningResult>(m, "_Tuning",
                              "The noise model fitted to a log by maximum likelihood.")
      .def_property_readonly(
          "status", [](const LogTuningResult& t) { return NoiseTuningStatusName(t.tuning.status); })
      .def_property_readonly("usable", [](const LogTuningResult& t) { return t.tuning.usable(); })
      .def_property_readonly(
          "force_model",
          [](const LogTuningResult& t) { return ForceModelName(t.tuning.force_model); })
      .def_property_readonly(
          "levels", [](const LogTuningResult& t) { return ByLevel(t.tuning.levels.sigma); },
          "The tuned standard deviations by name (position_xy [m], ...).")
      .def_property_readonly(
          "on_bound", [](const LogTuningResult& t) { return ByLevel(t.tuning.on_bound); },
          "-1 on the floor, +1 on the ceiling, 0 inside, by level.")
      .def_property_readonly("log_likelihood",
                             [](const LogTuningResult& t) { return t.tuning.log_likelihood; })
      .def_property_readonly(
          "initial_log_likelihood",
          [](const LogTuningResult& t) { return t.tuning.initial_log_likelihood; })
      .def_property_readonly("samples_used",
                             [](const LogTuningResult& t) { return t.tuning.samples_used; })
      .def_property_readonly("evaluations",
                             [](const LogTuningResult& t) { return t.tuning.evaluations; })
      .def_property_readonly("messages", [](const LogTuningResult& t) { return t.tuning.messages; })
      .def_property_readonly("notes", [](const LogTuningResult& t) { return t.tuning.notes; })
      .def_property_readonly("correlation",
                             [](const LogTuningResult& t) { return t.tuning.correlation; })
      .def_property_readonly(
          "drag",
          [](const LogTuningResult& t) {
            return py::make_tuple(t.tuning.drag.horizontal, t.tuning.drag.vertical);
          },
          "(horizontal, vertical) rotor drag the levels go with [N s/m].")
      .def_property_readonly(
          "drag_sigma",
          [](const LogTuningResult& t) {
            return py::make_tuple(t.tuning.drag_sigma[0], t.tuning.drag_sigma[1]);
          },
          "1-sigma of the fitted drag [N s/m]; NaN where not fitted.")
      .def_property_readonly(
          "fits",
          [](const LogTuningResult& t) {
            py::list fits;
            for (const ForceModelFit& f : t.tuning.fits) {
              py::dict d;
              d["model"] = ForceModelName(f.model);
              d["fitted"] = f.fitted;
              d["bic"] = f.bic;
              py::list ceiling;
              for (int level : f.levels_on_ceiling) ceiling.append(NoiseLevels::Name(level));
              d["levels_on_ceiling"] = ceiling;
              d["consistent"] = f.consistent;
              fits.append(d);
            }
            return fits;
          },
          "Every force model tried: model, fitted, bic, levels_on_ceiling (names: a model with "
          "any is passed over), consistent (its innovation check).")
      .def_readonly("options", &LogTuningResult::options, "The tuned EstimatorOptions.")
      .def_readonly("specific_force_noise", &LogTuningResult::specific_force_noise);
}

void BindSummary(py::module_& m) {
  py::class_<LogEstimationSummary>(m, "_EstimateSummary", "Statistics of an estimate's run.")
      .def_readonly("steps", &LogEstimationSummary::steps)
      .def_property_readonly("rates",
                             [](const LogEstimationSummary& s) {
                               py::dict d;
                               d["samples"] = s.rates.samples;
                               d["position"] = s.rates.position;
                               d["velocity"] = s.rates.velocity;
                               d["specific_force"] = s.rates.specific_force;
                               return d;
                             })
      .def_readonly("multi_rate", &LogEstimationSummary::multi_rate)
      .def_readonly("accelerometer", &LogEstimationSummary::accelerometer)
      .def_readonly("thrust_unreliable", &LogEstimationSummary::thrust_unreliable)
      .def_property_readonly("skipped",
                             [](const LogEstimationSummary& s) {
                               std::vector<std::string> lines;
                               for (const SkippedSamples& k : s.skipped) {
                                 lines.push_back(DescribeSkipped(k));
                               }
                               return lines;
                             })
      .def_readonly("resets", &LogEstimationSummary::resets)
      .def_readonly("solver_failures", &LogEstimationSummary::solver_failures)
      .def_readonly("iteration_limits", &LogEstimationSummary::iteration_limits)
      .def_readonly("windows", &LogEstimationSummary::windows)
      .def_readonly("on_bound", &LogEstimationSummary::on_bound)
      .def_property_readonly(
          "solve_time", [](const LogEstimationSummary& s) { return PercentilesDict(s.solve_time); })
      .def_readonly("has_truth", &LogEstimationSummary::has_truth)
      .def_property_readonly(
          "rms_error",
          [](const LogEstimationSummary& s) -> py::object {
            if (!s.has_truth) return py::none();
            return py::make_tuple(s.rms_error[0], s.rms_error[1], s.rms_error[2]);
          },
          "(fx, fy, fz) RMS error against f*_true [N]; None without truth.");
}

}  // namespace

void BindEstimate(py::module_& m) {
  BindOptions(m);
  BindTuning(m);
  BindSummary(m);
  py::class_<Estimate>(m, "_Estimate", "What estimate() did; str() is proxima estimate's report.")
      .def_readonly("table", &Estimate::table,
                    "The estimate (a Log; the columns of proxima estimate -o), None after tune().")
      .def_property_readonly(
          "tuning",
          [](const Estimate& e) -> std::optional<LogTuningResult> { return e.job.tuning; })
      .def_property_readonly("summary",
                             [](const Estimate& e) -> std::optional<LogEstimationSummary> {
                               if (!e.job.estimation) return std::nullopt;
                               return e.job.estimation->summary;
                             })
      .def_property_readonly("estimator_options",
                             [](const Estimate& e) { return e.job.estimator_options; })
      .def_property_readonly("preset_options", [](const Estimate& e) { return e.job.preset; })
      .def_property_readonly("guard", [](const Estimate& e) { return e.job.guard; })
      .def_property_readonly(
          "drag",
          [](const Estimate& e) {
            return py::make_tuple(e.job.drag.horizontal, e.job.drag.vertical);
          },
          "(horizontal, vertical) rotor drag in the estimate's model [N s/m].")
      .def_property_readonly("drag_origin", [](const Estimate& e) { return e.job.drag_origin; })
      .def_property_readonly("path", [](const Estimate& e) { return e.job.path; })
      .def_property_readonly("mass", [](const Estimate& e) { return e.job.mass; })
      .def_property_readonly("mass_origin",
                             [](const Estimate& e) { return e.job.prepared.mass_origin; })
      .def_property_readonly("notes", [](const Estimate& e) { return e.job.prepared.notes; })
      .def_property_readonly("rows",
                             [](const Estimate& e) { return e.job.prepared.log.num_rows(); })
      .def_property_readonly("wall_time", [](const Estimate& e) { return e.job.wall_time; })
      .def("full_report", [](const Estimate& e) { return e.job.FullReport(); })
      .def("brief_report", [](const Estimate& e) { return e.job.BriefReport(); })
      .def("__str__", [](const Estimate& e) { return e.job.FullReport(); })
      .def("__repr__",
           [](const Estimate& e) { return "<proxima.Estimate " + e.job.BriefReport() + ">"; });
  m.def("_estimate", &Run, py::arg("source"), py::arg("options"),
        "EstimateLogFile on a path, or EstimatePreparedLog on a Log (the GIL released).");
}

}  // namespace proxima::python
