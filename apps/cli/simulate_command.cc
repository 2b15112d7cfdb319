#include "simulate_command.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "proxima/closed_loop/simulation.h"
#include "proxima/datasets/csv_log.h"
#include "vehicle_file.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct SimulateArguments {
  SimulationOptions options;
  std::string controller = "pid";
  std::string ceiling_model = "momentum";
  std::string vehicle_file;
  double mass = 0.0;
  bool no_ground_effect = false;
  std::string output;
  std::string config;
  std::vector<double> force_step;
  std::string nominal_input = "equilibrium";
  std::string r_order = "paper";
};

void PrintSummary(const SimulateArguments& args,
                  const SimulationResult& result) {
  const SimulationOptions& o = args.options;
  const SimulationSummary& s = result.summary;
  std::printf("proxima simulate: %s, ceiling model %s (alpha %.2f), %.3f m below the ceiling\n",
              args.controller.c_str(), args.ceiling_model.c_str(),
              o.plant.proximity.alpha, o.approach.target_distance);
  std::printf("  hold window      %.2f s to %.2f s\n", s.hold_start, o.duration);
  std::printf("  distance error   mean %+.4f m  std %.4f m  (true minus commanded)\n",
              s.mean_distance_error, s.std_distance_error);
  std::printf("  position error   mean %.4f m  std %.4f m  (Euclidean)\n",
              s.mean_position_error, s.std_position_error);
  std::printf("  ceiling contact  %.2f s in total; ended stuck: %s\n",
              s.contact_time, s.ended_stuck ? "yes" : "no");
  const double change = s.mean_hover_power > 0.0
                            ? 100.0 * (s.mean_hold_power / s.mean_hover_power - 1.0)
                            : 0.0;
  std::printf("  power            %.1f W while holding, %.1f W hovering at the start (%+.1f %%), current %.2f A\n",
              s.mean_hold_power, s.mean_hover_power, change, s.mean_hold_current);
  std::printf("  motion capture   %d frames, %d dropped; mixer saturated on %d steps\n",
              s.mocap_frames, s.mocap_dropped, s.saturated_steps);
  if (s.nmpc_time.count > 0) {
    std::printf("  NMPC step        median %.3f ms  p99 %.3f ms  max %.3f ms; %d fallbacks\n",
                1e3 * s.nmpc_time.median, 1e3 * s.nmpc_time.p99, 1e3 * s.nmpc_time.max,
                s.controller_fallbacks);
    std::printf("  MHE step         median %.3f ms  p99 %.3f ms  max %.3f ms\n",
                1e3 * s.mhe_time.median, 1e3 * s.mhe_time.p99, 1e3 * s.mhe_time.max);
  }
  if (!args.output.empty()) {
    std::printf("  log              %s (%zu rows)\n", args.output.c_str(),
                result.log.num_rows());
  }
}

void RunSimulate(SimulateArguments& args) {
  SimulationOptions& o = args.options;
  if (!args.vehicle_file.empty()) {
    o.plant.vehicle = ReadVehicleFile(args.vehicle_file, o.plant.vehicle);
  }
  if (args.mass > 0.0) o.plant.vehicle.mass = args.mass;
  o.controller = ParseControllerKind(args.controller);
  o.nmpc.dt = 1.0 / o.controller_rate;  // one interval per control step
  o.nmpc.nominal_input = ParseNominalInput(args.nominal_input);
  o.nmpc.input_weight_order = ParseInputWeightOrder(args.r_order);
  o.plant.proximity.ceiling_model = ParseCeilingModel(args.ceiling_model);
  o.plant.proximity.ground_effect = !args.no_ground_effect;
  if (!args.force_step.empty()) {
    o.force_step = Eigen::Vector3d(args.force_step[0], args.force_step[1], args.force_step[2]);
  }
  std::string error;
  if (!o.IsValid(&error)) throw CLI::ValidationError("simulate", error);
  const SimulationResult result = Simulate(o);
  if (!args.output.empty()) WriteCsvLog(result.log, args.output);
  PrintSummary(args, result);
}

}  // namespace

