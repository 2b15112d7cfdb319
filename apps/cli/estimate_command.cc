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
#include "log_input.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct EstimateArguments {
  LogInputArguments input;
  std::string output;
  std::string estimator = "mhe";
  std::string preset = "default";
  std::string mode = "filter";
  std::string config;
  double rate = 100.0;
  int iterations = 0;
  bool quiet = false;
};

void RunEstimate(const EstimateArguments& args, const EstimatorOptions& tuned) {
  LoadedLog loaded = LoadLog(args.input, /*need_thrust=*/true);
  for (const std::string& note : loaded.notes) std::fprintf(stderr, "  %s\n", note.c_str());
  const FlightLog& log = loaded.log;

  LogEstimationOptions o;
  o.estimator = ParseEstimatorKind(args.estimator);
  o.mode = ParseEstimationMode(args.mode);
  o.estimator_options = tuned;
  if (args.iterations > 0) o.estimator_options.max_iterations = args.iterations;
  o.estimator_options.compute_covariance = true;
  o.rate = args.rate;
  o.linear_drag = loaded.vehicle.linear_drag;
  if (!loaded.mass) {
    throw CLI::ValidationError(
        "--mass", "the vehicle mass is unknown: give --mass KG, --vehicle FILE.yaml, or a "
                  "'# mass_kg: KG' line in the log");
  }
  o.mass = *loaded.mass;
  if (!args.quiet && StderrIsTerminal()) {
    o.progress = [](double fraction) { ShowProgress(fraction); };
  }

  const LogEstimationResult result = EstimateLog(log, o);
  WriteCsvLog(result.estimate, args.output);

  const LogEstimationSummary& s = result.summary;
  std::printf("proxima estimate: %s (%s, preset %s) on %s, mass %.3f kg from %s\n",
              args.estimator.c_str(), args.mode.c_str(), args.preset.c_str(),
              args.input.path.c_str(), o.mass, loaded.mass_source.c_str());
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
      "estimate", "Estimate the external force over a flight log (v1 CSV or PX4 ULog)");
  auto args = std::make_shared<EstimateArguments>();
  AddConfigOption(sub, &args->config);
  sub->add_option("log", args->input.path, "Flight log (v1 CSV or PX4 ULog)")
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
  AddVehicleOptions(sub, &args->input);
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
