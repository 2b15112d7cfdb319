#include "commands.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "flight_options.h"
#include "number_checks.h"
#include "proxima/closed_loop/simulation.h"
#include "proxima/datasets/csv_log.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct SimulateArguments {
  FlightArguments flight;
  std::string controller = "pid";
  std::string estimator = "default";
  std::string output;
  std::string config;
  std::vector<double> force_step;
  std::vector<double> force_sine;
};

void RunSimulate(const SimulateArguments& args) {
  SimulationOptions o = ResolveFlightOptions(args.flight);
  o.controller = ParseControllerKind(args.controller);
  o.force_estimator = ParseFlightEstimator(args.estimator);
  if (!args.force_step.empty()) {
    o.force_step = Eigen::Vector3d(args.force_step[0], args.force_step[1], args.force_step[2]);
  }
  if (!args.force_sine.empty()) {
    o.force_sine_amplitude =
        Eigen::Vector3d(args.force_sine[0], args.force_sine[1], args.force_sine[2]);
    o.force_sine_frequency = args.force_sine[3];
  }
  std::string error;
  if (!o.IsValid(&error)) throw CLI::ValidationError("simulate", error);
  const SimulationResult result = Simulate(o);
  if (!args.output.empty()) WriteCsvLog(result.log, args.output);
  std::fputs(result.FullReport().c_str(), stdout);
  if (!args.output.empty()) {
    std::printf("  log              %s (%zu rows)\n", args.output.c_str(), result.log.num_rows());
  }
}

}  // namespace

Command AddSimulateCommand(CLI::App* app) {
  CLI::App* sub = app->add_subcommand(
      "simulate", "Closed-loop flight: hover below a ceiling, climb to a distance, hold");
  auto args = std::make_shared<SimulateArguments>();
  AddConfigOption(sub, &args->config);
  AddChecked(sub, "--controller", &args->controller, "Outer-loop controller",
             CLI::IsMember(ControllerKindNames()));
  AddChecked(sub, "--estimator", &args->estimator,
             "Force estimator: default (none for pid, mhe for the NMPCs), none, mhe or ekf; "
             "force-nmpc and pid use its estimate (pid as feed-forward), nmpc only logs it",
             CLI::IsMember(FlightEstimatorNames()));
  SimulationOptions& o = args->flight.options;
  AddChecked(sub, "-d,--ceiling-distance", &o.approach.target_distance,
             "Distance to hold, vehicle top to ceiling [m]", kNonNegative);
  AddValue(sub, "--seed", &o.mocap.seed, "Seed of the sensor noise");
  AddFlightOptions(sub, &args->flight);
  sub->add_option("--force-step", args->force_step,
                  "External force step FX FY FZ (world frame) [N]")
      ->expected(3);
  AddValue(sub, "--force-step-time", &o.force_step_time, "When the force step starts [s]");
  sub->add_option("--force-sine", args->force_sine,
                  "A sinusoidal external force FX FY FZ HZ: amplitudes (world frame) [N] "
                  "and frequency [Hz], as a gust to test estimators")
      ->expected(4);
  sub->add_flag("--log-throttle", o.log_throttle,
                "Log throttle through the vehicle's thrust model instead of thrust, as PX4");
  sub->add_option("-o,--output", args->output, "Write the flight log (v1 CSV)");
  return {sub, [sub, args] {
            ApplyYamlConfig(sub, args->config);
            RunSimulate(*args);
          }};
}

}  // namespace proxima::cli
