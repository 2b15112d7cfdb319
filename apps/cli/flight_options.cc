#include "flight_options.h"

#include "number_checks.h"
#include "proxima/offline/estimator_config.h"
#include "proxima/offline/vehicle_file.h"

namespace proxima::cli {

void AddFlightOptions(CLI::App* sub, FlightArguments* args) {
  SimulationOptions& o = args->options;
  AddValue(sub, "--switch-time", &o.force_switch_time,
           "Force-NMPC: when the force estimate starts being used [s]");
  AddChecked(sub, "--nominal-input", &args->nominal_input,
             "NMPC input-cost centre: equilibrium (for the force estimate) or hover",
             CLI::IsMember({"equilibrium", "hover"}));
  AddChecked(sub, "--r-order", &args->r_order,
             "How Table II's R maps to the inputs: paper [thrust, roll, pitch, yaw] "
             "or symmetric [roll, pitch, thrust, yaw]",
             CLI::IsMember({"symmetric", "paper"}));
  AddChecked(sub, "--sqp-iterations", &o.nmpc.max_sqp_iterations,
             "NMPC SQP iterations per step (1 = real-time iteration)", kPositive);
  sub->add_option("--nmpc-clearance", args->nmpc_clearance,
                  "NMPC soft bound: keep the vehicle's top at least this far below the ceiling "
                  "(none by default) [m]")
      ->check(kNonNegative);
  AddChecked(sub, "--nmpc-force", &args->nmpc_force,
             "What the NMPC predicts of the force: constant (the estimate held, the paper's) or "
             "proximity (the ceiling's pull at each node's predicted height, plus the estimate "
             "of the rest)",
             CLI::IsMember(NmpcForcePredictionNames()));
  AddChecked(sub, "--nmpc-alpha", &o.nmpc_alpha,
             "The ceiling alpha the proximity NMPC believes (0: the plant's) [-]", kNonNegative);
  sub->add_option("--estimator-config", args->estimator_config,
                  "Force-NMPC: the MHE's options from this file's estimator: section, "
                  "e.g. from proxima estimate --tune-only (else the fast preset)")
      ->check(CLI::ExistingFile);
  AddValue(sub, "--start-distance", &o.approach.start_distance,
           "Distance while hovering at the start [m]");
  AddValue(sub, "--hover-time", &o.approach.hover_time, "Hover before the climb [s]");
  AddValue(sub, "--climb-time", &o.approach.climb_time, "Duration of the climb [s]");
  AddValue(sub, "--settle-time", &o.approach.settle_time,
           "Wait after the climb before the hold statistics [s]");
  AddChecked(sub, "-T,--duration", &o.duration, "Flight duration [s]", kPositive);
  AddChecked(sub, "--ceiling-model", &args->ceiling_model,
             "Ceiling effect: momentum, stress (inverted "
             "Cheeseman-Bennett) or none",
             CLI::IsMember(CeilingModelNames()));
  AddChecked(sub, "--alpha", &o.plant.proximity.alpha, "Momentum-model coefficient alpha [-]",
             kNonNegative);
  AddValue(sub, "--ceiling-height", &o.plant.ceiling_height, "World height of the ceiling [m]");
  sub->add_flag("--no-ground-effect", args->no_ground_effect, "Switch the ground effect off");
  sub->add_option("--vehicle", args->vehicle_file,
                  "Vehicle parameters (YAML, as `proxima calibrate` writes)")
      ->check(CLI::ExistingFile);
  sub->add_option("--mass", args->mass, "Vehicle mass, overrides --vehicle [kg]")->check(kPositive);
  AddChecked(sub, "--mocap-rate", &o.mocap.rate, "Motion-capture rate [Hz]", kPositive);
  AddChecked(sub, "--mocap-noise", &o.mocap.position_noise, "Motion-capture position noise std [m]",
             kNonNegative);
  AddChecked(sub, "--mocap-latency", &o.mocap.latency, "Motion-capture latency [s]", kNonNegative);
  sub->add_flag("--delay-compensation", o.delay_compensation,
                "Predict each frame over the motion capture's latency before the outer loop "
                "uses it, and estimate the force at the capture times (off: the paper's loop; "
                "experiments and the Monte Carlo apply it to the flights with a force "
                "estimator)");
  AddChecked(sub, "--mocap-drop", &o.mocap.drop_probability,
             "Probability that a frame is dropped [0, 1)", CLI::Range(0.0, 0.99));
  AddChecked(sub, "--mocap-outliers", &o.mocap.outlier_probability,
             "Probability that a frame is a glitch of --mocap-outlier-size [0, 1)",
             CLI::Range(0.0, 0.99));
  AddChecked(sub, "--mocap-outlier-size", &o.mocap.outlier_size, "Position jump of a glitch [m]",
             kNonNegative);
  AddChecked(sub, "--plant-rate", &o.plant_rate, "Plant and attitude loop rate [Hz]", kPositive);
  AddChecked(sub, "--controller-rate", &o.controller_rate, "Outer loop and log rate [Hz]",
             kPositive);
}

std::vector<ControllerKind> ParseControllers(const std::vector<std::string>& names) {
  std::vector<ControllerKind> kinds;
  for (const std::string& name : names) kinds.push_back(ParseControllerKind(name));
  return kinds;
}

SimulationOptions ResolveFlightOptions(const FlightArguments& args) {
  SimulationOptions o = args.options;
  if (!args.vehicle_file.empty()) {
    o.plant.vehicle = ReadVehicleFile(args.vehicle_file, o.plant.vehicle);
  }
  if (args.mass > 0.0) o.plant.vehicle.mass = args.mass;
  ApplyVehicleDefaults(&o);
  if (!args.estimator_config.empty()) ReadEstimatorConfigFile(args.estimator_config, &o.estimator);
  o.nmpc.nominal_input = ParseNominalInput(args.nominal_input);
  o.nmpc.input_weight_order = ParseInputWeightOrder(args.r_order);
  o.plant.proximity.ceiling_model = ParseCeilingModel(args.ceiling_model);
  o.nmpc_force = ParseNmpcForcePrediction(args.nmpc_force);
  o.plant.proximity.ground_effect = !args.no_ground_effect;
  if (args.nmpc_clearance >= 0.0) SetNmpcClearance(&o, args.nmpc_clearance);
  return o;
}

}  // namespace proxima::cli
