#include "simulate_command.h"

#include <cmath>
#include <cstdint>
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
  double target_distance = CeilingApproach{}.target_distance;
  std::uint64_t seed = MotionCaptureOptions{}.seed;
  std::string output;
  std::string config;
  std::vector<double> force_step;
  double force_step_time = 0.0;
  std::vector<double> force_sine;
  bool log_throttle = false;
};

void PrintSummary(const SimulateArguments& args, const SimulationOptions& o,
                  const SimulationResult& result) {
  const SimulationSummary& s = result.summary;
  std::printf("proxima simulate: %s, ceiling model %s (alpha %.2f), %.3f m below the ceiling\n",
              args.controller.c_str(), args.flight.ceiling_model.c_str(), o.plant.proximity.alpha,
              o.approach.target_distance);
  std::printf("  hold window      %.2f s to %.2f s\n", s.hold_start, o.duration);
  std::printf("  distance error   mean %+.4f m  std %.4f m  (true minus commanded)\n",
              s.mean_distance_error, s.std_distance_error);
  std::printf("  position error   mean %.4f m  std %.4f m  (Euclidean)\n", s.mean_position_error,
              s.std_position_error);
  std::printf("  ceiling contact  %.2f s in total; ended stuck: %s\n", s.contact_time,
              s.ended_stuck ? "yes" : "no");
  std::printf("  attitude         max tilt %.1f deg%s\n", s.max_tilt * 180.0 / M_PI,
              s.lost_control ? "; LOST CONTROL (tipped over)" : "");
  const double change =
      s.mean_hover_power > 0.0 ? 100.0 * (s.mean_hold_power / s.mean_hover_power - 1.0) : 0.0;
  std::printf(
      "  power            %.1f W while holding, %.1f W hovering at the start (%+.1f %%), current "
      "%.2f A\n",
      s.mean_hold_power, s.mean_hover_power, change, s.mean_hold_current);
  std::printf("  motion capture   %d frames, %d dropped; mixer saturated on %d steps\n",
              s.mocap_frames, s.mocap_dropped, s.saturated_steps);
  if (s.nmpc_time.count > 0) {
    std::printf("  NMPC step        median %.3f ms  p99 %.3f ms  max %.3f ms; %d fallbacks\n",
                1e3 * s.nmpc_time.median, 1e3 * s.nmpc_time.p99, 1e3 * s.nmpc_time.max,
                s.controller_fallbacks);
  }
  if (s.mhe_time.count > 0) {
    std::printf("  estimator step   median %.3f ms  p99 %.3f ms  max %.3f ms; %d failures\n",
                1e3 * s.mhe_time.median, 1e3 * s.mhe_time.p99, 1e3 * s.mhe_time.max,
                s.estimator_failures);
  }
  if (!args.output.empty()) {
    std::printf("  log              %s (%zu rows)\n", args.output.c_str(), result.log.num_rows());
  }
}

void RunSimulate(const SimulateArguments& args) {
  SimulationOptions o = ResolveFlightOptions(args.flight);
  o.controller = ParseControllerKind(args.controller);
  o.force_estimator = ParseFlightEstimator(args.estimator);
  o.approach.target_distance = args.target_distance;
  o.mocap.seed = args.seed;
  o.log_throttle = args.log_throttle;
  if (!args.force_step.empty()) {
    o.force_step = Eigen::Vector3d(args.force_step[0], args.force_step[1], args.force_step[2]);
    o.force_step_time = args.force_step_time;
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
  PrintSummary(args, o, result);
}

}  // namespace

Command AddSimulateCommand(CLI::App* app) {
  CLI::App* sub = app->add_subcommand(
      "simulate", "Closed-loop flight: hover below a ceiling, climb to a distance, hold");
  auto args = std::make_shared<SimulateArguments>();
  AddConfigOption(sub, &args->config);
  sub->add_option("--controller", args->controller, "Outer-loop controller")
      ->check(CLI::IsMember(ControllerKindNames()))
      ->capture_default_str();
  sub->add_option("--estimator", args->estimator,
                  "Force estimator: default (none for pid, mhe for the NMPCs), none, mhe or ekf; "
                  "force-nmpc and pid use its estimate (pid as feed-forward), nmpc only logs it")
      ->check(CLI::IsMember(FlightEstimatorNames()))
      ->capture_default_str();
  sub->add_option("-d,--ceiling-distance", args->target_distance,
                  "Distance to hold, vehicle top to ceiling [m]")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--seed", args->seed, "Seed of the sensor noise")->capture_default_str();
  AddFlightOptions(sub, &args->flight);
  sub->add_option("--force-step", args->force_step,
                  "External force step FX FY FZ (world frame) [N]")
      ->expected(3);
  sub->add_option("--force-step-time", args->force_step_time, "When the force step starts [s]")
      ->capture_default_str();
  sub->add_option("--force-sine", args->force_sine,
                  "A sinusoidal external force FX FY FZ HZ: amplitudes (world frame) [N] "
                  "and frequency [Hz], as a gust to test estimators")
      ->expected(4);
  sub->add_flag("--log-throttle", args->log_throttle,
                "Log throttle through the vehicle's thrust model instead of thrust, as PX4");
  sub->add_option("-o,--output", args->output, "Write the flight log (v1 CSV)");
  return {sub, [sub, args] {
            ApplyYamlConfig(sub, args->config);
            RunSimulate(*args);
          }};
}

}  // namespace proxima::cli
