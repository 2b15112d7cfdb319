#include "estimate_command.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "estimator_config.h"
#include "input_error.h"
#include "progress.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/flight_log_schema.h"
#include "proxima/offline/log_estimation.h"
#include "vehicle_file.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct EstimateArguments {
  std::string log_path;
  std::string output;
  std::string estimator = "mhe";
  std::string preset = "default";
  std::string mode = "filter";
  std::string vehicle_file;
  std::string config;
  double mass = 0.0;
  double rate = 100.0;
  int iterations = 0;
  bool quiet = false;
};

// Fills `thrust` from `throttle` with the vehicle's thrust model.
void ThrustFromThrottle(const VehicleParameters& vehicle, const std::string& path,
                        FlightLog* log) {
  if (log->HasColumn("thrust")) return;
  if (!vehicle.thrust_model.IsSet()) {
    throw InputFileError(path, 0, 0,
                         "log has 'throttle' but no 'thrust' column: give a thrust model "
                         "(throttle_max_thrust, throttle_curve) with --vehicle, e.g. the "
                         "output of proxima calibrate");
  }
  const auto& throttle = log->Column("throttle");
  const bool has_voltage = log->HasColumn("voltage");
  std::vector<double> thrust(throttle.size());
  for (size_t r = 0; r < throttle.size(); ++r) {
    const double v = has_voltage ? log->Column("voltage")[r] : 0.0;
    thrust[r] = vehicle.thrust_model.Thrust(throttle[r], std::isfinite(v) ? v : 0.0);
  }
  log->SetColumn("thrust", std::move(thrust));
}

void RunEstimate(const EstimateArguments& args, const EstimatorOptions& tuned) {
  CsvReadOptions read_options;
  read_options.throttle_may_replace_thrust = true;
  FlightLog log = ReadCsvLog(args.log_path, read_options);

  VehicleParameters vehicle;
  bool vehicle_given = false;
  if (!args.vehicle_file.empty()) {
    vehicle = ReadVehicleFile(args.vehicle_file);
    vehicle_given = true;
  }
  ThrustFromThrottle(vehicle, args.log_path, &log);

  LogEstimationOptions o;
  o.estimator = ParseEstimatorKind(args.estimator);
  o.mode = ParseEstimationMode(args.mode);
  o.estimator_options = tuned;
  if (args.iterations > 0) o.estimator_options.max_iterations = args.iterations;
  o.estimator_options.compute_covariance = true;
  o.rate = args.rate;
  o.linear_drag = vehicle.linear_drag;
  std::string mass_source;
  if (args.mass > 0.0) {
    o.mass = args.mass;
    mass_source = "--mass";
  } else if (vehicle_given) {
    o.mass = vehicle.mass;
    mass_source = args.vehicle_file;
  } else if (const auto m = log.MetadataNumber(kMassMetadataKey)) {
    o.mass = *m;
    mass_source = "the log's # mass_kg line";
  } else {
    throw CLI::ValidationError(
        "--mass", "the vehicle mass is unknown: give --mass KG, --vehicle FILE.yaml, or a "
                  "'# mass_kg: KG' line in the log");
  }
  if (!args.quiet && StderrIsTerminal()) {
    o.progress = [](double fraction) { ShowProgress(fraction); };
  }

  const LogEstimationResult result = EstimateLog(log, o);
  WriteCsvLog(result.estimate, args.output);

  const LogEstimationSummary& s = result.summary;
  std::printf("proxima estimate: %s (%s, preset %s) on %s, mass %.3f kg from %s\n",
              args.estimator.c_str(), args.mode.c_str(), args.preset.c_str(),
              args.log_path.c_str(), o.mass, mass_source.c_str());
  std::printf("  steps            %d at %s; %d resets, %d solver failures, %d on a bound\n",
              s.steps, args.rate > 0 ? (std::to_string(static_cast<int>(args.rate)) + " Hz").c_str()
                                     : "every sample",
              s.resets, s.solver_failures, s.on_bound);
  std::printf("  solve time       median %.3f ms  p99 %.3f ms  max %.3f ms\n",
              1e3 * s.solve_time.median, 1e3 * s.solve_time.p99, 1e3 * s.solve_time.max);
  if (s.has_truth) {
    std::printf("  RMS error        fx %.4f N  fy %.4f N  fz %.4f N  (against f*_true)\n",
                s.rms_error[0], s.rms_error[1], s.rms_error[2]);
  }
  std::printf("  output           %s (%zu rows)\n", args.output.c_str(),
              result.estimate.num_rows());
}

}  // namespace

Command AddEstimateCommand(CLI::App* app) {
  CLI::App* sub = app->add_subcommand(
      "estimate", "Estimate the external force over a flight log (v1 CSV)");
  auto args = std::make_shared<EstimateArguments>();
  AddConfigOption(sub, &args->config);
  sub->add_option("log", args->log_path, "Flight log (v1 CSV)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Estimate to write (CSV)")->required();
  sub->add_option("--estimator", args->estimator, "mhe or ekf")
      ->check(CLI::IsMember({"mhe", "ekf"}))
      ->capture_default_str();
  sub->add_option("--preset", args->preset,
                  "Estimator tuning: default, fast (3x force process noise, as the "
                  "Force-NMPC uses), paper (Table I as weights) or paper-inverse "
                  "(V read as a covariance)")
      ->check(CLI::IsMember({"default", "fast", "paper", "paper-inverse"}))
      ->capture_default_str();
  sub->add_option("--mode", args->mode,
                  "filter (causal, as on the vehicle) or smooth (offline, "
                  "uses the whole log)")
      ->check(CLI::IsMember({"filter", "smooth"}))
      ->capture_default_str();
  sub->add_option("--mass", args->mass, "Vehicle mass [kg]")->check(CLI::PositiveNumber);
  sub->add_option("--vehicle", args->vehicle_file,
                  "Vehicle YAML (mass, drag, thrust model)")
      ->check(CLI::ExistingFile);
  sub->add_option("--rate", args->rate,
                  "Estimator rate: decimate the log to this rate, 0 = every sample [Hz]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--iterations", args->iterations,
                  "Solver iterations per step (overrides the preset)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("-q,--quiet", args->quiet, "No progress bar");
  return {sub, [sub, args] {
            // The config's `estimator:` section applies on top of the preset.
            YAML::Node section;
            ApplyYamlConfig(sub, args->config,
                            {{"estimator", [&](const YAML::Node& node, const std::string&) {
                                section = node;
                              }}});
            EstimatorOptions tuned = EstimatorPreset(args->preset);
            if (section) ApplyEstimatorConfig(section, args->config, &tuned);
            RunEstimate(*args, tuned);
          }};
}

}  // namespace proxima::cli