Command AddSimulateCommand(CLI::App* app) {
  CLI::App* sub = app->add_subcommand(
      "simulate",
      "Closed-loop flight: hover below a ceiling, climb to a distance, hold");
  auto args = std::make_shared<SimulateArguments>();
  SimulationOptions& o = args->options;
  AddConfigOption(sub, &args->config);
  sub->add_option("--controller", args->controller, "Outer-loop controller")
      ->check(CLI::IsMember({"pid", "nmpc", "force-nmpc"}))
      ->capture_default_str();
  sub->add_option("--switch-time", o.force_switch_time,
                  "Force-NMPC: when the force estimate starts being used [s]")
      ->capture_default_str();
  sub->add_option("--nominal-input", args->nominal_input,
                  "NMPC input-cost centre: equilibrium (for the force estimate) or hover")
      ->check(CLI::IsMember({"equilibrium", "hover"}))
      ->capture_default_str();
  sub->add_option("--r-order", args->r_order,
                  "How Table II's R maps to the inputs: paper [thrust, roll, pitch, yaw] "
                  "or symmetric [roll, pitch, thrust, yaw]")
      ->check(CLI::IsMember({"symmetric", "paper"}))
      ->capture_default_str();
  sub->add_option("--sqp-iterations", o.nmpc.max_sqp_iterations,
                  "NMPC SQP iterations per step (1 = real-time iteration)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("-d,--ceiling-distance", o.approach.target_distance,
                  "Distance to hold, vehicle top to ceiling [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--start-distance", o.approach.start_distance,
                  "Distance while hovering at the start [m]")
      ->capture_default_str();
  sub->add_option("--hover-time", o.approach.hover_time,
                  "Hover before the climb [s]")->capture_default_str();
  sub->add_option("--climb-time", o.approach.climb_time,
                  "Duration of the climb [s]")->capture_default_str();
  sub->add_option("--settle-time", o.approach.settle_time,
                  "Wait after the climb before the hold statistics [s]")
      ->capture_default_str();
  sub->add_option("-T,--duration", o.duration, "Flight duration [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--seed", o.mocap.seed, "Seed of the sensor noise")
      ->capture_default_str();
  sub->add_option("--ceiling-model", args->ceiling_model,
                  "Ceiling effect: momentum, stress (inverted "
                  "Cheeseman-Bennett) or none")
      ->check(CLI::IsMember({"momentum", "stress", "none"}))
      ->capture_default_str();
  sub->add_option("--alpha", o.plant.proximity.alpha,
                  "Momentum-model coefficient alpha [-]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--ceiling-height", o.plant.ceiling_height,
                  "World height of the ceiling [m]")->capture_default_str();
  sub->add_flag("--no-ground-effect", args->no_ground_effect,
                "Switch the ground effect off");
  sub->add_option("--vehicle", args->vehicle_file,
                  "Vehicle parameters (YAML, as `proxima calibrate` writes)")
      ->check(CLI::ExistingFile);
  sub->add_option("--mass", args->mass, "Vehicle mass, overrides --vehicle [kg]")
      ->check(CLI::PositiveNumber);
  sub->add_option("--mocap-rate", o.mocap.rate, "Motion-capture rate [Hz]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--mocap-noise", o.mocap.position_noise,
                  "Motion-capture position noise std [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--mocap-latency", o.mocap.latency,
                  "Motion-capture latency [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--mocap-drop", o.mocap.drop_probability,
                  "Probability that a frame is dropped [0, 1)")
      ->check(CLI::Range(0.0, 0.99))
      ->capture_default_str();
  sub->add_option("--mocap-outliers", o.mocap.outlier_probability,
                  "Probability that a frame is a glitch of --mocap-outlier-size [0, 1)")
      ->check(CLI::Range(0.0, 0.99))
      ->capture_default_str();
  sub->add_option("--mocap-outlier-size", o.mocap.outlier_size,
                  "Position jump of a glitch [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--plant-rate", o.plant_rate, "Plant and attitude loop rate [Hz]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--controller-rate", o.controller_rate,
                  "Outer loop and log rate [Hz]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--force-step", args->force_step,
                  "External force step FX FY FZ (world frame) [N]")
      ->expected(3);
  sub->add_option("--force-step-time", o.force_step_time,
                  "When the force step starts [s]")
      ->capture_default_str();
  sub->add_option("-o,--output", args->output, "Write the flight log (v1 CSV)");
  return {sub, [sub, args] {
            ApplyYamlConfig(sub, args->config);
            RunSimulate(*args);
          }};
}

}  // namespace proxima::cli
